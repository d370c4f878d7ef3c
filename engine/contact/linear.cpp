#include "contact/linear.hpp"
#include "contact/contact_group.hpp"

#include <cmath>

namespace talus {

const std::vector<Field<LinearShared>>& linear_shared_fields() {
  using P = LinearShared;
  static const std::vector<Field<P>> f = {
      prop(&P::fric, "fric", "-", 0, 0, kInf, "friction coefficient", Inherit::Min),
      prop(&P::rgap, "rgap", "m", 0, -kInf, kInf,
           "reference gap: the springs engage when the gap falls below it"),
      prop(&P::dp_nratio, "dp_nratio", "-", 0, 0, kInf, "normal critical damping ratio"),
      prop(&P::dp_sratio, "dp_sratio", "-", 0, 0, kInf, "shear critical damping ratio"),
      prop_int(&P::dp_mode, "dp_mode", 0, 0, 3,
               "dashpots: 0 full, 1 no-tension normal, 2 no shear dashpot while sliding, 3 both"),
      prop(&P::emod, "emod", "Pa", 0, 0, kInf,
           "effective modulus E*; when > 0, kn = pi r^2 E*/L and ks = kn/kratio"),
      prop(&P::kratio, "kratio", "-", 1, 1e-12, kInf, "normal-to-shear stiffness ratio"),
  };
  return f;
}

const std::vector<Field<LinearState>>& linear_fields() {
  using S = LinearState;
  static const std::vector<Field<S>> f = {
      prop(&S::kn, "kn", "N/m", 0, 0, kInf, "normal stiffness", Inherit::Series),
      prop(&S::ks, "ks", "N/m", 0, 0, kInf, "shear stiffness", Inherit::Series),
      prop_int(&S::lin_mode, "lin_mode", 0, 0, 1,
               "normal force: 0 absolute (kn times overlap), 1 incremental"),
      state(&S::fn, "fn", "N", "normal spring force, compression positive"),
      state_vec(&S::fs, "fs", "N", "shear spring force on piece 2"),
      state_int(&S::slip, "slip", "1 while the contact slides"),
  };
  return f;
}

void linear_init(LinearState& s, const LinearShared& p, const InitContext& c) {
  if (p.emod > 0) {
    // Deformability (physics.md): A = pi r^2, r = min(R1, R2), L = R1 + R2 (facet: r = L = R).
    const double r = c.type == ContactType::BallFacet ? c.r1 : std::min(c.r1, c.r2);
    const double L = c.type == ContactType::BallFacet ? c.r1 : c.r1 + c.r2;
    s.kn = kPi * r * r * p.emod / L;
    s.ks = s.kn / p.kratio;
  }
}

const std::vector<Field<LinearShared>>& LinearModel::shared_fields() { return linear_shared_fields(); }
const std::vector<Field<LinearState>>& LinearModel::fields() { return linear_fields(); }
void LinearModel::init(State& s, const Shared& p, const InitContext& c) { linear_init(s, p, c); }
void LinearModel::force(State& s, const Shared& p, const Kinematics& k, ForceResult& out) {
  linear_force(s, p, k, out);
}
double LinearModel::strain_energy(const State& s, const Shared&, const ContactGeometry&) {
  return linear_energy(s);
}

// The contact loop is compiled here, beside the force law, so that the law inlines into it.
template class ContactGroup<LinearModel>;

}  // namespace talus
