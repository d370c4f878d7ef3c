#include "core/error.hpp"

#include <cmath>
#include <cstdio>

namespace talus {

std::string format_value(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

std::string format_value(const Vec3& v) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "(%.9g, %.9g, %.9g)", v.x(), v.y(), v.z());
  return buf;
}

namespace {
[[noreturn]] void fail(std::string_view object, std::string_view key, const std::string& value,
                       std::string_view why) {
  throw Error(std::string(object) + ": invalid " + std::string(key) + " " + value + " (" +
              std::string(why) + ")");
}
}  // namespace

void require_finite(std::string_view object, std::string_view key, double v) {
  if (!std::isfinite(v)) fail(object, key, format_value(v), "must be a finite number");
}

void require_finite(std::string_view object, std::string_view key, const Vec3& v) {
  if (!v.allFinite()) fail(object, key, format_value(v), "must be finite numbers");
}

void require_positive(std::string_view object, std::string_view key, double v) {
  require_finite(object, key, v);
  if (!(v > 0)) fail(object, key, format_value(v), "must be > 0");
}

void require_nonnegative(std::string_view object, std::string_view key, double v) {
  require_finite(object, key, v);
  if (!(v >= 0)) fail(object, key, format_value(v), "must be >= 0");
}

void require_range(std::string_view object, std::string_view key, double v, double lo,
                   double hi) {
  if (!std::isfinite(v)) fail(object, key, format_value(v), "must be a finite number");
  if (v < lo || v > hi)
    fail(object, key, format_value(v),
         "allowed range [" + format_value(lo) + ", " + format_value(hi) + "]");
}

}  // namespace talus
