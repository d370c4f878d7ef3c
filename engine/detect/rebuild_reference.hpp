#pragma once
// Where the balls were at the last rebuild of the pair lists: a rebuild is due once one
// has moved half the skin since. Kept as single-precision offsets from an origin, the
// centre of the balls' bounding box (12 B a ball where positions take 24: 12 B per grain
// of the CF 3 core). The broad phase builds at exactly these rounded positions, so the
// lists follow from what is kept and a restore rebuilds the same ones; the rounding
// (some 1e-8 of the sample's size) is added to the broad phase's reach (rounding()).
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <vector>

#include "core/memory_use.hpp"
#include "core/vec.hpp"

namespace talus {

class RebuildReference {
 public:
  using Offset = Eigen::Vector3f;

  // The positions, rounded.
  void set(const std::vector<Vec3>& pos) {
    Vec3 lo = Vec3::Zero(), hi = Vec3::Zero();
    if (!pos.empty()) lo = hi = pos[0];
    for (const Vec3& x : pos) lo = lo.cwiseMin(x), hi = hi.cwiseMax(x);
    origin_ = 0.5 * (lo + hi);
    offset_.resize(pos.size());
    offset_.shrink_to_fit();
    for (std::size_t s = 0; s < pos.size(); ++s) offset_[s] = (pos[s] - origin_).cast<float>();
    bound_rounding();
  }
  // As saved.
  void assign(const Vec3& origin, std::vector<Offset> offsets) {
    origin_ = origin;
    offset_ = std::move(offsets);
    bound_rounding();
  }
  // A bound on how far any reference lies from the position it rounds (|x - fl(x)| <=
  // 2^-24 |x| a component), from the offsets alone so that a restore has the same: the
  // broad phase reaches twice as far again, so that a pair within reach at the positions
  // is within reach at the references even where the balls spread over a million radii.
  double rounding() const { return rounding_; }
  std::size_t size() const { return offset_.size(); }
  Vec3 operator[](std::size_t s) const { return origin_ + offset_[s].cast<double>(); }
  const Vec3& origin() const { return origin_; }
  const std::vector<Offset>& offsets() const { return offset_; }
  std::size_t held_bytes() const { return talus::held_bytes(offset_); }

 private:
  void bound_rounding() {
    float m = 0;
    for (const Offset& o : offset_) m = std::max(m, o.cwiseAbs().maxCoeff());
    rounding_ = std::sqrt(3.0) * std::ldexp(double(m), -24);
  }
  Vec3 origin_ = Vec3::Zero();
  std::vector<Offset> offset_;
  double rounding_ = 0;
};

}  // namespace talus
