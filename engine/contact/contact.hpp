#pragma once
// What every contact has, whatever its model.
#include <bit>
#include <cmath>
#include <cstdint>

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
// reads both for every contact of a ball. Single precision, rounded up: the time step
// they give is at most 1.2e-7 shorter than from the doubles, never longer, and the
// gather reads half the bytes (8 B a contact less, 43 B per grain on the CF 3 core).
struct ContactStiffness {
  float tran = 0;  // translational
  float rot = 0;   // rotational, of pure moment springs
  static ContactStiffness of(double k_tran, double k_rot) { return {float_up(k_tran), float_up(k_rot)}; }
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
