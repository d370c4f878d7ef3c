#pragma once
// `hertz`: Hertz-Mindlin. Normal force (4/3) E* sqrt(R*) delta^(3/2), Mindlin shear
// stiffness 8 G* sqrt(R* delta) with Coulomb friction, optional dashpots on the tangent
// stiffnesses. Both pieces share hz_shear (G) and hz_poiss (nu); walls are rigid.
#include "contact/linear.hpp"

namespace talus {

// The properties a group of contacts usually shares (one set per distinct value,
// property_table.hpp).
struct HertzShared {
  double hz_shear = 0, hz_poiss = 0, fric = 0;
  double dp_nratio = 0, dp_sratio = 0;
  std::int64_t dp_mode = 0;
};

static_assert(sizeof(HertzShared) == 6 * 8, "compared as bytes: no padding");

struct HertzState {
  std::uint32_t shared = 0;  // its HertzShared set
  std::int32_t slip = 0;     // 1 while sliding
  double e_star = 0, g_star = 0, r_star = 0;  // effective moduli and radius, set at creation
  double fn = 0;
  Vec3 fs = Vec3::Zero();
};

static_assert(sizeof(HertzState) == 64, "every byte is paid per contact");

struct HertzModel {
  using State = HertzState;
  using Shared = HertzShared;
  static constexpr std::string_view name = "hertz";
  static constexpr std::string_view doc =
      "Hertz-Mindlin nonlinear elastic contact with Coulomb friction and optional dashpots.";
  static const std::vector<Field<Shared>>& shared_fields();
  static const std::vector<Field<State>>& fields();
  static void init(State& s, const Shared& p, const InitContext& c);
  static void force(State& s, const Shared& p, const Kinematics& k, ForceResult& out);
  static double strain_energy(const State& s, const Shared& p, const ContactGeometry& g);
  static bool persistent(const State&) { return false; }
  static bool dashpot(const Shared& p) { return has_dashpot(p); }
};

}  // namespace talus
