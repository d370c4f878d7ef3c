// Motion: central-difference (velocity-Verlet) update of the balls with gravity, applied
// loads, local non-viscous damping and fixity, and the rigid motion of the walls.
#include <cmath>
#include <limits>

#include "core/det_sum.hpp"
#include "core/error.hpp"
#include "core/model.hpp"

namespace talus {

namespace {
// Local damping F_d = -alpha |F| sign(v) (physics.md), per component.
inline Vec3 local_damping(const Vec3& F, const Vec3& v, double alpha) {
  Vec3 fd;
  for (int k = 0; k < 3; ++k)
    fd[k] = v[k] > 0 ? -alpha * std::abs(F[k]) : (v[k] < 0 ? alpha * std::abs(F[k]) : 0.0);
  return fd;
}
// v += (F + F_d)/m dt for the free components (fixity bits `fix`, shifted to 0..2).
inline Vec3 advance(Vec3& v, const Vec3& F, double inv_m, double alpha, double dt, unsigned fix) {
  const Vec3 fd = alpha > 0 ? local_damping(F, v, alpha) : Vec3::Zero();
  const Vec3 dv = (F + fd) * (inv_m * dt);
  if (fix == 0) {
    v += dv;
    return fd;
  }
  Vec3 held = fd;
  for (int k = 0; k < 3; ++k) {
    if (fix & (1u << k)) held[k] = 0;
    else v[k] += dv[k];
  }
  return held;
}
}  // namespace

void Model::integrate(double dt) {
  const std::size_t n = balls.size();
  const std::uint64_t none = std::numeric_limits<std::uint64_t>::max();
  std::uint64_t bad = none;  // lowest id of a ball that went unstable
  std::vector<double> damp_work, body_work;
  if (energy_tracking) damp_work.assign(n, 0.0), body_work.assign(n, 0.0);
  const bool applied = balls.has_applied();
#pragma omp parallel for schedule(static) reduction(min : bad)
  for (std::size_t s = 0; s < n; ++s) {
    if ((balls.flags[s] & kGhost) || balls.clump[s] >= 0) continue;  // pebbles move with their clump
    const double m = balls.mass(s), alpha = relaxing_ ? 0.0 : balls.damp[s];
    const unsigned fix = balls.fix[s];
    const Vec3 body = (applied ? balls.applied_force[s] : Vec3::Zero()) + m * gravity;
    const Vec3 F = balls.force[s] + body;
    const Vec3 M = applied ? Vec3(balls.moment[s] + balls.applied_moment[s]) : balls.moment[s];
    Vec3& v = balls.vel[s];
    Vec3& w = balls.spin[s];
    Vec3 fd = Vec3::Zero(), md = Vec3::Zero();  // damping force and moment
    if (alpha == 0 && fix == 0) {
      // The common case, a free undamped ball: the same arithmetic, fewer branches.
      v += F * ((1.0 / m) * dt);
      w += M * ((1.0 / balls.inertia(s)) * dt);
    } else {
      fd = advance(v, F, 1.0 / m, alpha, dt, fix & 7u);
      md = advance(w, M, 1.0 / balls.inertia(s), alpha, dt, fix >> 3);
    }
    const Vec3 dx = v * dt;
    balls.pos[s] += dx;
    balls.disp[s] += dx;
    if (energy_tracking) {
      damp_work[s] = -(fd.dot(dx) + md.dot(w * dt));
      body_work[s] = body.dot(dx) + (applied ? balls.applied_moment[s].dot(w * dt) : 0.0);
    }
    // (written so that a NaN step counts as too long)
    if (!(dx.squaredNorm() <= balls.radius[s] * balls.radius[s])) bad = std::min(bad, balls.id[s]);
  }
  if (bad != none) {
    const std::uint32_t s = balls.slot(bad);
    const bool finite = balls.pos[s].allFinite();
    throw InstabilityError(
        "unstable run: ball " + std::to_string(bad) +
            (finite ? " moved " + format_value((balls.vel[s] * dt).norm()) +
                          " m in one step, more than its radius " + format_value(balls.radius[s]) + " m"
                    : " reached a non-finite position") +
            ", at step " + std::to_string(step_ + 1) + " with time step " + format_value(dt) +
            " s. Likely cause: the time step is too large for the contact stiffness or the "
            "ball's mass (use the automatic time step, or a smaller fixed one), or a "
            "property (stiffness, density, applied load) is far off.",
        bad, step_ + 1, dt);
  }
  if (energy_tracking) {
    energy_.local_damping += det_sum<double>(n, [&](std::size_t s) { return damp_work[s]; });
    energy_.body_work += det_sum<double>(n, [&](std::size_t s) { return body_work[s]; });
  }
}

void Model::move_walls(double dt) {
  for (std::size_t k = 0; k < walls.size(); ++k) {
    Wall& w = walls[k];
    if (w.controller) w.controller(w, time_, dt);
    require_finite("wall '" + w.name + "'", "velocity", w.velocity);
    require_finite("wall '" + w.name + "'", "spin", w.spin);
    if (w.velocity.squaredNorm() == 0 && w.spin.squaredNorm() == 0) continue;
    double reach = 0;
    for (const auto& v : w.vertices) reach = std::max(reach, (v - w.pivot).norm());
    wall_travel_[k] += (w.velocity.norm() + w.spin.norm() * reach) * dt;
    // Work of the wall on the balls: minus the contact force on the wall times its motion.
    if (energy_tracking)
      energy_.boundary_work -= w.force.dot(w.velocity * dt) + w.moment.dot(w.spin * dt);
    w.move(dt);
  }
}

}  // namespace talus
