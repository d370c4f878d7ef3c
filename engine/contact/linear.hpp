#pragma once
// `linear`: linear springs in normal and shear with Coulomb friction, a reference gap,
// absolute or incremental normal force, optional normal and shear dashpots, stiffness
// from deformability (emod, kratio) or inherited from the pieces. physics.md, "Linear model".
#include <algorithm>
#include <cmath>
#include <string_view>
#include <vector>

#include "contact/field.hpp"
#include "contact/model_api.hpp"

namespace talus {

// The properties a group of contacts usually shares (one set per distinct value,
// property_table.hpp): 4 bytes a contact instead of 56.
struct LinearShared {
  double fric = 0, rgap = 0, dp_nratio = 0, dp_sratio = 0, emod = 0, kratio = 1;
  std::int64_t dp_mode = 0;
};

// (compared and hashed as bytes: no padding)
static_assert(sizeof(LinearShared) == 7 * 8);

struct LinearState {
  std::uint32_t shared = 0;        // its LinearShared set
  // per contact: a bond switches its contact's normal force to incremental
  std::int32_t lin_mode = 0;
  std::int64_t slip = 0;           // 1 while sliding
  // the stiffnesses, per contact: from emod and the pieces' radii, or set or inherited
  double kn = 0, ks = 0;
  // state
  double fn = 0;                   // normal spring force, compression positive
  Vec3 fs = Vec3::Zero();          // shear spring force on piece 2
};

static_assert(sizeof(LinearState) == 64, "every byte is paid per contact");

// Whether a set of the linear family has dashpots (then the contact group keeps their
// force, ForceResult::dashpot, as the field fd).
template <class P>
bool has_dashpot(const P& p) {
  return p.dp_nratio > 0 || p.dp_sratio > 0;
}

struct LinearModel {
  using State = LinearState;
  using Shared = LinearShared;
  static constexpr std::string_view name = "linear";
  static constexpr std::string_view doc =
      "Linear springs with Coulomb friction and optional dashpots (PFC's linear model).";
  static const std::vector<Field<Shared>>& shared_fields();
  static const std::vector<Field<State>>& fields();
  static void init(State& s, const Shared& p, const InitContext& c);
  static void force(State& s, const Shared& p, const Kinematics& k, ForceResult& out);
  static double strain_energy(const State& s, const Shared& p, const ContactGeometry&);
  static bool persistent(const State&) { return false; }
  static bool dashpot(const Shared& p) { return has_dashpot(p); }
  static bool force_lanes(State* const (&s)[kLanes], const Shared* const (&p)[kLanes], const KinematicsLanes& k,
                          LanesResult& out);
};

// The linear part, shared by the models built on it (rolling resistance, bonds).
const std::vector<Field<LinearShared>>& linear_shared_fields();
const std::vector<Field<LinearState>>& linear_fields();
void linear_init(LinearState& s, const LinearShared& p, const InitContext& c);

// A base model's field table for the State of a model that extends it.
template <class D, class B>
std::vector<Field<D>> inherited_fields(const std::vector<Field<B>>& base) {
  std::vector<Field<D>> out;
  for (const auto& f : base) {
    Field<D> g{f.info, {}};
    std::visit(
        [&](auto m) {
          using T = typename member_type<decltype(m)>::type;
          g.member = static_cast<T D::*>(m);
        },
        f.member);
    out.push_back(g);
  }
  return out;
}

// Timestep stiffness of a spring k with a dashpot of damping ratio beta: k over the
// critical-damping factor (sqrt(1+b^2) - b)^2; k itself, with no division, undamped.
inline double dashpot_timestep_stiffness(double k, double beta) {
  if (beta <= 0) return k;
  const double f = std::sqrt(1 + beta * beta) - beta;
  return k / (f * f);
}

// Shear spring update with a Coulomb limit, shared by the frictional models: rotates the
// spring force with the contact frame, adds -k dus, caps it at `limit` and books the slip
// energy. Returns whether it slid.
inline bool shear_with_friction(Vec3& fs, const Kinematics& k, const Vec3& dus, double stiffness,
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

// Normal and shear dashpots c = 2 beta sqrt(mc k) with PFC's modes (0 full, 1 no-tension
// normal, 2 no shear dashpot while sliding, 3 both): returns the dashpot force on piece 2
// and books its energy. `fn` is the spring's normal force (compression positive).
inline Vec3 dashpot_force(double fn, double kn, double ks, double beta_n, double beta_s,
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

// Springs disengaged (the pieces apart): no force, shear history and sliding reset. For
// the frictional laws' states (fn, fs, slip).
template <class S>
void disengage(S& s, ForceResult& out) {
  out.slip_changed = s.slip != 0;
  s.fn = 0;
  s.fs.setZero();
  s.slip = 0;
}

// The linear force law (PFC's linear model); inline so that every model built on it
// compiles it into its own contact loop (always: the flattened loop alone comes out 0.6 %
// longer in instructions).
[[gnu::always_inline]] inline void linear_force(LinearState& s, const LinearShared& p, const Kinematics& k,
                                                ForceResult& out) {
  const double vn = k.vrel.dot(k.n);  // > 0 while separating
  const Vec3 vs = k.vrel - vn * k.n;
  const double gs = k.gap - p.rgap;
  out.k_shear = dashpot_timestep_stiffness(s.ks, p.dp_sratio);
  out.k_tran = std::max(dashpot_timestep_stiffness(s.kn, p.dp_nratio), out.k_shear);
  if (gs >= 0) return disengage(s, out);
  if (s.lin_mode == 0)
    s.fn = -s.kn * gs;
  else
    s.fn = std::max(0.0, s.fn - s.kn * vn * k.dt);

  const std::int64_t was_slipping = s.slip;
  s.slip = shear_with_friction(s.fs, k, vs * k.dt, s.ks, p.fric * s.fn, out);
  out.slip_changed = s.slip != was_slipping;
  out.dashpot = dashpot_force(s.fn, s.kn, s.ks, p.dp_nratio, p.dp_sratio, p.dp_mode, s.slip, k, out);
  out.force = s.fn * k.n + s.fs + out.dashpot;
}

// linear_force for four ball-ball contacts at once, lane by lane in the scalar law's
// order, so each gets the same bits (tests/engine/test_lanes.cpp): for contacts not
// created this step, of sets without dashpots, while no energy is tracked. Returns false,
// changing nothing, when a lane needs what only the scalar law does (a normal that turned
// by more than 120 degrees in one step).
// (linear_force_lanes: for the models built on the linear one, with their frame turn,
// usable in every lane)
[[gnu::always_inline]] inline void linear_force_lanes(LinearState* const (&s)[kLanes],
                                                      const LinearShared* const (&p)[kLanes],
                                                      const KinematicsLanes& k, const FrameTurnLanes& turn,
                                                      LanesResult& out) {
  const D4 kn = per_lane([&](int l) { return s[l]->kn; }), ks = per_lane([&](int l) { return s[l]->ks; });
  const D4 fn_old = per_lane([&](int l) { return s[l]->fn; });
  const D4 fric = per_lane([&](int l) { return p[l]->fric; }), rgap = per_lane([&](int l) { return p[l]->rgap; });
  const M4 slip_old = {s[0]->slip, s[1]->slip, s[2]->slip, s[3]->slip};
  const M4 absolute = M4{s[0]->lin_mode, s[1]->lin_mode, s[2]->lin_mode, s[3]->lin_mode} == 0;
  const V4 fs_old = gather(s[0]->fs, s[1]->fs, s[2]->fs, s[3]->fs);
  const D4 zero = splat(0);

  const D4 vn = dot(k.vrel, k.n);
  const V4 vs = k.vrel - vn * k.n;
  const D4 gs = k.gap - rgap;
  out.k_shear = ks;
  out.k_tran = max4(kn, ks);
  const M4 engaged = ~(gs >= 0);
  const D4 fn = select(absolute, -kn * gs, max4(zero, fn_old - kn * vn * k.dt));
  // shear_with_friction
  const V4 dus = vs * k.dt;
  const D4 limit = fric * fn;
  const M4 unloaded = (limit <= 0) & (dot(fs_old, fs_old) == 0);
  const V4 fs_rot = select(dot(fs_old, fs_old) == 0, fs_old, turn(fs_old));
  const V4 fs_spring = fs_rot - ks * dus;
  const D4 mag2 = dot(fs_spring, fs_spring);
  const M4 sticks = (limit >= 0) & (mag2 <= limit * limit);
  const D4 mag = sqrt4(mag2);
  const V4 fs_slid = select(mag > 0, fs_spring * (limit / mag), V4{zero, zero, zero});
  const V4 fs = select(unloaded, fs_old, select(sticks, fs_spring, fs_slid));
  const M4 slip = (unloaded ? (ks > 0) & (dot(dus, dus) > 0) : ~sticks) & 1;

  const V4 none = {zero, zero, zero};
  const V4 force = fn * k.n + fs + none;
  out.force = select(engaged, force, none);
  out.moment = none;
  out.k_rot = zero;
  const M4 slip_new = engaged & slip;
  out.slip_changed = slip_new != slip_old;
  for (std::size_t l = 0; l < kLanes; ++l) {
    LinearState& x = *s[l];
    const bool on = engaged[l] != 0;
    x.fn = on ? fn[l] : 0.0;
    x.fs = on ? lane(fs, l) : Vec3::Zero();
    x.slip = slip_new[l];
  }
}
[[gnu::always_inline]] inline bool LinearModel::force_lanes(State* const (&s)[kLanes], const Shared* const (&p)[kLanes],
                                                          const KinematicsLanes& k, LanesResult& out) {
  const FrameTurnLanes turn(k);
  if (any(~turn.usable())) return false;
  linear_force_lanes(s, p, k, turn, out);
  return true;
}

// Energy stored in the linear springs.
inline double linear_energy(const LinearState& s) {
  return 0.5 * (s.kn > 0 ? s.fn * s.fn / s.kn : 0) + 0.5 * (s.ks > 0 ? s.fs.squaredNorm() / s.ks : 0);
}

}  // namespace talus
