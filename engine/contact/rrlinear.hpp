#pragma once
// `rrlinear`: the linear model plus rolling resistance, a bending-moment spring
// kr = ks Rbar^2 limited to mu_r Rbar Fn (physics.md, "rolling resistance").
#include "contact/linear.hpp"

namespace talus {

struct RRLinearShared : LinearShared {
  double rr_fric = 0;
};

static_assert(sizeof(RRLinearShared) == 8 * 8, "compared as bytes: no padding");

struct RRLinearState : LinearState {
  double rr_kr = 0;                  // computed at creation
  Vec3 rr_moment = Vec3::Zero();     // rolling moment on piece 2
  std::int64_t rr_slip = 0;
};

struct RRLinearModel {
  using State = RRLinearState;
  using Shared = RRLinearShared;
  static constexpr std::string_view name = "rrlinear";
  static constexpr std::string_view doc =
      "Linear model with rolling resistance (bending spring with a plastic limit).";
  static const std::vector<Field<Shared>>& shared_fields();
  static const std::vector<Field<State>>& fields();
  static void init(State& s, const Shared& p, const InitContext& c);
  static void force(State& s, const Shared& p, const Kinematics& k, ForceResult& out);
  static double strain_energy(const State& s, const Shared& p, const ContactGeometry& g);
  static bool persistent(const State&) { return false; }
  static bool dashpot(const Shared& p) { return has_dashpot(p); }
};

static_assert(sizeof(RRLinearState) == 104, "every byte is paid per contact");

}  // namespace talus
