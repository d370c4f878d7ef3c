#pragma once
// What the engine hands a contact model's force law each step, and what it gets back.
#include <cmath>
#include <cstdint>
#include <vector>

#include "contact/lanes.hpp"
#include "core/vec.hpp"

namespace talus {

enum class ContactType : std::uint8_t { BallBall = 0, BallFacet = 1 };
inline constexpr int kContactTypes = 2;

// Geometry and kinematics of one contact. Piece 1 is a ball; piece 2 a ball or a facet.
struct Kinematics {
  Vec3 n;          // unit normal from piece 1 to piece 2
  Vec3 n_old;      // normal at the previous step (on the first step, the one it was made with)
  double gap;      // surface gap, negative when overlapping
  Vec3 point;      // contact point (middle of the overlap)
  Vec3 vrel;       // velocity of piece 2 relative to piece 1 at the contact point
  Vec3 wrel;       // spin of piece 2 minus spin of piece 1
  Vec3 wmean;      // mean spin of the two pieces (turns the contact frame about n)
  double dt;
  double r1, r2;   // radii (r2 = 0 for a facet)
  double m1, m2;   // masses, set only while some contact has dashpots (NaN otherwise); a wall counts as infinite mass
  ContactType type;
  bool first;      // created this step
  // Effective mass m1 m2/(m1 + m2), computed only by the laws that need it.
  double mc() const { return type == ContactType::BallFacet ? m1 : m1 * m2 / (m1 + m2); }
};

// A bond, or one element of a flat joint, that failed this step: reported by the force
// law, turned into a crack record and a bond-break event by the model.
struct BondBreak {
  std::uint32_t contact = 0;  // index in its model's group (stamped by the group)
  std::int32_t element = -1;  // flat-joint element, -1 for a whole bond
  std::uint8_t mode = 0;      // 1 tension, 2 shear
  Vec3 point = Vec3::Zero();  // where it broke
  double size = 0;            // radius of the broken area, for the crack disc
  double energy = 0;          // strain energy released (J)
};

// What a force law returns: force and pure moment on piece 2 (minus on piece 1), the
// stiffnesses the automatic time step needs, and energy increments of this step (the
// contact loop keeps them only while energy is tracked; otherwise the compiler drops
// their arithmetic).
struct ForceResult {
  Vec3 force = Vec3::Zero();
  Vec3 moment = Vec3::Zero();
  Vec3 dashpot = Vec3::Zero();  // the dashpots' part of `force` (models with dashpots)
  double k_tran = 0;   // translational timestep stiffness
  // k_tran's shear springs, which resist the pieces' spin about axes across the normal
  // (rotational timestep stiffness k_shear arm^2): unset, all of k_tran, which is safe
  double k_shear = kInf;
  double k_rot = 0;    // rotational timestep stiffness (pure moment springs)
  double de_slip = 0, de_dashpot = 0;  // dissipated this step
  bool slip_changed = false;
  std::vector<BondBreak>* breaks = nullptr;  // bonded models append their failures here
};

// What a model's strain_energy() and derived fields see: the gap of the last force
// computation and the pieces' current radii.
struct ContactGeometry {
  ContactType type;
  double gap;
  double r1, r2;   // r2 = 0 for a facet
  Vec3 normal;     // of the last force computation
};

// What init() sees when a contact is created: the pieces' sizes and masses.
struct InitContext {
  double r1, r2;   // r2 = 0 for a facet
  double m1, m2;   // m2 = inf for a wall
  ContactType type;
};

// The contact frame's turn over one step (tilt of the normal, spin about it), applied to
// vectors that live in the contact plane, keeping their length (PFC's shear-force
// update). Both parts are exact rotations, so the length is kept without a square root:
// - the tilt is the least rotation taking n_old to n, about a = n_old x n with
//   cos = c = n_old . n: v' = c v + a x v + (a . v) a / (1 + c) (Rodrigues' formula with
//   |a|^2 = 1 - c^2);
// - the spin about n by the angle wmean . n dt, as the rotation whose half-angle tangent
//   is q = wmean . n dt / 2 (cos = (1 - q^2)/(1 + q^2), sin = 2q/(1 + q^2)): the same angle
//   to third order, with no trigonometry.
// The turn's two divisions depend on the contact alone: a law that turns two vectors
// builds one FrameTurn for both. The final projection drops the rounding's out-of-plane
// part. (In components, as Eigen's 3-vectors would only add temporaries here.)
class FrameTurn {
 public:
  explicit FrameTurn(const Kinematics& k) : k_(k), nx_(k.n.x()), ny_(k.n.y()), nz_(k.n.z()) {
    const double ox = k.n_old.x(), oy = k.n_old.y(), oz = k.n_old.z();
    c_ = ox * nx_ + oy * ny_ + oz * nz_;
    ax_ = oy * nz_ - oz * ny_, ay_ = oz * nx_ - ox * nz_, az_ = ox * ny_ - oy * nx_;
    per_1c_ = 1 / (1 + c_);
    const double q = 0.5 * (k.wmean.x() * nx_ + k.wmean.y() * ny_ + k.wmean.z() * nz_) * k.dt;
    const double h = 1 / (1 + q * q);
    cs_ = (1 - q * q) * h, sn_ = 2 * q * h;
  }
  Vec3 operator()(const Vec3& v) const {
    const double vx = v.x(), vy = v.y(), vz = v.z(), len2 = vx * vx + vy * vy + vz * vz;
    if (k_.first || len2 == 0) return v;
    double wx, wy, wz;
    if (c_ > -0.5) {
      const double f = (ax_ * vx + ay_ * vy + az_ * vz) * per_1c_;
      wx = c_ * vx + (ay_ * vz - az_ * vy) + f * ax_;
      wy = c_ * vy + (az_ * vx - ax_ * vz) + f * ay_;
      wz = c_ * vz + (ax_ * vy - ay_ * vx) + f * az_;
    } else {
      // (a normal that turned by more than 120 degrees in one step: the tilt's first-order
      // form, then back to the old length)
      Vec3 w = v + Vec3(ax_, ay_, az_).cross(v);
      w -= w.dot(k_.n) * k_.n;
      const double wl2 = w.squaredNorm();
      w = wl2 > 0 ? Vec3(w * std::sqrt(len2 / wl2)) : Vec3::Zero();
      wx = w.x(), wy = w.y(), wz = w.z();
    }
    const double rx = cs_ * wx + sn_ * (ny_ * wz - nz_ * wy);
    const double ry = cs_ * wy + sn_ * (nz_ * wx - nx_ * wz);
    const double rz = cs_ * wz + sn_ * (nx_ * wy - ny_ * wx);
    const double d = rx * nx_ + ry * ny_ + rz * nz_;
    return Vec3(rx - d * nx_, ry - d * ny_, rz - d * nz_);
  }

