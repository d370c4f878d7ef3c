#pragma once
// `linearpbond`: the linear model in parallel with a linear parallel bond, a cemented
// disc of radius pb_rmul * min(R1, R2) that carries force and moment incrementally until
// its edge stresses reach the tensile or the shear strength (PFC's linear parallel bond
// model; physics.md, "Linear parallel bond").
#include "contact/linear.hpp"

namespace talus {

struct LinearPBondShared : LinearShared {
  double pb_rmul = 1, pb_emod = 0, pb_kratio = 1, pb_mcf = 1;
  double pb_ten = 0, pb_coh = 0, pb_fa = 0;
};

static_assert(sizeof(LinearPBondShared) == 14 * 8, "compared as bytes: no padding");

struct LinearPBondState : LinearState {
  // bond stiffnesses, per contact: from pb_emod and the pieces' radii, or set directly
  double pb_kn = 0, pb_ks = 0;
  // bond state
  double pb_fn = 0;              // bond normal force, compression positive
  Vec3 pb_fs = Vec3::Zero();     // bond shear force on piece 2
  double pb_mt = 0;              // twisting moment on piece 2, along the normal
  Vec3 pb_mb = Vec3::Zero();     // bending moment on piece 2, in the contact plane
  std::int64_t pb_state = 0;     // 0 unbonded, 1 broken in tension, 2 in shear, 3 bonded
};

static_assert(sizeof(LinearPBondState) == 152, "every byte is paid per bond");

struct LinearPBondModel {
  using State = LinearPBondState;
  using Shared = LinearPBondShared;
  static constexpr std::string_view name = "linearpbond";
  static constexpr std::string_view doc =
      "Linear model plus a linear parallel bond that fails in tension or shear (PFC's linearpbond).";
  enum BondState : std::int64_t { Unbonded = 0, BrokenTension = 1, BrokenShear = 2, Bonded = 3 };
  static const std::vector<Field<Shared>>& shared_fields();
  static const std::vector<Field<State>>& fields();
  // the edge stresses pb_sigma and pb_tau, from the bond's forces and its disc
  static const std::vector<DerivedField<State, Shared>>& derived_fields();
  static void init(State& s, const Shared& p, const InitContext& c);
  static void force(State& s, const Shared& p, const Kinematics& k, ForceResult& out);
  static bool force_lanes(State* const (&s)[kLanes], const Shared* const (&p)[kLanes], const KinematicsLanes& k,
                          LanesResult& out);
  static double strain_energy(const State& s, const Shared& p, const ContactGeometry& g);
  static bool persistent(const State& s) { return s.pb_state == Bonded; }
  static bool dashpot(const Shared& p) { return has_dashpot(p); }
  // At bonding the bond starts unloaded and the linear part switches to incremental mode
  // at zero force, so overlaps present at bonding time create no force.
  static void bond(State& s, const Shared& p);
  static void unbond(State& s, const Shared& p);
};

}  // namespace talus
