#include "motion/servo.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"

namespace talus {

WallController make_force_servo(const ForceServo& s) {
  require_finite("servo", "axis", s.axis);
  if (s.axis.norm() == 0) throw Error("servo: axis is zero");
  require_finite("servo", "target", s.target);
  require_nonnegative("servo", "gain", s.gain);
  require_range("servo", "alpha", s.alpha, 1e-6, 1);
  if (!(s.max_speed > 0))  // may be infinite: no cap
    throw Error("servo: invalid max_speed " + format_value(s.max_speed) + " (must be > 0)");
  const Vec3 axis = s.axis.normalized();
  return [axis, s](Wall& w, double, double dt) {
    const double load = -w.force.dot(axis);
    double v;
    if (s.gain > 0) {
      v = s.gain * (s.target - load);
    } else if (w.stiffness > 0 && dt > 0) {
      v = s.alpha * (s.target - load) / (w.stiffness * dt);
    } else {
      v = s.target > load ? s.max_speed : -s.max_speed;  // no contact yet: approach
      if (!std::isfinite(v)) v = 0;
    }
    v = std::clamp(v, -s.max_speed, s.max_speed);
    w.velocity = v * axis;
  };
}

}  // namespace talus
