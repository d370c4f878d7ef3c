#pragma once
// Errors raised by the engine. Every message names the object, the key and the value,
// so a user can find the bad input without reading C++.
#include <stdexcept>
#include <string>
#include <string_view>

#include "core/vec.hpp"

namespace talus {

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A run that went unstable: the offending ball, the step and the time step in force.
class InstabilityError : public Error {
 public:
  InstabilityError(std::string msg, BallId ball, std::uint64_t step, double dt)
      : Error(std::move(msg)), ball(ball), step(step), dt(dt) {}
  BallId ball;
  std::uint64_t step;
  double dt;
};

std::string format_value(double v);
std::string format_value(const Vec3& v);

// Validation helpers: `object` is e.g. "ball 12" or "wall 'floor'", `key` the property.
void require_finite(std::string_view object, std::string_view key, double v);
void require_finite(std::string_view object, std::string_view key, const Vec3& v);
void require_positive(std::string_view object, std::string_view key, double v);
void require_nonnegative(std::string_view object, std::string_view key, double v);
void require_range(std::string_view object, std::string_view key, double v, double lo,
                   double hi);

}  // namespace talus
