#include "contact/linearpbond.hpp"
#include "contact/contact_group.hpp"

#include <algorithm>
#include <cmath>

namespace talus {

namespace {

void clear_bond(LinearPBondState& s) {
  s.pb_fn = 0;
  s.pb_fs.setZero();
  s.pb_mt = 0;
  s.pb_mb.setZero();
}

// Bond geometry: radius, area, moment of inertia and polar moment of the disc, and the
// factors that turn its forces into edge stresses (one division for all three).
struct Disc {
  double R, A, I, J;
  double per_A, R_per_I, R_per_J;  // 1/A, R/I, R/J
};
Disc disc(const LinearPBondShared& p, double r1, double r2, ContactType t) {
  const double R = p.pb_rmul * (t == ContactType::BallFacet ? r1 : std::min(r1, r2));
  const double R2 = R * R, A = kPi * R2;
  const double u = 1 / (A * R);  // 1/(pi R^3)
  return {R, A, A * R2 / 4, A * R2 / 2, u * R, 4 * u, 2 * u};
}

double over(double x, double k) { return k > 0 ? x / k : 0; }

// A bond's axial stress, tension positive, and its edge stresses: sigma (axial plus
// bending) and tau (shear plus twist), physics.md.
double axial_stress(const LinearPBondState& s, const Disc& d) { return -s.pb_fn * d.per_A; }
struct EdgeStress {
  double sigma, tau;
};
EdgeStress edge_stress(const LinearPBondState& s, const LinearPBondShared& p, const Disc& d) {
  return {axial_stress(s, d) + p.pb_mcf * s.pb_mb.norm() * d.R_per_I,
          s.pb_fs.norm() * d.per_A + p.pb_mcf * std::abs(s.pb_mt) * d.R_per_J};
}

// Whether a + |v| c >= limit (c >= 0): the edge-stress tests, without the square root.
bool reaches(double a, const Vec3& v, double c, double limit) {
  const double rest = limit - a;
  return rest <= 0 || v.squaredNorm() * (c * c) >= rest * rest;
}

double bond_energy(const LinearPBondState& s, const Disc& d) {
  return 0.5 * (over(s.pb_fn * s.pb_fn, s.pb_kn * d.A) + over(s.pb_fs.squaredNorm(), s.pb_ks * d.A) +
                over(s.pb_mt * s.pb_mt, s.pb_ks * d.J) + over(s.pb_mb.squaredNorm(), s.pb_kn * d.I));
}

}  // namespace

const std::vector<Field<LinearPBondShared>>& LinearPBondModel::shared_fields() {
  using P = LinearPBondShared;
  static const std::vector<Field<P>> f = [] {
    auto v = inherited_fields<P>(linear_shared_fields());
    const std::vector<Field<P>> bond = {
        prop(&P::pb_rmul, "pb_rmul", "-", 1, 1e-6, kInf, "bond radius multiplier: Rbar = pb_rmul min(R1, R2)"),
        prop(&P::pb_emod, "pb_emod", "Pa", 0, 0, kInf,
             "bond modulus E*; when > 0, pb_kn = E*/L (L = R1 + R2, facet: R) and pb_ks = pb_kn/pb_kratio"),
        prop(&P::pb_kratio, "pb_kratio", "-", 1, 1e-12, kInf, "bond normal-to-shear stiffness ratio"),
        prop(&P::pb_mcf, "pb_mcf", "-", 1, 0, 1, "moment contribution factor of the edge stresses"),
        prop(&P::pb_ten, "pb_ten", "Pa", 0, 0, kInf, "tensile strength"),
        prop(&P::pb_coh, "pb_coh", "Pa", 0, 0, kInf, "cohesion of the shear strength c - sigma tan(phi)"),
        prop(&P::pb_fa, "pb_fa", "deg", 0, 0, 89.999, "friction angle of the shear strength"),
    };
    v.insert(v.end(), bond.begin(), bond.end());
    return v;
  }();
  return f;
}

const std::vector<Field<LinearPBondState>>& LinearPBondModel::fields() {
  using S = LinearPBondState;
  static const std::vector<Field<S>> f = [] {
    auto v = inherited_fields<S>(linear_fields());
    const std::vector<Field<S>> bond = {
        prop(&S::pb_kn, "pb_kn", "Pa/m", 0, 0, kInf, "bond normal stiffness per area"),
        prop(&S::pb_ks, "pb_ks", "Pa/m", 0, 0, kInf, "bond shear stiffness per area"),
        state_int(&S::pb_state, "pb_state", "0 unbonded, 1 broken in tension, 2 broken in shear, 3 bonded"),
        state(&S::pb_fn, "pb_fn", "N", "bond normal force, compression positive"),
        state_vec(&S::pb_fs, "pb_fs", "N", "bond shear force on piece 2"),
        state(&S::pb_mt, "pb_mt", "N m", "bond twisting moment on piece 2 (along the normal)"),
        state_vec(&S::pb_mb, "pb_mb", "N m", "bond bending moment on piece 2"),
    };
    v.insert(v.end(), bond.begin(), bond.end());
    return v;
  }();
  return f;
}

const std::vector<DerivedField<LinearPBondState, LinearPBondShared>>& LinearPBondModel::derived_fields() {
  using S = LinearPBondState;
  using P = LinearPBondShared;
  // (a bond that is not in place carries nothing: zero, as its cleared forces give)
  static const std::vector<DerivedField<S, P>> f = {
      derived_field<S, P>("pb_sigma", "Pa", "edge normal stress, tension positive (from the bond's force and moment)",
                          [](const S& s, const P& p, const ContactGeometry& g) {
                            return s.pb_state == Bonded ? edge_stress(s, p, disc(p, g.r1, g.r2, g.type)).sigma : 0.0;
                          }),
      derived_field<S, P>("pb_tau", "Pa", "edge shear stress (from the bond's force and moment)",
                          [](const S& s, const P& p, const ContactGeometry& g) {
                            return s.pb_state == Bonded ? edge_stress(s, p, disc(p, g.r1, g.r2, g.type)).tau : 0.0;
                          }),
  };
  return f;
}

void LinearPBondModel::init(State& s, const Shared& p, const InitContext& c) {
  linear_init(s, p, c);
  if (p.pb_emod > 0) {
    const double L = c.type == ContactType::BallFacet ? c.r1 : c.r1 + c.r2;
    s.pb_kn = p.pb_emod / L;
    s.pb_ks = s.pb_kn / p.pb_kratio;
  }
}

void LinearPBondModel::bond(State& s, const Shared&) {
  clear_bond(s);
  s.pb_state = Bonded;
  s.lin_mode = 1;
  s.fn = 0;
  s.fs.setZero();
}

void LinearPBondModel::unbond(State& s, const Shared&) {
  clear_bond(s);
  s.pb_state = Unbonded;
}

void LinearPBondModel::force(State& s, const Shared& p, const Kinematics& k, ForceResult& out) {
  linear_force(s, p, k, out);
  if (s.pb_state != Bonded) return;
  const Disc d = disc(p, k.r1, k.r2, k.type);
  const double vn = k.vrel.dot(k.n);
  const Vec3 vs = k.vrel - vn * k.n;
  const double wt = k.wrel.dot(k.n);
  const Vec3 wb = k.wrel - wt * k.n;
  // Incremental update in the rotating contact frame (physics.md).
  s.pb_fn -= s.pb_kn * d.A * vn * k.dt;
  const FrameTurn turn(k);
  s.pb_fs = turn(s.pb_fs) - s.pb_ks * d.A * k.dt * vs;
  s.pb_mt -= s.pb_ks * d.J * wt * k.dt;
  s.pb_mb = turn(s.pb_mb) - s.pb_kn * d.I * k.dt * wb;
  // sigma >= pb_ten, or tau >= c - axial tan(phi) (no tan per bond per step for the usual
  // friction angle 0)
  const double axial = axial_stress(s, d);
  std::int64_t broke = Bonded;
  if (reaches(axial, s.pb_mb, p.pb_mcf * d.R_per_I, p.pb_ten)) {
    broke = BrokenTension;
  } else {
    const double strength = p.pb_fa > 0 ? p.pb_coh - axial * std::tan(p.pb_fa * kPi / 180) : p.pb_coh;
    if (reaches(p.pb_mcf * std::abs(s.pb_mt) * d.R_per_J, s.pb_fs, d.per_A, strength)) broke = BrokenShear;
  }
  if (broke != Bonded) {
    if (out.breaks)
      out.breaks->push_back({0, -1, std::uint8_t(broke), k.point, d.R, bond_energy(s, d)});
    clear_bond(s);
    s.pb_state = broke;
    return;
  }
  out.force += s.pb_fn * k.n + s.pb_fs;
  out.moment += s.pb_mt * k.n + s.pb_mb;
  out.k_tran += std::max(s.pb_kn, s.pb_ks) * d.A;
  out.k_shear += s.pb_ks * d.A;
  out.k_rot += std::max(s.pb_kn * d.I, s.pb_ks * d.J);
}

// force() for four ball-ball contacts of an earlier step, lane by lane in its order: the
// same bits. The bonds first, kept aside: a batch where one fails is declined (force()
// records the failure), as is a normal that turned by more than 120 degrees.
bool LinearPBondModel::force_lanes(State* const (&s)[kLanes], const Shared* const (&p)[kLanes],
                                   const KinematicsLanes& k, LanesResult& out) {
  const FrameTurnLanes turn(k);
  if (any(~turn.usable())) return false;
  const M4 bonded = M4{s[0]->pb_state, s[1]->pb_state, s[2]->pb_state, s[3]->pb_state} == std::int64_t(Bonded);
  // disc(), lane by lane
  const D4 rmul = per_lane([&](int l) { return p[l]->pb_rmul; });
  const D4 R = rmul * select(k.r2 < k.r1, k.r2, k.r1), R2 = R * R, A = kPi * R2;
  const D4 u = 1 / (A * R), I = A * R2 / 4, J = A * R2 / 2, per_A = u * R, R_per_I = 4 * u, R_per_J = 2 * u;
  const D4 kn = per_lane([&](int l) { return s[l]->pb_kn; }), ks = per_lane([&](int l) { return s[l]->pb_ks; });
  const D4 vn = dot(k.vrel, k.n);
  const V4 vs = k.vrel - vn * k.n;
  const D4 wt = dot(k.wrel, k.n);
  const V4 wb = k.wrel - wt * k.n;
  const D4 fn = per_lane([&](int l) { return s[l]->pb_fn; }) - kn * A * vn * k.dt;
  const V4 fs_old = gather(s[0]->pb_fs, s[1]->pb_fs, s[2]->pb_fs, s[3]->pb_fs);
  const V4 mb_old = gather(s[0]->pb_mb, s[1]->pb_mb, s[2]->pb_mb, s[3]->pb_mb);
  const V4 fs = select(dot(fs_old, fs_old) == 0, fs_old, turn(fs_old)) - ks * A * k.dt * vs;
  const D4 mt = per_lane([&](int l) { return s[l]->pb_mt; }) - ks * J * wt * k.dt;
  const V4 mb = select(dot(mb_old, mb_old) == 0, mb_old, turn(mb_old)) - kn * I * k.dt * wb;
  // reaches(), for the tensile and the shear strength
  const D4 mcf = per_lane([&](int l) { return p[l]->pb_mcf; });
  const D4 axial = -fn * per_A;
  auto reaches = [](D4 a, const V4& v, D4 c, D4 limit) {
    const D4 rest = limit - a;
    return (rest <= 0) | (dot(v, v) * (c * c) >= rest * rest);
  };
  const D4 strength = per_lane([&](int l) {
    return p[l]->pb_fa > 0 ? p[l]->pb_coh - axial[l] * std::tan(p[l]->pb_fa * kPi / 180) : p[l]->pb_coh;
  });
  const M4 fails = reaches(axial, mb, mcf * R_per_I, per_lane([&](int l) { return p[l]->pb_ten; })) |
                   reaches(mcf * abs4(mt) * R_per_J, fs, per_A, strength);
  if (any(bonded & fails)) return false;
  LinearState* linear[kLanes] = {s[0], s[1], s[2], s[3]};
  const LinearShared* linear_sets[kLanes] = {p[0], p[1], p[2], p[3]};
  linear_force_lanes(linear, linear_sets, k, turn, out);
  for (std::size_t l = 0; l < kLanes; ++l) {
    if (!bonded[l]) continue;
    State& x = *s[l];
    x.pb_fn = fn[l], x.pb_fs = lane(fs, l), x.pb_mt = mt[l], x.pb_mb = lane(mb, l);
  }
  const V4 none = {splat(0), splat(0), splat(0)};
  out.force = select(bonded, out.force + (fn * k.n + fs), out.force);
  out.moment = select(bonded, none + (mt * k.n + mb), none);
  out.k_tran = select(bonded, out.k_tran + max4(kn, ks) * A, out.k_tran);
  out.k_shear = select(bonded, out.k_shear + ks * A, out.k_shear);
  out.k_rot = select(bonded, splat(0) + max4(kn * I, ks * J), splat(0));
  return true;
}

double LinearPBondModel::strain_energy(const State& s, const Shared& p, const ContactGeometry& g) {
  const double e = linear_energy(s);
  return s.pb_state == Bonded ? e + bond_energy(s, disc(p, g.r1, g.r2, g.type)) : e;
}

// The contact loop is compiled here, beside the force law, so that the law inlines into it.
template class ContactGroup<LinearPBondModel>;

}  // namespace talus