 private:
  const Kinematics& k_;
  double nx_, ny_, nz_;
  double c_, ax_, ay_, az_, per_1c_, cs_, sn_;
};

// Four ball-ball contacts of one step, none created this step: Kinematics lane by lane
// (what a law's lane form reads; contact_group.hpp builds it as the scalar loop does).
struct KinematicsLanes {
  V4 n, n_old, point, vrel, wrel, wmean;
  D4 gap, r1, r2;
  double dt;
};

// What a law's lane form returns: ForceResult's force, moment, stiffnesses and slip flag,
// lane by lane (a lane form keeps no dashpot force or energy, and declines a batch where
// something fails: the scalar law records failures).
struct LanesResult {
  V4 force, moment;
  D4 k_tran, k_shear, k_rot;
  M4 slip_changed;
};

// FrameTurn lane by lane, for a normal that turned by less than 120 degrees in every
// lane (`usable`; otherwise the scalar law takes the contacts).
struct FrameTurnLanes {
  explicit FrameTurnLanes(const KinematicsLanes& k) : n(k.n) {
    const V4& o = k.n_old;
    c = o.x * n.x + o.y * n.y + o.z * n.z;
    a = {o.y * n.z - o.z * n.y, o.z * n.x - o.x * n.z, o.x * n.y - o.y * n.x};
    per_1c = 1 / (1 + c);
    const D4 q = 0.5 * (k.wmean.x * n.x + k.wmean.y * n.y + k.wmean.z * n.z) * k.dt;
    const D4 h = 1 / (1 + q * q);
    cs = (1 - q * q) * h, sn = 2 * q * h;
  }
  M4 usable() const { return c > -0.5; }
  // (v nonzero: FrameTurn returns a zero vector as it is)
  V4 operator()(const V4& v) const {
    const D4 f = (a.x * v.x + a.y * v.y + a.z * v.z) * per_1c;
    const V4 w = {c * v.x + (a.y * v.z - a.z * v.y) + f * a.x, c * v.y + (a.z * v.x - a.x * v.z) + f * a.y,
                  c * v.z + (a.x * v.y - a.y * v.x) + f * a.z};
    const V4 r = {cs * w.x + sn * (n.y * w.z - n.z * w.y), cs * w.y + sn * (n.z * w.x - n.x * w.z),
                  cs * w.z + sn * (n.x * w.y - n.y * w.x)};
    const D4 d = r.x * n.x + r.y * n.y + r.z * n.z;
    return {r.x - d * n.x, r.y - d * n.y, r.z - d * n.z};
  }
  V4 n, a;
  D4 c, per_1c, cs, sn;
};

// One vector turned with the contact frame (a law that turns two builds one FrameTurn).
inline Vec3 rotate_into_plane(const Vec3& v, const Kinematics& k) {
  if (k.first || v.squaredNorm() == 0) return v;
  return FrameTurn(k)(v);
}

}  // namespace talus
