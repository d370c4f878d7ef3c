#include "core/clump.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>

#include "core/error.hpp"
#include "core/model.hpp"

namespace talus {

MassProperties union_mass_properties(const std::vector<Vec3>& pos, const std::vector<double>& radius,
                                     double density, int grid) {
  Vec3 lo = Vec3::Constant(kInf), hi = Vec3::Constant(-kInf);
  for (std::size_t i = 0; i < pos.size(); ++i) {
    lo = lo.cwiseMin(pos[i] - Vec3::Constant(radius[i]));
    hi = hi.cwiseMax(pos[i] + Vec3::Constant(radius[i]));
  }
  const Vec3 h = (hi - lo) / double(grid);
  const double dv = h.prod();
  double vol = 0;
  Vec3 first = Vec3::Zero();
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
  for (int k = 0; k < grid; ++k)
    for (int j = 0; j < grid; ++j)
      for (int i = 0; i < grid; ++i) {
        const Vec3 x = lo + Vec3((i + 0.5) * h.x(), (j + 0.5) * h.y(), (k + 0.5) * h.z());
        bool in = false;
        for (std::size_t p = 0; p < pos.size() && !in; ++p) in = (x - pos[p]).squaredNorm() <= radius[p] * radius[p];
        if (!in) continue;
        vol += dv;
        first += dv * x;
        second += dv * x * x.transpose();
      }
  MassProperties out;
  out.mass = density * vol;
  out.com = first / vol;
  // I = rho int (|r|^2 E - r r^T) about the centre of mass
  const Eigen::Matrix3d S = density * (second - vol * out.com * out.com.transpose());
  out.inertia = S.trace() * Eigen::Matrix3d::Identity() - S;
  return out;
}

ClumpId Model::add_clump(const ClumpSpec& spec) {
  if (spec.pos.empty() || spec.pos.size() != spec.radius.size())
    throw Error("clump: needs pebbles, with one radius per position");
  require_positive("clump", "density", spec.density);
  require_range("clump", "damp", spec.damp, 0, 1);
  if (spec.grid < 8) throw Error("clump: grid must be >= 8");
  for (std::size_t i = 0; i < spec.pos.size(); ++i) {
    require_finite("clump pebble " + std::to_string(i + 1), "pos", spec.pos[i]);
    require_positive("clump pebble " + std::to_string(i + 1), "radius", spec.radius[i]);
  }
  const MassProperties mp = union_mass_properties(spec.pos, spec.radius, spec.density, spec.grid);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(mp.inertia);
  Eigen::Matrix3d R = eig.eigenvectors();
  if (R.determinant() < 0) R.col(2) *= -1;  // a proper rotation
  Clump c;
  c.mass = mp.mass;
  c.inertia = eig.eigenvalues();
  c.q = Eigen::Quaterniond(R);
  c.pos = mp.com;
  c.vel = spec.vel;
  c.damp = spec.damp;
  c.L = R * c.inertia.asDiagonal() * R.transpose() * spec.spin;
  const std::int32_t index = std::int32_t(clumps.size());
  for (std::size_t i = 0; i < spec.pos.size(); ++i) {
    BallSpec b;
    b.pos = spec.pos[i];
    b.radius = spec.radius[i];
    b.density = spec.density;
    b.vel = spec.vel + spec.spin.cross(spec.pos[i] - mp.com);
    b.spin = spec.spin;
    b.groups = spec.groups;
    const BallId id = add_ball(b);
    balls.clump[balls.slot(id)] = index;
    c.pebbles.push_back(id);
    c.body.push_back(R.transpose() * (spec.pos[i] - mp.com));
  }
  clumps.push_back(std::move(c));
  return ClumpId(index);
}

void Model::integrate_clumps(double dt) {
  for (Clump& c : clumps) {
    Vec3 F = c.mass * gravity, M = Vec3::Zero();
    for (BallId id : c.pebbles) {
      const std::uint32_t s = balls.slot(id);
      const Vec3 f = balls.force[s] + balls.applied_force[s];
      F += f;
      M += (balls.pos[s] - c.pos).cross(f) + balls.moment[s] + balls.applied_moment[s];
    }
    // local damping per component, as for balls
    const Vec3 w = c.spin();
    for (int k = 0; k < 3; ++k) {
      const double fd = c.vel[k] > 0 ? -c.damp * std::abs(F[k]) : (c.vel[k] < 0 ? c.damp * std::abs(F[k]) : 0.0);
      const double md = w[k] > 0 ? -c.damp * std::abs(M[k]) : (w[k] < 0 ? c.damp * std::abs(M[k]) : 0.0);
      c.vel[k] += (F[k] + fd) / c.mass * dt;
      c.L[k] += (M[k] + md) * dt;
    }
    c.pos += c.vel * dt;
    // turn by the angular velocity of the half step (from the updated momentum)
    const Vec3 omega = c.spin();
    const double angle = omega.norm() * dt;
    if (angle > 0) c.q = (Eigen::Quaterniond(Eigen::AngleAxisd(angle, omega.normalized())) * c.q).normalized();
    const Eigen::Matrix3d R = c.q.toRotationMatrix();
    const Vec3 spin = c.spin();
    for (std::size_t i = 0; i < c.pebbles.size(); ++i) {
      const std::uint32_t s = balls.slot(c.pebbles[i]);
      const Vec3 x = c.pos + R * c.body[i];
      balls.disp[s] += x - balls.pos[s];
      balls.pos[s] = x;
      balls.vel[s] = c.vel + spin.cross(x - c.pos);
      balls.spin[s] = spin;
    }
  }
}

}  // namespace talus
