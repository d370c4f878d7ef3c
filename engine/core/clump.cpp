#include "core/clump.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "core/model.hpp"
#include "core/random.hpp"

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

ClumpTemplate make_clump_template(const std::vector<Vec3>& pos, const std::vector<double>& radius, int grid) {
  if (pos.empty() || pos.size() != radius.size()) throw Error("clump: needs pebbles, with one radius per position");
  if (grid < 8) throw Error("clump: grid must be >= 8");
  for (std::size_t i = 0; i < pos.size(); ++i) {
    require_finite("clump pebble " + std::to_string(i + 1), "pos", pos[i]);
    require_positive("clump pebble " + std::to_string(i + 1), "radius", radius[i]);
  }
  const MassProperties mp = union_mass_properties(pos, radius, 1.0, grid);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(mp.inertia);
  Eigen::Matrix3d R = eig.eigenvectors();
  if (R.determinant() < 0) R.col(2) *= -1;  // a proper rotation
  ClumpTemplate t;
  t.volume = mp.mass;
  t.inertia = eig.eigenvalues();
  t.com = mp.com;
  t.frame = Eigen::Quaterniond(R);
  t.radius = radius;
  for (const Vec3& p : pos) t.body.push_back(R.transpose() * (p - mp.com));
  return t;
}

ClumpId Model::add_clump(const ClumpSpec& spec) {
  const ClumpTemplate t = make_clump_template(spec.pos, spec.radius, spec.grid);
  ClumpPlacement at;
  at.pos = t.com;
  at.q = t.frame;
  at.density = spec.density;
  at.vel = spec.vel;
  at.spin = spec.spin;
  at.damp = spec.damp;
  at.groups = spec.groups;
  return add_clump(t, at);
}

ClumpId Model::add_clump(const ClumpTemplate& shape, const ClumpPlacement& at) {
  require_positive("clump", "density", at.density);
  require_positive("clump", "scale", at.scale);
  require_range("clump", "damp", at.damp, 0, 1);
  require_finite("clump", "pos", at.pos);
  require_finite("clump", "vel", at.vel);
  require_finite("clump", "spin", at.spin);
  const double s = at.scale;
  const Eigen::Matrix3d R = at.q.normalized().toRotationMatrix();
  Clump c;
  c.mass = at.density * shape.volume * s * s * s;
  c.inertia = at.density * shape.inertia * (s * s * s * s * s);
  c.q = Eigen::Quaterniond(R);
  c.pos = at.pos;
  c.vel = at.vel;
  c.damp = at.damp;
  c.L = R * c.inertia.asDiagonal() * R.transpose() * at.spin;
  const std::int32_t index = std::int32_t(clumps.size());
  for (std::size_t i = 0; i < shape.body.size(); ++i) {
    BallSpec b;
    b.pos = at.pos + R * (s * shape.body[i]);
    b.radius = s * shape.radius[i];
    b.density = at.density;
    b.vel = at.vel + at.spin.cross(b.pos - at.pos);
    b.spin = at.spin;
    b.groups = at.groups;
    const BallId id = add_ball(b);
    balls.clump[balls.slot(id)] = index;
    c.pebbles.push_back(id);
    c.body.push_back(s * shape.body[i]);
  }
  clumps.push_back(std::move(c));
  return ClumpId(index);
}

void Model::replace_by_clumps(const ClumpTemplate& shape, const std::vector<BallId>& ids) {
  std::vector<ClumpPlacement> at(ids.size());
  for (std::size_t k = 0; k < ids.size(); ++k) {
    const std::uint32_t s = balls.slot(ids[k]);
    if (balls.clump[s] >= 0)
      throw Error("replace_by_clumps: ball " + std::to_string(ids[k]) + " is already a pebble of a clump");
    ClumpPlacement& p = at[k];
    const double r = balls.radius[s];
    p.pos = balls.pos[s];
    p.scale = std::cbrt(4.0 / 3.0 * kPi * r * r * r / shape.volume);
    // a uniform random rotation (Shoemake 1992, from three uniform numbers)
    const double u1 = uniform01(rng), u2 = 2 * kPi * uniform01(rng), u3 = 2 * kPi * uniform01(rng);
    const double a = std::sqrt(1 - u1), b = std::sqrt(u1);
    p.q = Eigen::Quaterniond(b * std::cos(u3), a * std::sin(u2), a * std::cos(u2), b * std::sin(u3));
    p.density = balls.density[s];
    p.vel = balls.vel[s];
    p.spin = balls.spin[s];
    p.damp = balls.damp[s];
    p.groups = balls.groups[s];
  }
  delete_balls(ids);
  for (const ClumpPlacement& p : at) add_clump(shape, p);
}

void Model::integrate_clumps(double dt) {
  for (Clump& c : clumps) {
    Vec3 F = c.mass * gravity, M = Vec3::Zero();
    for (BallId id : c.pebbles) {
      const std::uint32_t s = balls.slot(id);
      const Vec3 f = balls.force[s] + balls.applied_force_at(s);
      F += f;
      M += (balls.pos[s] - c.pos).cross(f) + balls.moment[s] + balls.applied_moment_at(s);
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
