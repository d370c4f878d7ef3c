#include "measure/measurement.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.hpp"
#include "core/model.hpp"

namespace talus {

Region Region::sphere(const Vec3& center, double radius) {
  require_finite("measurement sphere", "center", center);
  require_positive("measurement sphere", "radius", radius);
  return {Sphere, center, Vec3::Zero(), radius};
}

Region Region::box(const Vec3& lo, const Vec3& hi) {
  require_finite("measurement box", "lo", lo);
  require_finite("measurement box", "hi", hi);
  if (!(hi.array() > lo.array()).all())
    throw Error("measurement box: hi " + format_value(hi) + " must exceed lo " + format_value(lo));
  return {Box, lo, hi, 0};
}

Region Region::cylinder(const Vec3& base, const Vec3& top, double radius) {
  require_finite("measurement cylinder", "base", base);
  require_finite("measurement cylinder", "top", top);
  require_positive("measurement cylinder", "radius", radius);
  if ((top - base).norm() == 0) throw Error("measurement cylinder: base and top are the same point");
  return {Cylinder, base, top, radius};
}

double Region::volume() const {
  switch (kind) {
    case Sphere: return 4.0 / 3.0 * kPi * radius * radius * radius;
    case Box: return (b - a).prod();
    case Cylinder: return kPi * radius * radius * (b - a).norm();
  }
  return 0;
}

bool Region::contains(const Vec3& p) const {
  switch (kind) {
    case Sphere: return (p - a).squaredNorm() <= radius * radius;
    case Box: return (p.array() >= a.array()).all() && (p.array() <= b.array()).all();
    case Cylinder: {
      const Vec3 ax = b - a;
      const double t = (p - a).dot(ax) / ax.squaredNorm();
      return t >= 0 && t <= 1 && (p - a - t * ax).squaredNorm() <= radius * radius;
    }
  }
  return false;
}

double Region::extent(int axis) const {
  switch (kind) {
    case Sphere: return 2 * radius;
    case Box: return b[axis] - a[axis];
    case Cylinder: {
      // the axis's projection plus the end discs' reach across it
      const Vec3 ax = b - a;
      const double c = ax[axis] / ax.norm();
      return std::abs(ax[axis]) + 2 * radius * std::sqrt(std::max(0.0, 1 - c * c));
    }
  }
  return 0;
}

double sphere_sphere_overlap(const Vec3& c, double r, const Vec3& C, double R) {
  const double d = (c - C).norm();
  if (d >= r + R) return 0;
  if (d <= std::abs(R - r)) return 4.0 / 3.0 * kPi * std::pow(std::min(r, R), 3);
  // the lens of two spheres (sum of two caps)
  return kPi * (R + r - d) * (R + r - d) * (d * d + 2 * d * r - 3 * r * r + 2 * d * R + 6 * r * R - 3 * R * R) /
         (12 * d);
}

Measurement measure(const Model& m, const Region& r) {
  Measurement out;
  out.volume = r.volume();
  const Balls& B = m.balls;
  const PeriodicCell cell = m.domain.cell();
  const Vec3 centre = r.center();
  // Each piece is taken once, at one image: a region wider than the cell would count
  // its images short.
  for (int k = 0; k < 3 && cell.any; ++k) {
    if (cell.length[k] == 0) continue;
    const double extent = r.extent(k);
    if (extent > cell.length[k] * (1 + 1e-12))
      throw Error("measurement region: it spans " + format_value(extent) + " m along " + std::string(1, "xyz"[k]) +
                  ", more than the periodic cell's length " + format_value(cell.length[k]) + " m");
  }
  auto at = [&](const Vec3& p) { return cell.any ? Vec3(centre + cell.nearest(p - centre)) : p; };
  // balls inside (by centre), in slot order
  std::vector<std::uint32_t> inside;
  for (std::uint32_t s = 0; s < B.size(); ++s)
    if (r.contains(at(B.pos[s]))) inside.push_back(s);
  out.balls = inside.size();

  // stress and coordination from the contacts
  std::vector<std::uint32_t> touching(B.size(), 0);
  for (std::uint8_t g = 0; g < m.model_count(); ++g)
    for (const ContactCommon& c : m.group(g).common) {
      const bool carries = c.force.squaredNorm() > 0;
      const std::uint32_t s1 = B.slot(c.id1);
      if (carries) {
        ++touching[s1];
        if (c.type == ContactType::BallBall) ++touching[B.slot(BallId(c.piece2))];
      }
      if (!r.contains(at(contact_point(c, B.pos[s1], B.radius[s1])))) continue;
      ++out.contacts;
      const Vec3 L = c.type == ContactType::BallBall ? cell.nearest(B.pos[B.slot(BallId(c.piece2))] - B.pos[s1])
                                                     : contact_arm(c, B.radius[s1]);
      out.stress -= c.force * L.transpose();
    }
  out.stress /= out.volume;
  if (!inside.empty()) {
    double n = 0;
    for (auto s : inside) n += touching[s];
    out.coordination = n / double(inside.size());
  }

  // strain rate: least-squares velocity gradient about the means
  if (inside.size() >= 4) {
    Vec3 xm = Vec3::Zero(), vm = Vec3::Zero();
    for (auto s : inside) xm += at(B.pos[s]), vm += B.vel[s];
    xm /= double(inside.size());
    vm /= double(inside.size());
    Eigen::Matrix3d VX = Eigen::Matrix3d::Zero(), XX = Eigen::Matrix3d::Zero();
    for (auto s : inside) {
      const Vec3 x = at(B.pos[s]) - xm, v = B.vel[s] - vm;
      VX += v * x.transpose();
      XX += x * x.transpose();
    }
    const Eigen::FullPivLU<Eigen::Matrix3d> lu(XX);
    if (lu.isInvertible()) {
      const Eigen::Matrix3d grad = VX * lu.inverse();
      out.strain_rate = 0.5 * (grad + grad.transpose());
    }
  }

  // porosity (spheres)
  if (r.kind != Region::Sphere) {
    out.porosity = std::numeric_limits<double>::quiet_NaN();
    return out;
  }
  double solid = 0;
  std::vector<double> frac(B.size(), 0.0);
  for (std::uint32_t s = 0; s < B.size(); ++s) {
    const double v = sphere_sphere_overlap(at(B.pos[s]), B.radius[s], r.a, r.radius);
    if (v > 0) frac[s] = v / sphere_volume(B.radius[s]);
    solid += v;
  }
  for (std::uint8_t g = 0; g < m.model_count(); ++g)
    for (const ContactCommon& c : m.group(g).common) {
      if (c.type != ContactType::BallBall) continue;
      const std::uint32_t s1 = B.slot(c.id1), s2 = B.slot(BallId(c.piece2));
      // The lens lies within both balls: wholly outside when either ball is, wholly
      // inside when either ball is wholly inside.
      if (frac[s1] == 0 || frac[s2] == 0) continue;
      const double lens = sphere_sphere_overlap(B.pos[s1], B.radius[s1],
                                                B.pos[s2] + cell.image_shift(B.pos[s2] - B.pos[s1]), B.radius[s2]);
      if (lens == 0) continue;
      const bool whole = frac[s1] >= 1 - 1e-15 || frac[s2] >= 1 - 1e-15;
      solid -= lens * (whole ? 1.0 : 0.5 * (frac[s1] + frac[s2]));
    }
  out.porosity = 1 - solid / out.volume;
  return out;
}

}  // namespace talus
