#pragma once
// What every contact has, whatever its model.
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

#include "contact/model_api.hpp"

namespace talus {

inline constexpr std::uint16_t kDefaultRuleBase = 0xff00;  // + type: the type's default

struct ContactCommon {
  std::uint32_t id1 = 0;    // piece 1: a ball (ids fit 32 bits: kMaxBallId)
  std::uint32_t pair = 0;   // index into the current pair list of its type
  std::uint64_t piece2 = 0; // a ball id, or facet_key(wall id, facet)
  ContactType type = ContactType::BallBall;
  bool fresh : 1 = true;    // no force computed yet
  // the last force computation changed whether it (or an element) slides: a slip_changed
  // event when someone listens (a bit beside `fresh`, where a column would cost 1 B)
  bool slip_changed : 1 = false;
  std::uint16_t rule = 0;   // the assignment rule that created it
  // Surface gap at the last force computation, in single precision (4 B a contact where
  // a double would cost 8 with its padding: 43 B per grain of the CF 3 core). The force
  // law gets the gap in double from the positions; this copy gives the contact point
  // (the gather's lever arms: an error below 1e-7 of the gap, some 1e-11 of the arm)
  // and what is reported.
  float gap = 0;
  Vec3 normal = Vec3::UnitX();
  Vec3 force = Vec3::Zero();   // on piece 2
  Vec3 moment = Vec3::Zero();  // pure moment on piece 2
};

static_assert(sizeof(ContactCommon) == 96, "keep the small members together: every byte is paid per contact");

// The contact point: on the normal n from piece 1's centre x1 (radius r1), half-way
// through the gap or overlap. The force law puts it there; it is not stored (24 bytes a
// contact) but derived the same way wherever it is needed.
inline Vec3 contact_point(const Vec3& x1, double r1, const Vec3& n, double gap) { return x1 + (r1 + 0.5 * gap) * n; }
inline Vec3 contact_point(const ContactCommon& c, const Vec3& x1, double r1) {
  return contact_point(x1, r1, c.normal, c.gap);
}
// From the centre of its ball of radius r, piece 1 (or piece 2 of a ball-ball contact:
// `second`).
inline Vec3 contact_arm(const ContactCommon& c, double r, bool second = false) {
  const double a = r + 0.5 * c.gap;
  return second ? Vec3(-a * c.normal) : Vec3(a * c.normal);
}

// A contact's stiffnesses for the automatic time step, side by side because the gather
// reads them for every contact of a ball (docs/decisions.md):
// - tran, translational: single precision, rounded up (the time step it gives is at most
//   1.2e-7 shorter than from the double, never longer; half the bytes of a double: 43 B
//   per grain on the CF 3 core);
// - rot, of pure moment springs: single precision, rounded up to a multiple of 512 ulps
//   (at most 2^-14 = 6.1e-5 of itself over);
// - the shear share: k_shear / k_tran rounded up to 256ths, in rot's 9 low bits. The
//   shear springs are what resist a ball's spin (k_shear arm^2), the normal spring exerts
//   no torque about a sphere's centre. A field of its own would cost 4 B a contact,
//   22 B per grain of the CF 3 core, over its 1.5 kB budget.
struct ContactStiffness {
  float tran = 0;
  std::uint32_t rot_share = 0;
  static constexpr std::uint32_t kShareBits = 9, kShareMask = (1u << kShareBits) - 1;
  static constexpr double kShareUnit = 1.0 / 256;  // exact: share 1 is 256, 1/2 is 128

  // (a k_shear above k_tran, as a model that does not say gives, is the whole share)
  static ContactStiffness of(double k_tran, double k_shear, double k_rot) {
    const float t = float_up(k_tran);
    std::uint32_t share = 256;
    if (k_tran == 0) share = 0;
    else if (k_tran < kInf) share = std::uint32_t(std::min(256.0, std::ceil(256 * (k_shear / k_tran))));
    // rot rounded up to a multiple of 512 ulps (past FLT_MAX: infinity's bits)
    const std::uint32_t r = std::min((std::bit_cast<std::uint32_t>(float_up(k_rot)) + kShareMask) & ~kShareMask,
                                     std::bit_cast<std::uint32_t>(std::numeric_limits<float>::infinity()));
    return {t, r | share};
  }
  double rot() const { return std::bit_cast<float>(rot_share & ~kShareMask); }
  // the shear springs' stiffness, at or above k_shear (to the rounding of a product)
  double shear() const { return double(tran) * (double(rot_share & kShareMask) * kShareUnit); }

  // the least float >= x (x >= 0 and finite or infinite)
  static float float_up(double x) {
    const float f = float(x);
    // (the next float up of a float >= 0 is the next bit pattern, FLT_MAX's being
    // infinity: nextafter's answer without its call, 1.7 % of the flat-joint loop)
    return double(f) < x ? std::bit_cast<float>(std::bit_cast<std::uint32_t>(f) + 1) : f;
  }
};

inline std::uint64_t facet_key(WallId wall, std::uint32_t facet) {
  return (std::uint64_t(wall) << 32) | facet;
}
inline WallId key_wall(std::uint64_t k) { return WallId(k >> 32); }
inline std::uint32_t key_facet(std::uint64_t k) { return std::uint32_t(k & 0xffffffffu); }

}  // namespace talus
