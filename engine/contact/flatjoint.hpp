#pragma once
// `flatjoint`: PFC's flat-joint model. Two notional faces meet at an interface disc of
// radius fj_rmul * min(R1, R2), cut into fj_nr annuli times fj_nal sectors. Each element
// is bonded (carries tension, fails in tension or shear) or unbonded (carries only the
// compressed part of its area, with friction), so a joint can be partly broken and still
// resists rotation while compressed (physics.md, "Flat joint").
#include "contact/field.hpp"
#include "contact/flatjoint_elements.hpp"
#include "contact/model_api.hpp"
#include "contact/sector_integral.hpp"

namespace talus {

// What an element carries from step to step, as the checkpoints and Lua read and write
// it (a joint stores it packed: FlatJointElements). Its normal force and gap follow from
// the joint's gap and rotation (FlatJointModel::derived_element_fields): not stored; nor
// is the interface radius, fj_radius, which follows from the grains' radii.
struct FlatJointElement {
  std::int32_t state = 0;     // 0 unbonded (slit or gapped), 1 broken in tension, 2 in shear, 3 bonded
  std::int32_t slip = 0;      // 1 while an unbonded element slides
  InPlane fs = {0, 0};        // shear force on piece 2, along fj_t1 and n x fj_t1
};

// The micro-properties a group of joints usually shares (one set per distinct value,
// property_table.hpp).
// The stiffnesses per area are either given (fj_kn, fj_ks, with fj_emod 0) or follow
// from the modulus and the grains' radii whenever they are used (fj_emod > 0; the set
// then holds fj_kn = fj_ks = 0): not stored per joint (16 B a joint).
struct FlatJointShared {
  std::int32_t fj_nr = 1, fj_nal = 1;
  double fj_rmul = 1, fj_emod = 0, fj_kratio = 1, fj_kn = 0, fj_ks = 0;
  double fj_fric = 0, fj_ten = 0, fj_coh = 0, fj_fa = 0, fj_cohres = 0, fj_gap0 = 0;
};

// (compared and hashed as bytes: no padding)
static_assert(sizeof(FlatJointShared) == 2 * sizeof(std::int32_t) + 11 * sizeof(double));

// The direction the element layout starts from, t1, lies in the contact plane; it is
// kept as its two components in a frame that follows from the contact's normal alone
// (reference_axis), 8 B a joint less than the vector (43 B per grain of the CF 3 core).
struct FlatJointState {
  // interface state
  double fj_gap = 0;               // surface gap at the centre
  InPlane fj_thetab = {0, 0};      // relative bend rotation, along fj_t1 and n x fj_t1
  InPlane fj_t1_local = {0, 0};    // fj_t1 along reference_axis(n) and n x it; 0 until first used
  // fj_nr * fj_nal elements, annulus-major; the thesis's 1 x 3 layout needs no allocation
  [[no_unique_address]] FlatJointElements el;
  std::uint32_t shared = 0;        // its FlatJointShared set (in the elements' last 4 bytes)
};

static_assert(sizeof(FlatJointState) == 96, "a 1 x 3 joint's whole state, elements included");

struct FlatJointModel {
  using State = FlatJointState;
  using Shared = FlatJointShared;
  using Element = FlatJointElement;
  static constexpr std::string_view name = "flatjoint";
  static constexpr std::string_view doc =
      "Flat joint: an interface of bonded or frictional elements that fail one by one (PFC's flatjoint).";
  enum ElementState : std::int32_t { Unbonded = 0, BrokenTension = 1, BrokenShear = 2, Bonded = 3 };
  static const std::vector<Field<Shared>>& shared_fields();
  static const std::vector<Field<State>>& fields();
  static const std::vector<DerivedField<State, Shared>>& derived_fields();
  static const std::vector<Field<Element>>& element_fields();
  static const std::vector<DerivedElementField<State, Shared>>& derived_element_fields();
  // Element e unpacked, and packed back (a state outside 0-3 or a slip flag other than 0
  // or 1 is an error).
  static Element element(const State& s, std::size_t e);
  static void set_element(State& s, std::size_t e, const Element& v);
  // Stiffnesses per area (normal, shear) of a joint between pieces of radii r1, r2.
  struct Stiffness {
    double kn, ks;
  };
  static Stiffness stiffness(const Shared& p, ContactType type, double r1, double r2) {
    if (p.fj_emod <= 0) return {p.fj_kn, p.fj_ks};
    const double kn = p.fj_emod / (type == ContactType::BallFacet ? r1 : r1 + r2);
    return {kn, kn / p.fj_kratio};
  }
  // A set with fj_emod > 0 and fj_kn or fj_ks given is an error (one or the other).
  static void check(const Shared& p);
  // The set as a contact's fields read it: fj_kn, fj_ks from fj_emod when it is > 0.
  static Shared as_read(const Shared& p, const ContactGeometry& g) {
    Shared q = p;
    const Stiffness k = stiffness(p, g.type, g.r1, g.r2);
    q.fj_kn = k.kn, q.fj_ks = k.ks;
    return q;
  }
  static void init(State& s, const Shared& p, const InitContext& c);
  static void force(State& s, const Shared& p, const Kinematics& k, ForceResult& out);
  static bool force_lanes(State* const (&s)[kLanes], const Shared* const (&p)[kLanes], const KinematicsLanes& k,
                          LanesResult& out);
  static double strain_energy(const State& s, const Shared& p, const ContactGeometry& g);
  static bool persistent(const State& s) { return s.el.count(Bonded) > 0; }
  // The frame a contact plane of normal n measures fj_t1 in (e1 is also the first t1 of
  // a joint): e1 = n x X, or n x Y where n is within 26 degrees of X, normalised, and
  // e2 = n x e1, in closed form for a unit n (one square root and one division).
  struct Frame {
    Vec3 e1, e2;
  };
  static Frame reference_frame(const Vec3& n) {
    const double x = n.x(), y = n.y(), z = n.z();
    if (std::abs(x) < 0.9) {
      const double s = std::sqrt(y * y + z * z), u = 1 / s;
      return {Vec3(0, z * u, -y * u), Vec3(-s, x * y * u, x * z * u)};
    }
    const double s = std::sqrt(x * x + z * z), u = 1 / s;
    return {Vec3(-z * u, 0, x * u), Vec3(x * y * u, -s, y * z * u)};
  }
  static Vec3 reference_axis(const Vec3& n) { return reference_frame(n).e1; }
  // fj_t1 of a joint in the plane of normal n (zero before its first force computation),
  // and the components that keep it.
  static Vec3 t1_of(const State& s, const Vec3& n) {
    const Frame f = reference_frame(n);
    return s.fj_t1_local[0] * f.e1 + s.fj_t1_local[1] * f.e2;
  }
  static InPlane local_t1(const Vec3& t1, const Vec3& n) {
    const Frame f = reference_frame(n);
    return {t1.dot(f.e1), t1.dot(f.e2)};
  }
  // Bonded type: every element bonded, gap and rotation zero, no stress. Unbonding makes
  // every element unbonded with the interface gap fj_gap0: slit when 0, gapped when > 0.
  // Both lay the elements out as fj_nr and fj_nal say now (they may have been set since
  // the joint was made; the next force computation would otherwise start a new layout
  // unbonded).
  static void bond(State& s, const Shared& p);
  static void unbond(State& s, const Shared& p);
};

}  // namespace talus
