#include "contact/linear.hpp"

#include <cmath>

namespace talus {

const std::vector<Field<LinearState>>& linear_fields() {
  using S = LinearState;
  static const std::vector<Field<S>> f = {
      prop(&S::kn, "kn", "N/m", 0, 0, kInf, "normal stiffness", Inherit::Series),
      prop(&S::ks, "ks", "N/m", 0, 0, kInf, "shear stiffness", Inherit::Series),
      prop(&S::fric, "fric", "-", 0, 0, kInf, "friction coefficient", Inherit::Min),
      prop(&S::rgap, "rgap", "m", 0, -kInf, kInf,
           "reference gap: the springs engage when the gap falls below it"),
      prop_int(&S::lin_mode, "lin_mode", 0, 0, 1,
               "normal force: 0 absolute (kn times overlap), 1 incremental"),
      prop(&S::dp_nratio, "dp_nratio", "-", 0, 0, kInf, "normal critical damping ratio"),
      prop(&S::dp_sratio, "dp_sratio", "-", 0, 0, kInf, "shear critical damping ratio"),
      prop_int(&S::dp_mode, "dp_mode", 0, 0, 3,
               "dashpots: 0 full, 1 no-tension normal, 2 no shear dashpot while sliding, 3 both"),
      prop(&S::emod, "emod", "Pa", 0, 0, kInf,
           "effective modulus E*; when > 0, kn = pi r^2 E*/L and ks = kn/kratio"),
      prop(&S::kratio, "kratio", "-", 1, 1e-12, kInf, "normal-to-shear stiffness ratio"),
      state(&S::fn, "fn", "N", "normal spring force, compression positive"),
      state_vec(&S::fs, "fs", "N", "shear spring force on piece 2"),
      state_vec(&S::fd, "fd", "N", "dashpot force on piece 2"),
      state_int(&S::slip, "slip", "1 while the contact slides"),
  };
  return f;
}

void linear_init(LinearState& s, const InitContext& c) {
  if (s.emod > 0) {
    // Deformability (physics.md): A = pi r^2, r = min(R1, R2), L = R1 + R2 (facet: r = L = R).
    const double r = c.type == ContactType::BallFacet ? c.r1 : std::min(c.r1, c.r2);
    const double L = c.type == ContactType::BallFacet ? c.r1 : c.r1 + c.r2;
    s.kn = kPi * r * r * s.emod / L;
    s.ks = s.kn / s.kratio;
  }
}

double dashpot_timestep_factor(double beta) {
  if (beta <= 0) return 1;
  const double f = std::sqrt(1 + beta * beta) - beta;
  return f * f;
}

bool shear_with_friction(Vec3& fs, const Kinematics& k, const Vec3& dus, double stiffness,
                         double limit, ForceResult& out) {
  // Frictionless (or unloaded) with no spring force left: the force stays zero and no
  // energy is stored or dissipated; the same result as the general path, much cheaper.
  if (limit <= 0 && fs.squaredNorm() == 0) return stiffness > 0 && dus.squaredNorm() > 0;
  const Vec3 fs_rot = rotate_into_plane(fs, k);
  fs = fs_rot - stiffness * dus;
  const double mag2 = fs.squaredNorm();
  if (limit >= 0 && mag2 <= limit * limit) return false;
  const double mag = std::sqrt(mag2);
  fs = mag > 0 ? Vec3(fs * (limit / mag)) : Vec3::Zero();
  // Slip energy: the shear work not stored in the spring.
  const Vec3 elastic = stiffness > 0 ? Vec3((fs_rot - fs) / stiffness) : Vec3::Zero();
  out.de_slip += -0.5 * (fs_rot + fs).dot(dus - elastic);
  return true;
}

Vec3 dashpot_force(double fn, double kn, double ks, double beta_n, double beta_s,
                   std::int64_t mode, bool sliding, const Kinematics& k, ForceResult& out) {
  if (beta_n <= 0 && beta_s <= 0) return Vec3::Zero();
  const double vn = k.vrel.dot(k.n);
  const Vec3 vs = k.vrel - vn * k.n;
  double fdn = 0;
  Vec3 fds = Vec3::Zero();
  if (beta_n > 0) {
    fdn = -2 * beta_n * std::sqrt(k.mc() * kn) * vn;
    if ((mode == 1 || mode == 3) && fn + fdn < 0) fdn = -fn;
  }
  if (beta_s > 0 && !((mode == 2 || mode == 3) && sliding))
    fds = -2 * beta_s * std::sqrt(k.mc() * ks) * vs;
  const Vec3 fd = fdn * k.n + fds;
  out.de_dashpot += -fd.dot(k.vrel) * k.dt;
  return fd;
}

void linear_force(LinearState& s, const Kinematics& k, ForceResult& out) {
  const double vn = k.vrel.dot(k.n);  // > 0 while separating
  const Vec3 vs = k.vrel - vn * k.n;
  const double gs = k.gap - s.rgap;
  out.k_tran = std::max(s.kn / dashpot_timestep_factor(s.dp_nratio),
                        s.ks / dashpot_timestep_factor(s.dp_sratio));
  if (gs >= 0) {
    // Springs disengaged: no force, history reset.
    out.slip_changed = s.slip != 0;
    s.fn = 0;
    s.fs.setZero();
    s.fd.setZero();
    s.slip = 0;
    return;
  }
  if (s.lin_mode == 0)
    s.fn = -s.kn * gs;
  else
    s.fn = std::max(0.0, s.fn - s.kn * vn * k.dt);

  const std::int64_t was_slipping = s.slip;
  s.slip = shear_with_friction(s.fs, k, vs * k.dt, s.ks, s.fric * s.fn, out);
  out.slip_changed = s.slip != was_slipping;
  s.fd = dashpot_force(s.fn, s.kn, s.ks, s.dp_nratio, s.dp_sratio, s.dp_mode, s.slip, k, out);
  out.force = s.fn * k.n + s.fs + s.fd;
  out.e_strain = 0.5 * (s.kn > 0 ? s.fn * s.fn / s.kn : 0) +
                 0.5 * (s.ks > 0 ? s.fs.squaredNorm() / s.ks : 0);
}

const std::vector<Field<LinearState>>& LinearModel::fields() { return linear_fields(); }
void LinearModel::init(State& s, const InitContext& c) { linear_init(s, c); }
void LinearModel::force(State& s, const Kinematics& k, ForceResult& out) {
  linear_force(s, k, out);
}

}  // namespace talus
