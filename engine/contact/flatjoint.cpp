#include "contact/flatjoint.hpp"
#include "contact/contact_group.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.hpp"

namespace talus {

namespace {

// The geometry of an element layout on the unit disc: each sector's area moments
// (scaled by R^2, R^3, R^4 for a disc of radius R) and centroid. Cached per thread for
// the last layout seen, so the force loop needs no trigonometry.
struct ElementGeometry {
  double r1, r2, phi1, phi2;  // unit disc
  AreaMoments m;              // area m0, first moments about the centre, second moments
  double xc1, xc2;            // centroid
};
const std::vector<ElementGeometry>& layout(std::int64_t nr, std::int64_t nal) {
  thread_local std::int64_t cached_nr = -1, cached_nal = -1;
  thread_local std::vector<ElementGeometry> g;
  if (nr == cached_nr && nal == cached_nal) return g;
  g.clear();
  const double dphi = 2 * kPi / double(nal);
  for (std::int64_t ia = 0; ia < nr; ++ia) {
    const double r1 = double(ia) / double(nr), r2 = double(ia + 1) / double(nr);
    for (std::int64_t js = 0; js < nal; ++js) {
      ElementGeometry e;
      e.r1 = r1, e.r2 = r2, e.phi1 = dphi * double(js), e.phi2 = e.phi1 + dphi;
      e.m = sector_moments(r1, r2, e.phi1, dphi);
      e.xc1 = e.m.mx / e.m.m0, e.xc2 = e.m.my / e.m.m0;
      g.push_back(e);
    }
  }
  cached_nr = nr, cached_nal = nal;
  return g;
}

// The interface's gap field g(x) = g0 + b.x over a disc of radius R, and the normal
// stiffness per area. With b = n x thetab, which in the frame is (-thetab_2, thetab_1).
struct Interface {
  Interface(double radius, double stiffness, const FlatJointState& s)
      : R(radius), R2(R * R), R3(R2 * R), R4(R2 * R2), kn(stiffness), g0(s.fj_gap), b1(-s.fj_thetab[1]),
        b2(s.fj_thetab[0]) {}
  double R, R2, R3, R4, kn, g0, b1, b2;
  double beta = -1;  // |b|, needed only where an element is unbonded: a bonded joint skips the sqrt
};

// An element's normal force (tension positive) and first moments: of its whole area when
// bonded, otherwise of its compressed part only.
SectorIntegral element_normal(const ElementGeometry& G, Interface& f, bool bonded) {
  const double r2 = f.R * G.r2, Ae = G.m.m0 * f.R2;
  if (!bonded && f.beta < 0) f.beta = std::sqrt(f.b1 * f.b1 + f.b2 * f.b2);
  if (!bonded && f.g0 - f.beta * r2 >= 0) return {0, 0, 0};  // open everywhere
  if (bonded || f.g0 + f.beta * r2 <= 0)  // closed everywhere (or bonded): from the cached moments
    return {f.kn * (f.g0 * Ae + (f.b1 * G.m.mx + f.b2 * G.m.my) * f.R3),
            f.kn * (f.g0 * G.m.mx * f.R3 + (G.m.mxx * f.b1 + G.m.mxy * f.b2) * f.R4),
            f.kn * (f.g0 * G.m.my * f.R3 + (G.m.mxy * f.b1 + G.m.myy * f.b2) * f.R4)};
  return integrate_sector(f.R * G.r1, r2, G.phi1, G.phi2, f.kn, f.g0, f.b1, f.b2, true);
}

// The interface radius: fj_rmul times the smaller grain (a facet: the grain).
double interface_radius(const FlatJointShared& p, ContactType t, double r1, double r2) {
  return p.fj_rmul * (t == ContactType::BallFacet ? r1 : std::min(r1, r2));
}
double interface_radius(const FlatJointShared& p, const ContactGeometry& g) {
  return interface_radius(p, g.type, g.r1, g.r2);
}

// How many elements the joint's layout has now (fj_nr annuli times fj_nal sectors).
std::size_t element_count(const FlatJointShared& p) { return std::size_t(p.fj_nr * p.fj_nal); }

// Energy in an element's normal and shear springs (stiffnesses per area, element area Ae).
double element_energy(double fn, const InPlane& fs, double kn, double ks, double Ae) {
  const double fs2 = fs[0] * fs[0] + fs[1] * fs[1];
  return (kn > 0 ? 0.5 * fn * fn / (kn * Ae) : 0) + (ks > 0 ? 0.5 * fs2 / (ks * Ae) : 0);
}

// A stored joint's element e, as its last force computation left it: the layout, or
// nothing when the layout has changed since (the next step starts it unloaded).
const ElementGeometry* stored_geometry(const FlatJointState& s, const FlatJointShared& p, std::size_t e) {
  const auto& geom = layout(p.fj_nr, p.fj_nal);
  return s.el.size() == geom.size() && e < geom.size() ? &geom[e] : nullptr;
}

// An element's shear spring in interface coordinates (components along t1, t2): the
// increment, then the Coulomb limit (kInf: none). Returns whether it slides; books
// the slip energy as the vector law does (linear.hpp, shear_with_friction).
bool element_shear(double& f1, double& f2, double du1, double du2, double stiffness, double limit,
                   ForceResult& out) {
  if (limit <= 0 && f1 == 0 && f2 == 0) return stiffness > 0 && (du1 != 0 || du2 != 0);
  const double o1 = f1, o2 = f2;
  f1 -= stiffness * du1;
  f2 -= stiffness * du2;
  const double mag2 = f1 * f1 + f2 * f2;
  if (mag2 <= limit * limit) return false;
  const double mag = std::sqrt(mag2), scale = mag > 0 ? limit / mag : 0;
  f1 *= scale;
  f2 *= scale;
  const double e1 = stiffness > 0 ? (o1 - f1) / stiffness : 0, e2 = stiffness > 0 ? (o2 - f2) / stiffness : 0;
  out.de_slip += -0.5 * ((o1 + f1) * (du1 - e1) + (o2 + f2) * (du2 - e2));
  return true;
}

}  // namespace

const std::vector<Field<FlatJointShared>>& FlatJointModel::shared_fields() {
  using P = FlatJointShared;
  static const std::vector<Field<P>> f = {
      prop_int(&P::fj_nr, "fj_nr", 1, 1, 100, "elements in the radial direction (annuli)"),
      prop_int(&P::fj_nal, "fj_nal", 1, 1, 360, "elements around the circumference (sectors)"),
      prop(&P::fj_rmul, "fj_rmul", "-", 1, 1e-6, kInf, "interface radius multiplier: R = fj_rmul min(R1, R2)"),
      prop(&P::fj_emod, "fj_emod", "Pa", 0, 0, kInf,
           "modulus E*; when > 0, fj_kn = E*/L (L = R1 + R2, facet: R) and fj_ks = fj_kn/fj_kratio, "
           "from the current radii"),
      prop(&P::fj_kratio, "fj_kratio", "-", 1, 1e-12, kInf, "normal-to-shear stiffness ratio used with fj_emod"),
      prop(&P::fj_kn, "fj_kn", "Pa/m", 0, 0, kInf, "normal stiffness per area (given with fj_emod 0; else read from it)"),
      prop(&P::fj_ks, "fj_ks", "Pa/m", 0, 0, kInf, "shear stiffness per area (given with fj_emod 0; else read from it)"),
      prop(&P::fj_fric, "fj_fric", "-", 0, 0, kInf, "friction coefficient of unbonded elements"),
      prop(&P::fj_ten, "fj_ten", "Pa", 0, 0, kInf, "tensile strength of bonded elements"),
      prop(&P::fj_coh, "fj_coh", "Pa", 0, 0, kInf, "cohesion of bonded elements: shear strength c - sigma tan(phi)"),
      prop(&P::fj_fa, "fj_fa", "deg", 0, 0, 89.999, "friction angle of the shear strength"),
      prop(&P::fj_cohres, "fj_cohres", "Pa", 0, 0, kInf, "residual cohesion of broken elements"),
      prop(&P::fj_gap0, "fj_gap0", "m", 0, 0, kInf,
           "initial gap of unbonded interfaces (added to the gap at creation; set by unbond: slit 0, gapped > 0)"),
  };
  return f;
}

const std::vector<Field<FlatJointState>>& FlatJointModel::fields() {
  using S = FlatJointState;
  static const std::vector<Field<S>> f = {
      state(&S::fj_gap, "fj_gap", "m", "interface gap at the centre"),
      state_vec(&S::fj_thetab, "fj_thetab", "rad",
                "relative bend rotation in the interface frame: x along fj_t1, y along n x fj_t1, z = 0"),
      state_vec(&S::fj_t1_local, "fj_t1_local", "-",
                "fj_t1 as kept: along e1 = n x X normalised (n x Y where |n.x| >= 0.9) and n x e1; 0 until "
                "the first force computation"),
  };
  return f;
}

const std::vector<DerivedField<FlatJointState, FlatJointShared>>& FlatJointModel::derived_fields() {
  using S = FlatJointState;
  using P = FlatJointShared;
  static const std::vector<DerivedField<S, P>> f = {
      derived_field<S, P>("fj_radius", "m", "interface radius (from fj_rmul and the grains' radii)",
                          [](const S&, const P& p, const ContactGeometry& g) { return interface_radius(p, g); }),
      derived_vector<S, P>("fj_t1", "-", "in-plane reference direction of the element layout (from fj_t1_local)",
                           [](const S& s, const P&, const ContactGeometry& g) { return t1_of(s, g.normal); }),
      derived_field<S, P>(
          "fj_nbond", "-", "number of bonded elements",
          [](const S& s, const P&, const ContactGeometry&) { return double(s.el.count(Bonded)); }, FieldKind::Int),
  };
  return f;
}

const std::vector<Field<FlatJointElement>>& FlatJointModel::element_fields() {
  using E = FlatJointElement;
  static const std::vector<Field<E>> f = {
      state_int(&E::state, "state", "0 unbonded, 1 broken in tension, 2 broken in shear, 3 bonded"),
      state_vec(&E::fs, "fs", "N",
                "shear force on piece 2 in the interface frame: x along fj_t1, y along n x fj_t1, z = 0"),
      state_int(&E::slip, "slip", "1 while the (unbonded) element slides"),
  };
  return f;
}

const std::vector<DerivedElementField<FlatJointState, FlatJointShared>>& FlatJointModel::derived_element_fields() {
  using S = FlatJointState;
  using P = FlatJointShared;
  static const std::vector<DerivedElementField<S, P>> f = {
      derived<S, P>("fn", "N", "normal force, tension positive (from the joint's gap and rotation)",
                    [](const S& s, const P& p, const ContactGeometry& g, std::size_t e) {
                      const ElementGeometry* G = stored_geometry(s, p, e);
                      if (!G) return 0.0;
                      Interface f(interface_radius(p, g), stiffness(p, g.type, g.r1, g.r2).kn, s);
                      return element_normal(*G, f, s.el.state(e) == Bonded).force;
                    }),
      derived<S, P>("gap", "m", "gap at the centroid (from the joint's gap and rotation)",
                    [](const S& s, const P& p, const ContactGeometry& g, std::size_t e) {
                      const ElementGeometry* G = stored_geometry(s, p, e);
                      if (!G) return 0.0;
                      const Interface f(interface_radius(p, g), 0, s);
                      return f.g0 + f.b1 * (G->xc1 * f.R) + f.b2 * (G->xc2 * f.R);
                    }),
  };
  return f;
}

FlatJointElement FlatJointModel::element(const State& s, std::size_t e) {
  return {s.el.state(e), s.el.slip(e) ? 1 : 0, s.el.fs(e)};
}

void FlatJointModel::set_element(State& s, std::size_t e, const Element& v) {
  if (!FlatJointElements::valid_state(v.state))
    throw Error("flat-joint element state " + std::to_string(v.state) +
                " is not one of 0 (unbonded), 1 (broken in tension), 2 (broken in shear), 3 (bonded)");
  if (v.slip != 0 && v.slip != 1)
    throw Error("flat-joint element slip flag " + std::to_string(v.slip) + " is not 0 or 1");
  s.el.set(e, v.state, v.slip == 1);
  s.el.fs(e) = v.fs;
}

void FlatJointModel::check(const Shared& p) {
  if (p.fj_emod > 0 && (p.fj_kn != 0 || p.fj_ks != 0))
    throw Error("flatjoint: fj_emod " + format_value(p.fj_emod) + " with fj_kn " + format_value(p.fj_kn) +
                " and fj_ks " + format_value(p.fj_ks) +
                ": give the stiffness either as a modulus (fj_emod, fj_kratio) or per area (fj_kn, fj_ks, "
                "with fj_emod 0)");
}

void FlatJointModel::init(State& s, const Shared& p, const InitContext&) { s.el.assign(element_count(p), Unbonded); }

void FlatJointModel::bond(State& s, const Shared& p) {
  s.el.assign(element_count(p), Bonded);
  s.fj_gap = 0;
  s.fj_thetab = {0, 0};
}

void FlatJointModel::unbond(State& s, const Shared& p) {
  s.el.assign(element_count(p), Unbonded);
  s.fj_gap = p.fj_gap0;
  s.fj_thetab = {0, 0};
}

// The elements work in the interface's own frame (t1, t2 = n x t1), which turns with the
// contact: their shear forces and the bend rotation are stored as components along t1
// and t2, so one rotation of t1 per contact turns them all, and the per-element sums are
// scalars.
void FlatJointModel::force(State& s, const Shared& p, const Kinematics& k, ForceResult& out) {
  const std::size_t ne = element_count(p);
  if (s.el.size() != ne) s.el.assign(ne, Unbonded);  // layout changed: fresh, unbonded
  const Vec3& n = k.n;
  const double R = interface_radius(p, k.type, k.r1, k.r2);
  // t1 was kept in the frame of the normal at the last force computation, n_old
  Vec3 t1 = t1_of(s, k.n_old);
  if (t1.squaredNorm() == 0) {
    t1 = reference_axis(n);
  } else if (k.first) {  // (given before any force computation: laid into the plane)
    t1 -= t1.dot(n) * n;
    t1 = t1.squaredNorm() > 0 ? Vec3(t1.normalized()) : reference_axis(n);
  } else {
    // (the rotation projects into the new plane and keeps the length: t1 stays a unit
    // vector, to rounding, without normalising it again)
    t1 = rotate_into_plane(t1, k);
  }
  s.fj_t1_local = local_t1(t1, n);
  const Vec3 t2 = n.cross(t1);
  const double vn = k.vrel.dot(n), vs1 = k.vrel.dot(t1), vs2 = k.vrel.dot(t2);
  const double wt = k.wrel.dot(n);
  if (k.first) {
    if (s.el.count(Bonded) == 0) s.fj_gap = k.gap + p.fj_gap0;  // a new unbonded interface meets at its gap
  } else {
    s.fj_gap += vn * k.dt;
    s.fj_thetab[0] += k.wrel.dot(t1) * k.dt;  // (in the frame too: the bending part of wrel)
    s.fj_thetab[1] += k.wrel.dot(t2) * k.dt;
  }
  const auto [kn, ks] = stiffness(p, k.type, k.r1, k.r2);
  Interface f(R, kn, s);
  const double tanfa = p.fj_fa != 0 ? std::tan(p.fj_fa * kPi / 180) : 0.0;  // no tan per step for the usual 0
  // sums over the elements: normal force (tension positive), shear force, twisting moment
  // about n, first moment of the normal stress
  double sum_fn = 0, sum_fs1 = 0, sum_fs2 = 0, sum_mt = 0, sum_p1 = 0, sum_p2 = 0;
  bool slip_changed = false;
  const auto& geom = layout(p.fj_nr, p.fj_nal);
  for (std::size_t ie = 0; ie < ne; ++ie) {
    const ElementGeometry& G = geom[ie];
    std::int32_t state = s.el.state(ie);
    const double Ae = G.m.m0 * f.R2;
    const double xc1 = G.xc1 * R, xc2 = G.xc2 * R;
    const bool was_bonded = state == Bonded;
    SectorIntegral I = element_normal(G, f, was_bonded);
    double fn = I.force;
    // shear displacement at the centroid: sliding plus the twist's n x xe
    const double du1 = (vs1 - wt * xc2) * k.dt, du2 = (vs2 + wt * xc1) * k.dt;
    InPlane& fs = s.el.fs(ie);
    double& f1 = fs[0];
    double& f2 = fs[1];
    const bool slip0 = s.el.slip(ie);
    bool slip = false;
    if (was_bonded) {
      element_shear(f1, f2, du1, du2, ks * Ae, kInf, out);
      // sigma >= sigma_c, or tau >= c - sigma tan(phi), with both sides times Ae
      const double shear_strength = p.fj_coh * Ae - fn * tanfa;
      std::int32_t mode = Bonded;
      if (fn >= p.fj_ten * Ae) mode = BrokenTension;
      else if (shear_strength <= 0 || f1 * f1 + f2 * f2 >= shear_strength * shear_strength) mode = BrokenShear;
      if (mode != Bonded) {
        if (out.breaks)
          out.breaks->push_back({0, std::int32_t(ie), std::uint8_t(mode), k.point + xc1 * t1 + xc2 * t2,
                                 std::sqrt(Ae / kPi), element_energy(fn, fs, kn, ks, Ae)});
        state = mode;
        I = element_normal(G, f, false);  // it keeps only its compressed part
        fn = I.force;
        // and its shear force is limited by friction from now on
        const double limit = p.fj_fric * std::max(0.0, -fn) + p.fj_cohres * Ae;
        const double mag = std::sqrt(f1 * f1 + f2 * f2);
        if (mag > limit) {
          f1 *= limit / mag;
          f2 *= limit / mag;
          slip = true;
        }
      }
    } else {
      const double cohres = (state == BrokenTension || state == BrokenShear) ? p.fj_cohres * Ae : 0;
      slip = element_shear(f1, f2, du1, du2, ks * Ae, p.fj_fric * std::max(0.0, -fn) + cohres, out);
    }
    s.el.set(ie, state, slip);
    slip_changed = slip_changed || slip != slip0;
    sum_fn += fn;
    sum_fs1 += f1;
    sum_fs2 += f2;
    sum_mt += xc1 * f2 - xc2 * f1;
    sum_p1 += I.p1;
    sum_p2 += I.p2;
  }
  // Element force -fn n + fs at its centroid xe, less its stresses' moment about the
  // centroid (P - fn xe) x n: in total F = -sum fn n + sum fs, M = sum xe x fs - P x n.
  out.force = -sum_fn * n + sum_fs1 * t1 + sum_fs2 * t2;
  out.moment = sum_mt * n + sum_p1 * t2 - sum_p2 * t1;
  out.slip_changed = slip_changed;
  out.k_tran = std::max(kn, ks) * kPi * f.R2;
  out.k_shear = ks * kPi * f.R2;
  out.k_rot = std::max(kn * kPi * f.R2 * f.R2 / 4, ks * kPi * f.R2 * f.R2 / 2);
}

namespace {

// reference_frame lane by lane (both branches, then the one each lane takes).
struct FrameLanes {
  V4 e1, e2;
};
FrameLanes reference_frame_lanes(const V4& n) {
  const D4 x = n.x, y = n.y, z = n.z, zero = splat(0);
  const D4 sa = sqrt4(y * y + z * z), ua = 1 / sa;
  const D4 sb = sqrt4(x * x + z * z), ub = 1 / sb;
  const M4 a = abs4(x) < 0.9;
  return {select(a, V4{zero, z * ua, -y * ua}, V4{-z * ub, zero, x * ub}),
          select(a, V4{-sa, x * y * ua, x * z * ua}, V4{x * y * ub, -sb, y * z * ub})};
}

}  // namespace

// force() for four joints of an earlier step, all of one layout of at most kLanesElements
// elements, lane by lane in force()'s order: the same bits. Declines (changing nothing)
// joints whose layout changed or whose t1 is not yet set, normals that turned by more
// than 120 degrees, and the rare step where an element fails: force() takes those.
bool FlatJointModel::force_lanes(State* const (&s)[kLanes], const Shared* const (&p)[kLanes],
                                 const KinematicsLanes& k, LanesResult& out) {
  constexpr std::size_t kLanesElements = 8;
  const std::size_t ne = element_count(*p[0]);
  if (ne > kLanesElements) return false;
  for (std::size_t l = 0; l < kLanes; ++l)
    if (p[l]->fj_nr != p[0]->fj_nr || p[l]->fj_nal != p[0]->fj_nal || s[l]->el.size() != ne) return false;
  const FrameTurnLanes turn(k);
  if (any(~turn.usable())) return false;
  const FrameLanes old_frame = reference_frame_lanes(k.n_old);
  const V4 t1_kept = per_lane([&](int l) { return s[l]->fj_t1_local[0]; }) * old_frame.e1 +
                     per_lane([&](int l) { return s[l]->fj_t1_local[1]; }) * old_frame.e2;
  if (any(dot(t1_kept, t1_kept) == 0)) return false;
  const V4 t1 = turn(t1_kept);
  const FrameLanes frame = reference_frame_lanes(k.n);
  const V4 t2 = cross(k.n, t1);
  const D4 vn = dot(k.vrel, k.n), vs1 = dot(k.vrel, t1), vs2 = dot(k.vrel, t2), wt = dot(k.wrel, k.n);
  const D4 dt = splat(k.dt), zero = splat(0), inf = splat(kInf);
  const D4 gap = per_lane([&](int l) { return s[l]->fj_gap; }) + vn * k.dt;
  const D4 theta1 = per_lane([&](int l) { return s[l]->fj_thetab[0]; }) + dot(k.wrel, t1) * k.dt;
  const D4 theta2 = per_lane([&](int l) { return s[l]->fj_thetab[1]; }) + dot(k.wrel, t2) * k.dt;
  // the stiffnesses and the interface (Interface), per lane
  D4 kn, ks, R, tanfa, ten, coh, fric, cohres;
  for (std::size_t l = 0; l < kLanes; ++l) {
    const Shared& q = *p[l];
    const auto stiff = stiffness(q, ContactType::BallBall, k.r1[l], k.r2[l]);
    kn[l] = stiff.kn, ks[l] = stiff.ks;
    R[l] = interface_radius(q, ContactType::BallBall, k.r1[l], k.r2[l]);
    tanfa[l] = q.fj_fa != 0 ? std::tan(q.fj_fa * kPi / 180) : 0.0;
    ten[l] = q.fj_ten, coh[l] = q.fj_coh, fric[l] = q.fj_fric, cohres[l] = q.fj_cohres;
  }
  const D4 R2 = R * R, R3 = R2 * R, R4 = R2 * R2, b1 = -theta2, b2 = theta1;
  const D4 beta = sqrt4(b1 * b1 + b2 * b2);
  // the elements (force()'s loop), kept here until every lane is known to be done
  D4 f1[kLanesElements], f2[kLanesElements];
  M4 slid[kLanesElements];
  D4 sum_fn = zero, sum_fs1 = zero, sum_fs2 = zero, sum_mt = zero, sum_p1 = zero, sum_p2 = zero;
  M4 slip_changed = M4{} == 1;
  const auto& geom = layout(p[0]->fj_nr, p[0]->fj_nal);
  for (std::size_t ie = 0; ie < ne; ++ie) {
    const ElementGeometry& G = geom[ie];
    const M4 state = {s[0]->el.state(ie), s[1]->el.state(ie), s[2]->el.state(ie), s[3]->el.state(ie)};
    const M4 slip0 = M4{s[0]->el.slip(ie), s[1]->el.slip(ie), s[2]->el.slip(ie), s[3]->el.slip(ie)} != 0;
    const M4 bonded = state == std::int64_t(Bonded);
    const D4 Ae = G.m.m0 * R2;
    const D4 xc1 = G.xc1 * R, xc2 = G.xc2 * R;
    // element_normal: open, closed (or bonded) from the moments, or partly open: the
    // sector integral, lane by lane (after cracking, a fifth of the batches have one)
    const D4 r2 = R * G.r2;
    const M4 open = ~bonded & (gap - beta * r2 >= 0);
    const M4 closed = bonded | (gap + beta * r2 <= 0);
    D4 fn = select(open, zero, kn * (gap * Ae + (b1 * G.m.mx + b2 * G.m.my) * R3));
    D4 p1 = select(open, zero, kn * (gap * G.m.mx * R3 + (G.m.mxx * b1 + G.m.mxy * b2) * R4));
    D4 p2 = select(open, zero, kn * (gap * G.m.my * R3 + (G.m.mxy * b1 + G.m.myy * b2) * R4));
    const M4 partly = ~open & ~closed;
    if (any(partly))
      for (std::size_t l = 0; l < kLanes; ++l) {
        if (!partly[l]) continue;
        const SectorIntegral q =
            integrate_sector(R[l] * G.r1, r2[l], G.phi1, G.phi2, kn[l], gap[l], b1[l], b2[l], true);
        fn[l] = q.force, p1[l] = q.p1, p2[l] = q.p2;
      }
    const D4 du1 = (vs1 - wt * xc2) * dt, du2 = (vs2 + wt * xc1) * dt;
    const D4 o1 = per_lane([&](int l) { return s[l]->el.fs(ie)[0]; });
    const D4 o2 = per_lane([&](int l) { return s[l]->el.fs(ie)[1]; });
    // element_shear: the spring, then the limit (none while bonded)
    const D4 stiff = ks * Ae;
    const M4 broken = (state == std::int64_t(BrokenTension)) | (state == std::int64_t(BrokenShear));
    const D4 limit = select(bonded, inf, fric * max4(zero, -fn) + select(broken, cohres * Ae, zero));
    const M4 idle = (limit <= 0) & (o1 == 0) & (o2 == 0);
    const D4 s1 = o1 - stiff * du1, s2 = o2 - stiff * du2;
    const D4 mag2 = s1 * s1 + s2 * s2;
    const M4 holds = mag2 <= limit * limit;
    if (any(bonded & ~holds)) return false;  // (a non-finite spring: force() says what happens)
    const D4 mag = sqrt4(mag2), scale = select(mag > 0, limit / mag, zero);
    f1[ie] = select(idle, o1, select(holds, s1, s1 * scale));
    f2[ie] = select(idle, o2, select(holds, s2, s2 * scale));
    slid[ie] = ~bonded & (idle ? M4((stiff > 0) & ((du1 != 0) | (du2 != 0))) : M4(~holds));
    // a bonded element that fails: declined (force() records the crack)
    const D4 strength = coh * Ae - fn * tanfa;
    const M4 fails =
        (fn >= ten * Ae) | (strength <= 0) | (f1[ie] * f1[ie] + f2[ie] * f2[ie] >= strength * strength);
    if (any(bonded & fails)) return false;
    slip_changed = slip_changed | (slid[ie] != slip0);
    sum_fn += fn;
    sum_fs1 += f1[ie];
    sum_fs2 += f2[ie];
    sum_mt += xc1 * f2[ie] - xc2 * f1[ie];
    sum_p1 += p1;
    sum_p2 += p2;
  }
  const D4 local1 = dot(t1, frame.e1), local2 = dot(t1, frame.e2);
  for (std::size_t l = 0; l < kLanes; ++l) {
    State& x = *s[l];
    x.fj_t1_local = {local1[l], local2[l]};
    x.fj_gap = gap[l];
    x.fj_thetab = {theta1[l], theta2[l]};
    for (std::size_t ie = 0; ie < ne; ++ie) {
      x.el.fs(ie) = {f1[ie][l], f2[ie][l]};
      x.el.set(ie, x.el.state(ie), slid[ie][l] != 0);
    }
  }
  out.slip_changed = slip_changed;
  // force()'s sums to the joint's force, moment and stiffnesses, lane by lane
  out.force = -sum_fn * k.n + sum_fs1 * t1 + sum_fs2 * t2;
  out.moment = sum_mt * k.n + sum_p1 * t2 - sum_p2 * t1;
  out.k_tran = max4(kn, ks) * kPi * R2;
  out.k_shear = ks * kPi * R2;
  out.k_rot = max4(kn * kPi * R2 * R2 / 4, ks * kPi * R2 * R2 / 2);
  return true;
}

double FlatJointModel::strain_energy(const State& s, const Shared& p, const ContactGeometry& g) {
  const auto& geom = layout(p.fj_nr, p.fj_nal);
  // a changed layout: the next step starts it unloaded (before the first force
  // computation its gap, rotation and shear forces are zero, and so is the sum)
  if (s.el.size() != geom.size()) return 0;
  const auto [kn, ks] = stiffness(p, g.type, g.r1, g.r2);
  Interface f(interface_radius(p, g), kn, s);
  double e = 0;
  for (std::size_t ie = 0; ie < geom.size(); ++ie) {
    const double fn = element_normal(geom[ie], f, s.el.state(ie) == Bonded).force;
    e += element_energy(fn, s.el.fs(ie), kn, ks, geom[ie].m.m0 * f.R2);
  }
  return e;
}

// The contact loop is compiled here, beside the force law, so that the law inlines into it.
template class ContactGroup<FlatJointModel>;

}  // namespace talus
