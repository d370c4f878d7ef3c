#pragma once
// Basic numeric types shared by the whole engine.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <limits>

namespace talus {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using BallId = std::uint64_t;
// The largest ball id: ids fit 32 bits, as contacts keep them (Balls refuses more).
inline constexpr BallId kMaxBallId = 0xffffffffu;
using WallId = std::uint32_t;
using ClumpId = std::uint32_t;

inline constexpr double kInf = std::numeric_limits<double>::infinity();
inline constexpr double kPi = 3.14159265358979323846;

}  // namespace talus
