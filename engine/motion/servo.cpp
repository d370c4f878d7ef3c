#include "motion/servo.hpp"

#include <algorithm>

#include "core/error.hpp"

namespace talus {

WallController make_force_servo(const ForceServo& s) {
  require_finite("servo", "axis", s.axis);
  if (s.axis.norm() == 0) throw Error("servo: axis is zero");
  require_finite("servo", "target", s.target);
  require_positive("servo", "gain", s.gain);
  if (!(s.max_speed > 0))  // may be infinite: no cap
    throw Error("servo: invalid max_speed " + format_value(s.max_speed) + " (must be > 0)");
  const Vec3 axis = s.axis.normalized();
  return [axis, s](Wall& w, double, double) {
    const double load = -w.force.dot(axis);
    const double v = std::clamp(s.gain * (s.target - load), -s.max_speed, s.max_speed);
    w.velocity = v * axis;
  };
}

}  // namespace talus
