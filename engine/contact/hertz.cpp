#include "contact/hertz.hpp"
#include "contact/contact_group.hpp"

#include <cmath>

namespace talus {

const std::vector<Field<HertzShared>>& HertzModel::shared_fields() {
  using P = HertzShared;
  static const std::vector<Field<P>> f = {
      prop(&P::hz_shear, "hz_shear", "Pa", 0, 0, kInf, "shear modulus G of the pieces",
           Inherit::Mean),
      prop(&P::hz_poiss, "hz_poiss", "-", 0, -1, 0.5, "Poisson's ratio nu of the pieces",
           Inherit::Mean),
      prop(&P::fric, "fric", "-", 0, 0, kInf, "friction coefficient", Inherit::Min),
      prop(&P::dp_nratio, "dp_nratio", "-", 0, 0, kInf, "normal critical damping ratio"),
      prop(&P::dp_sratio, "dp_sratio", "-", 0, 0, kInf, "shear critical damping ratio"),
      prop_int(&P::dp_mode, "dp_mode", 0, 0, 3,
               "dashpots: 0 full, 1 no-tension normal, 2 no shear dashpot while sliding, 3 both"),
  };
  return f;
}

const std::vector<Field<HertzState>>& HertzModel::fields() {
  using S = HertzState;
  static const std::vector<Field<S>> f = {
      state(&S::e_star, "e_star", "Pa", "effective modulus E* (1/E* = sum (1-nu^2)/E)"),
      state(&S::g_star, "g_star", "Pa", "effective shear modulus G* (1/G* = sum (2-nu)/G)"),
      state(&S::r_star, "r_star", "m", "effective radius R1 R2/(R1 + R2); a facet: R1"),
      state(&S::fn, "fn", "N", "normal force, compression positive"),
      state_vec(&S::fs, "fs", "N", "shear force on piece 2"),
      state_int(&S::slip, "slip", "1 while the contact slides"),
  };
  return f;
}

void HertzModel::init(State& s, const Shared& p, const InitContext& c) {
  // Young's modulus from G and nu; a facet is rigid and adds nothing to the compliance.
  const double E = 2 * p.hz_shear * (1 + p.hz_poiss);
  const int bodies = c.type == ContactType::BallFacet ? 1 : 2;
  s.e_star = E > 0 ? E / (bodies * (1 - p.hz_poiss * p.hz_poiss)) : 0;
  s.g_star = p.hz_shear > 0 ? p.hz_shear / (bodies * (2 - p.hz_poiss)) : 0;
  s.r_star = c.type == ContactType::BallFacet ? c.r1 : c.r1 * c.r2 / (c.r1 + c.r2);
}

void HertzModel::force(State& s, const Shared& p, const Kinematics& k, ForceResult& out) {
  const double delta = -k.gap;
  if (delta <= 0) return disengage(s, out);
  const double vn = k.vrel.dot(k.n);
  const Vec3 vs = k.vrel - vn * k.n;
  const double a = std::sqrt(s.r_star * delta);      // contact radius
  const double kn_t = 2 * s.e_star * a;               // dFn/d delta
  const double ks_t = 8 * s.g_star * a;               // Mindlin
  s.fn = 4.0 / 3.0 * s.e_star * a * delta;
  out.k_shear = dashpot_timestep_stiffness(ks_t, p.dp_sratio);
  out.k_tran = std::max(dashpot_timestep_stiffness(kn_t, p.dp_nratio), out.k_shear);

  const std::int32_t was = s.slip;
  s.slip = shear_with_friction(s.fs, k, vs * k.dt, ks_t, p.fric * s.fn, out);
  out.slip_changed = s.slip != was;
  out.dashpot = dashpot_force(s.fn, kn_t, ks_t, p.dp_nratio, p.dp_sratio, p.dp_mode, s.slip, k, out);
  out.force = s.fn * k.n + s.fs + out.dashpot;
}

double HertzModel::strain_energy(const State& s, const Shared&, const ContactGeometry& g) {
  const double delta = -g.gap;
  if (delta <= 0) return 0;
  const double ks_t = 8 * s.g_star * std::sqrt(s.r_star * delta);
  // Normal: the integral of Fn d delta, (2/5) Fn delta; shear: the spring at its tangent stiffness.
  return 0.4 * s.fn * delta + (ks_t > 0 ? 0.5 * s.fs.squaredNorm() / ks_t : 0);
}

// The contact loop is compiled here, beside the force law, so that the law inlines into it.
template class ContactGroup<HertzModel>;

}  // namespace talus
