#pragma once
// Periodic images (PFC's periodic domain condition, YADE's periodic cell): along a
// periodic axis a ball leaving through one face comes back through the other, and every
// pair distance is the one to the nearest image. Axes that are not periodic have length
// 0 here, and every function leaves them exactly as they are.
#include <cmath>

#include "core/vec.hpp"

namespace talus {

struct PeriodicCell {
  Vec3 lo = Vec3::Zero();
  Vec3 length = Vec3::Zero();  // cell length along each periodic axis, 0 elsewhere
  bool any = false;            // at least one periodic axis

  // What to add to b so that b - a is the shortest image of d = b - a.
  Vec3 image_shift(const Vec3& d) const {
    Vec3 s = Vec3::Zero();
    for (int k = 0; k < 3; ++k)
      if (length[k] > 0) s[k] = -length[k] * std::nearbyint(d[k] / length[k]);
    return s;
  }
  Vec3 nearest(const Vec3& d) const { return any ? Vec3(d + image_shift(d)) : d; }
  // The image of p inside [lo, lo + length) along the periodic axes.
  Vec3 wrap(const Vec3& p) const {
    Vec3 q = p;
    for (int k = 0; k < 3; ++k)
      if (length[k] > 0) {
        q[k] -= length[k] * std::floor((p[k] - lo[k]) / length[k]);
        if (q[k] >= lo[k] + length[k]) q[k] = lo[k];  // rounding just below lo
      }
    return q;
  }
};

}  // namespace talus
