// Applies the pressure layers (motion/pressure_layer.hpp).
#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.hpp"
#include "core/model.hpp"

namespace talus {

int Model::add_pressure_layer(PressureLayer p) {
  require_finite("pressure layer", "stress", p.stress);
  require_positive("pressure layer", "arc", p.arc);
  require_positive("pressure layer", "height", p.height);
  const double len = p.axis.norm();
  if (!(len > 0) || !std::isfinite(len)) throw Error("pressure layer: axis must be a non-zero vector");
  p.axis /= len;
  for (WallId w : {p.lo_wall, p.hi_wall})
    if (w != 0) wall(w);  // throws for an unknown wall
  p.id = next_pressure_layer_id_++;
  pressure_layers_.push_back(p);
  apply_pressure_layers();
  return p.id;
}

void Model::restore_pressure_layers(std::vector<PressureLayer> layers, int next_id) {
  for (const PressureLayer& p : layers) {
    for (WallId w : {p.lo_wall, p.hi_wall})
      if (w != 0) wall(w);
    if (p.id <= 0 || p.id >= next_id)
      throw Error("pressure layer " + std::to_string(p.id) + ": id out of range (next id " + std::to_string(next_id) + ")");
  }
  pressure_layers_ = std::move(layers);
  next_pressure_layer_id_ = next_id;
}

void Model::remove_pressure_layer(int id) {
  auto it = std::find_if(pressure_layers_.begin(), pressure_layers_.end(),
                         [id](const PressureLayer& p) { return p.id == id; });
  if (it == pressure_layers_.end())
    throw Error("remove_pressure_layer: no pressure layer " + std::to_string(id));
  pressure_layers_.erase(it);
}

void Model::apply_pressure_layers() {
  for (const PressureLayer& p : pressure_layers_) {
    const double inf = std::numeric_limits<double>::infinity();
    const auto bound = [&](WallId w, double none) {
      if (w == 0) return none;
      try {
        return (wall(w).pivot - p.point).dot(p.axis);
      } catch (const Error&) {
        throw Error("pressure layer " + std::to_string(p.id) + ": its bounding wall " + std::to_string(w) +
                    " was deleted (remove the layer first)");
      }
    };
    double lo = bound(p.lo_wall, -inf), hi = bound(p.hi_wall, inf);
    if (lo > hi) std::swap(lo, hi);
    const double h = 0.5 * p.height;
    const std::size_t n = balls.size();
    balls.use_applied();
#pragma omp parallel for schedule(static)
    for (std::size_t s = 0; s < n; ++s) {
      if (!(balls.groups[s] & p.group)) continue;
      const Vec3 d = balls.pos[s] - p.point;
      const double a = d.dot(p.axis);
      const Vec3 r = d - a * p.axis;
      const double dist = r.norm();
      const double share = std::max(0.0, std::min(a + h, hi) - std::max(a - h, lo));
      balls.applied_force[s] = dist > 0 ? Vec3(-(p.stress * p.arc * share / dist) * r) : Vec3::Zero();
    }
  }
}

}  // namespace talus
