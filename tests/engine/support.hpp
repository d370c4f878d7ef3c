#pragma once
// Small builders shared by the engine tests.
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "core/error.hpp"

#include "core/model.hpp"

namespace talus::test {

// A fresh directory for one test (named by tag and process), removed at the end.
struct TempDir {
  std::filesystem::path path;
  explicit TempDir(const std::string& tag) {
    path = std::filesystem::temp_directory_path() /
           ("talus_" + tag + "_" + std::to_string(static_cast<long long>(::getpid())));
    std::filesystem::remove_all(path);
    std::filesystem::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
  std::string file(const std::string& name) const { return (path / name).string(); }
};

inline BallSpec ball_at(const Vec3& pos, double radius, double density = 2000,
                        const Vec3& vel = Vec3::Zero()) {
  BallSpec b;
  b.pos = pos;
  b.radius = radius;
  b.density = density;
  b.vel = vel;
  return b;
}

inline void fixed_dt(Model& m, double dt) {
  m.timestep.kind = TimestepMode::Fixed;
  m.timestep.fixed = dt;
}

// Times at which a sampled signal crosses zero, linearly interpolated.
inline std::vector<double> zero_crossings(const std::vector<double>& t, const std::vector<double>& g) {
  std::vector<double> out;
  for (std::size_t i = 1; i < g.size(); ++i)
    if ((g[i - 1] > 0) != (g[i] > 0)) out.push_back(t[i - 1] + (t[i] - t[i - 1]) * g[i - 1] / (g[i - 1] - g[i]));
  return out;
}

// The message of the talus::Error thrown by f, or "" when nothing is thrown.
inline std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

inline bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

}  // namespace talus::test
