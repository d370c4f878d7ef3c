#pragma once
// A force servo for walls (platens): each step it sets the wall's velocity along an axis
// from the difference between a target load and the load the balls put on the wall,
//   v = clamp(gain * (target - load), -max_speed, max_speed) * axis,
// where load = -force . axis is the compressive force the wall feels while pushing along
// `axis`. The same scheme as PFC's wall servo. With gain 0 the gain adapts every step to
// the wall's contact stiffness k (physics.md, "Servo walls"): gain = alpha / (k dt), so
// each step closes the fraction alpha of the load error (while the stiffness holds);
// with no contacts the wall moves at max_speed towards the sample.
#include "core/wall.hpp"

namespace talus {

struct ForceServo {
  Vec3 axis = -Vec3::UnitZ();  // direction the wall pushes in (normalised)
  double target = 0;           // N
  double gain = 0;             // (m/s)/N; 0: adaptive
  double alpha = 0.5;          // adaptive: fraction of the error closed per step
  double max_speed = kInf;     // m/s
};

// Target stress instead of force: target = stress * wall area (compression positive).
// Validates the settings and returns the controller.
WallController make_force_servo(const ForceServo& s);

}  // namespace talus
