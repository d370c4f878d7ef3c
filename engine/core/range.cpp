#include "core/range.hpp"

#include "core/error.hpp"

namespace talus {

Range Range::box(const Vec3& lo, const Vec3& hi) {
  require_finite("range box", "lo", lo);
  require_finite("range box", "hi", hi);
  if ((hi.array() < lo.array()).any())
    throw Error("range box: hi " + format_value(hi) + " is below lo " + format_value(lo) +
                " in some component");
  Range r;
  r.kind_ = Kind::Box;
  r.a_ = lo;
  r.b_ = hi;
  return r;
}

Range Range::sphere(const Vec3& center, double radius) {
  require_finite("range sphere", "center", center);
  require_positive("range sphere", "radius", radius);
  Range r;
  r.kind_ = Kind::Sphere;
  r.a_ = center;
  r.r_ = radius;
  return r;
}

Range Range::cylinder(const Vec3& base, const Vec3& top, double radius) {
  require_finite("range cylinder", "base", base);
  require_finite("range cylinder", "top", top);
  require_positive("range cylinder", "radius", radius);
  if ((top - base).norm() == 0) throw Error("range cylinder: base and top are the same point");
  Range r;
  r.kind_ = Kind::Cylinder;
  r.a_ = base;
  r.b_ = top;
  r.r_ = radius;
  return r;
}

Range Range::halfspace(const Vec3& point, const Vec3& normal) {
  require_finite("range halfspace", "point", point);
  require_finite("range halfspace", "normal", normal);
  if (normal.norm() == 0) throw Error("range halfspace: normal is zero");
  Range r;
  r.kind_ = Kind::HalfSpace;
  r.a_ = point;
  r.b_ = normal.normalized();
  return r;
}

Range Range::group(GroupMask mask) {
  Range r;
  r.kind_ = Kind::Group;
  r.mask_ = mask;
  return r;
}

Range Range::unite(std::vector<Range> parts) {
  if (parts.empty()) throw Error("range union: needs at least one range");
  Range r;
  r.kind_ = Kind::Union;
  r.parts_ = std::move(parts);
  return r;
}

Range Range::intersect(std::vector<Range> parts) {
  if (parts.empty()) throw Error("range intersection: needs at least one range");
  Range r;
  r.kind_ = Kind::Intersection;
  r.parts_ = std::move(parts);
  return r;
}

Range Range::complement(Range in) {
  Range r;
  r.kind_ = Kind::Not;
  r.parts_.push_back(std::move(in));
  return r;
}

Range Range::predicate(Predicate p) {
  if (!p) throw Error("range predicate: no function");
  Range r;
  r.kind_ = Kind::Predicate;
  r.pred_ = std::move(p);
  return r;
}

bool Range::geometric() const {
  switch (kind_) {
    case Kind::Group:
    case Kind::Predicate: return false;
    case Kind::Union:
    case Kind::Intersection:
    case Kind::Not:
      for (const auto& p : parts_)
        if (!p.geometric()) return false;
      return true;
    default: return true;
  }
}

bool Range::contains(const Vec3& p) const {
  switch (kind_) {
    case Kind::Box: return (p.array() >= a_.array()).all() && (p.array() <= b_.array()).all();
    case Kind::Sphere: return (p - a_).squaredNorm() <= r_ * r_;
    case Kind::Cylinder: {
      const Vec3 axis = b_ - a_;
      const double t = (p - a_).dot(axis) / axis.squaredNorm();
      if (t < 0 || t > 1) return false;
      return (p - a_ - t * axis).squaredNorm() <= r_ * r_;
    }
    case Kind::HalfSpace: return (p - a_).dot(b_) >= 0;
    case Kind::Union:
      for (const auto& q : parts_)
        if (q.contains(p)) return true;
      return false;
    case Kind::Intersection:
      for (const auto& q : parts_)
        if (!q.contains(p)) return false;
      return true;
    case Kind::Not: return !parts_[0].contains(p);
    case Kind::Group:
    case Kind::Predicate: break;
  }
  throw Error("range: a group or predicate range needs a ball, not a point");
}

bool Range::contains_ball(const Balls& b, std::uint32_t s) const {
  switch (kind_) {
    case Kind::Group: return (b.groups[s] & mask_) != 0;
    case Kind::Predicate: return pred_(b, s);
    case Kind::Union:
      for (const auto& q : parts_)
        if (q.contains_ball(b, s)) return true;
      return false;
    case Kind::Intersection:
      for (const auto& q : parts_)
        if (!q.contains_ball(b, s)) return false;
      return true;
    case Kind::Not: return !parts_[0].contains_ball(b, s);
    default: return contains(b.pos[s]);
  }
}

std::vector<std::uint32_t> Range::slots(const Balls& b) const {
  std::vector<std::uint32_t> out;
  for (std::uint32_t s = 0; s < b.size(); ++s)
    if (contains_ball(b, s)) out.push_back(s);
  return out;
}

}  // namespace talus
