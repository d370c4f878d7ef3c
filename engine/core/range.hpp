#pragma once
// Ranges: the sets of balls commands act on (PFC's range elements). Geometric ranges test
// the ball centre; a group range tests membership; ranges combine by union, intersection
// and complement; a predicate range asks a function (a Lua predicate, for instance).
#include <functional>
#include <memory>
#include <vector>

#include "core/balls.hpp"
#include "core/groups.hpp"
#include "core/vec.hpp"

namespace talus {

class Range {
 public:
  enum class Kind { Box, Sphere, Cylinder, HalfSpace, Group, Union, Intersection, Not, Predicate };
  using Predicate = std::function<bool(const Balls&, std::uint32_t slot)>;

  static Range box(const Vec3& lo, const Vec3& hi);
  static Range sphere(const Vec3& center, double radius);
  // Points within `radius` of the segment from `base` to `top`.
  static Range cylinder(const Vec3& base, const Vec3& top, double radius);
  // Points on the side `normal` points to (distance >= 0 from the plane through `point`).
  static Range halfspace(const Vec3& point, const Vec3& normal);
  static Range group(GroupMask mask);
  static Range unite(std::vector<Range> parts);
  static Range intersect(std::vector<Range> parts);
  static Range complement(Range r);
  static Range predicate(Predicate p);

  Kind kind() const { return kind_; }
  bool geometric() const;  // true when contains(point) decides without ball data
  bool contains(const Vec3& p) const;  // geometric kinds and their combinations only
  bool contains_ball(const Balls& b, std::uint32_t slot) const;
  // Slots of the balls inside, ascending.
  std::vector<std::uint32_t> slots(const Balls& b) const;

 private:
  Kind kind_ = Kind::Box;
  Vec3 a_ = Vec3::Zero(), b_ = Vec3::Zero();
  double r_ = 0;
  GroupMask mask_ = 0;
  std::vector<Range> parts_;
  Predicate pred_;
};

}  // namespace talus
