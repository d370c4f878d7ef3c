#pragma once
// The extent of a set of balls (the lab tests' sample geometry: platens, measurement
// sphere, sensor positions) and the ball nearest a point (sensor balls), as passes over
// the ball arrays. Copied out to Lua instead (m:get("pos") and m:get("radius")), the
// positions and radii hold 64 B per grain while the tables live: 4 % of a flat-jointed
// core's 1.5 kB.
#include <cstdint>
#include <optional>
#include <span>

#include "core/balls.hpp"

namespace talus {

struct BallExtent {
  std::size_t count = 0;
  Vec3 lo = Vec3::Zero(), hi = Vec3::Zero();  // the box bounding the balls' surfaces
  // the mean of the ball centres, but along the axis mid-way between lo and hi
  Vec3 center = Vec3::Zero();
  double radius = 0;            // of the least axis-parallel cylinder about center holding every ball
  Vec3 half_width = Vec3::Zero();  // across the axis: the farthest surface from center (0 along it)
  double mean_radius = 0;
};

// Of the balls in `slots` (axis 0, 1 or 2); count 0 and the rest zero when there are none.
// Each sum runs in slot order, so the result is the same for any thread count.
BallExtent ball_extent(const Balls& b, std::span<const std::uint32_t> slots, int axis);

// The ball whose centre is nearest p (ties: the lower id), by plain distance (no periodic
// images); none when `slots` is empty.
std::optional<BallId> nearest_ball(const Balls& b, std::span<const std::uint32_t> slots, const Vec3& p);

}  // namespace talus
