#pragma once
// A force servo for walls (platens): each step it sets the wall's velocity along an axis
// from the difference between a target load and the load the balls put on the wall,
//   v = clamp(gain * (target - load), -max_speed, max_speed) * axis,
// where load = -force . axis is the compressive force the wall feels while pushing along
// `axis`. The same scheme as PFC's wall servo.
#include "core/wall.hpp"

namespace talus {

struct ForceServo {
  Vec3 axis = -Vec3::UnitZ();  // direction the wall pushes in (normalised)
  double target = 0;           // N
  double gain = 0;             // (m/s)/N
  double max_speed = kInf;     // m/s
};

// Validates the settings and returns the controller.
WallController make_force_servo(const ForceServo& s);

}  // namespace talus
