#include "measure/extent.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace talus {

BallExtent ball_extent(const Balls& b, std::span<const std::uint32_t> slots, int axis) {
  BallExtent e;
  e.count = slots.size();
  if (slots.empty()) return e;
  constexpr double inf = std::numeric_limits<double>::infinity();
  e.lo = Vec3::Constant(inf), e.hi = Vec3::Constant(-inf);
  // (the mean as a sum of x/n, in slot order: the lab tests' geometry has always been
  // computed so, and their results keep their bits)
  const double n = double(slots.size());
  for (const std::uint32_t s : slots) {
    const Vec3& x = b.pos[s];
    const double r = b.radius[s];
    for (int k = 0; k < 3; ++k) {
      e.lo[k] = std::min(e.lo[k], x[k] - r);
      e.hi[k] = std::max(e.hi[k], x[k] + r);
      e.center[k] += x[k] / n;
    }
    e.mean_radius += r / n;
  }
  e.center[axis] = 0.5 * (e.lo[axis] + e.hi[axis]);
  for (const std::uint32_t s : slots) {
    const Vec3& x = b.pos[s];
    const double r = b.radius[s];
    double d2 = 0;
    for (int k = 0; k < 3; ++k) {
      if (k == axis) continue;
      const double d = x[k] - e.center[k];
      d2 += d * d;
      e.half_width[k] = std::max(e.half_width[k], std::abs(d) + r);
    }
    e.radius = std::max(e.radius, std::sqrt(d2) + r);
  }
  return e;
}

std::optional<BallId> nearest_ball(const Balls& b, std::span<const std::uint32_t> slots, const Vec3& p) {
  std::optional<BallId> best;
  double best_d2 = std::numeric_limits<double>::infinity();
  for (const std::uint32_t s : slots) {
    const Vec3 d = b.pos[s] - p;
    const double d2 = d.x() * d.x() + d.y() * d.y() + d.z() * d.z();
    if (d2 < best_d2 || (best && d2 == best_d2 && b.id[s] < *best)) best = b.id[s], best_d2 = d2;
  }
  return best;
}

}  // namespace talus
