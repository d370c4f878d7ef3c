#pragma once
// Four contacts at once: a double per contact in one vector register (AVX's 4 lanes
// where the build has it, two SSE halves otherwise), for the force laws' common case
// (contact_group.hpp runs a law's lane form where it has one). Each operation is the
// scalar one lane by lane, in the same order as the scalar law writes it (Eigen sums a
// 3-vector's dot product as x + (y + z)), and the build contracts nothing into FMAs:
// a contact gets the same bits from either path, which tests/engine/test_lanes.cpp checks.
#include <cmath>
#include <cstdint>
#include <vector>

#if defined(__AVX__)
#include <immintrin.h>
#endif

#include "core/vec.hpp"

namespace talus {

inline constexpr std::size_t kLanes = 4;
using D4 = double __attribute__((vector_size(32)));
using M4 = std::int64_t __attribute__((vector_size(32)));  // a comparison: all ones or zero per lane

inline D4 splat(double v) { return D4{v, v, v, v}; }
inline D4 sqrt4(D4 v) {
#if defined(__AVX__)
  return D4(_mm256_sqrt_pd(__m256d(v)));
#else
  return D4{std::sqrt(v[0]), std::sqrt(v[1]), std::sqrt(v[2]), std::sqrt(v[3])};
#endif
}
// m ? a : b, lane by lane
inline D4 select(M4 m, D4 a, D4 b) { return m ? a : b; }
// std::max(a, b) lane by lane: a < b ? b : a
inline D4 max4(D4 a, D4 b) { return a < b ? b : a; }
// |a| lane by lane (-0 stays -0: only compared or multiplied where the laws take std::abs)
inline D4 abs4(D4 a) { return a < 0 ? -a : a; }
// f(0), f(1), f(2), f(3) as one vector: a number read from each lane's contact
template <class F>
inline D4 per_lane(F&& f) {
  return D4{f(0), f(1), f(2), f(3)};
}
inline bool any(M4 m) { return (m[0] | m[1] | m[2] | m[3]) != 0; }

// Four 3-vectors, one per lane.
struct V4 {
  D4 x, y, z;
};
inline V4 operator+(const V4& a, const V4& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline V4 operator-(const V4& a, const V4& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline V4 operator*(D4 s, const V4& a) { return {s * a.x, s * a.y, s * a.z}; }
inline V4 operator*(const V4& a, D4 s) { return {a.x * s, a.y * s, a.z * s}; }
inline V4 operator*(double s, const V4& a) { return splat(s) * a; }
inline V4 operator*(const V4& a, double s) { return a * splat(s); }
// (Eigen's order)
inline D4 dot(const V4& a, const V4& b) { return a.x * b.x + (a.y * b.y + a.z * b.z); }
inline V4 cross(const V4& a, const V4& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline V4 select(M4 m, const V4& a, const V4& b) { return {m ? a.x : b.x, m ? a.y : b.y, m ? a.z : b.z}; }

// Lane by lane from scattered 3-vectors and numbers, and back.
inline V4 gather(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  return {D4{a.x(), b.x(), c.x(), d.x()}, D4{a.y(), b.y(), c.y(), d.y()}, D4{a.z(), b.z(), c.z(), d.z()}};
}
inline V4 gather(const std::vector<Vec3>& v, const std::uint32_t (&s)[kLanes]) {
  return gather(v[s[0]], v[s[1]], v[s[2]], v[s[3]]);
}
inline D4 gather(const std::vector<double>& v, const std::uint32_t (&s)[kLanes]) {
  return D4{v[s[0]], v[s[1]], v[s[2]], v[s[3]]};
}
inline Vec3 lane(const V4& v, std::size_t l) { return Vec3(v.x[l], v.y[l], v.z[l]); }

}  // namespace talus
