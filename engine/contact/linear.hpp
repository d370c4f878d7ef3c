#pragma once
// `linear`: linear springs in normal and shear with Coulomb friction, a reference gap,
// absolute or incremental normal force, optional normal and shear dashpots, stiffness
// from deformability (emod, kratio) or inherited from the pieces. physics.md, "Linear model".
#include <string_view>
#include <vector>

#include "contact/field.hpp"
#include "contact/model_api.hpp"

namespace talus {

struct LinearState {
  // properties
  double kn = 0, ks = 0, fric = 0, rgap = 0;
  std::int64_t lin_mode = 0;
  double dp_nratio = 0, dp_sratio = 0;
  std::int64_t dp_mode = 0;
  double emod = 0, kratio = 1;
  // state
  double fn = 0;                   // normal spring force, compression positive
  Vec3 fs = Vec3::Zero();          // shear spring force on piece 2
  Vec3 fd = Vec3::Zero();          // dashpot force on piece 2
  std::int64_t slip = 0;           // 1 while sliding
};

struct LinearModel {
  using State = LinearState;
  static constexpr std::string_view name = "linear";
  static constexpr std::string_view doc =
      "Linear springs with Coulomb friction and optional dashpots (PFC's linear model).";
  static const std::vector<Field<State>>& fields();
  static void init(State& s, const InitContext& c);
  static void force(State& s, const Kinematics& k, ForceResult& out);
  static bool persistent(const State&) { return false; }
};

// The linear part, shared by the models built on it (rolling resistance, bonds).
const std::vector<Field<LinearState>>& linear_fields();
void linear_init(LinearState& s, const InitContext& c);
void linear_force(LinearState& s, const Kinematics& k, ForceResult& out);

// Converts a base model's field table to a derived State (models that extend another).
template <class D, class B>
std::vector<Field<D>> derived_fields(const std::vector<Field<B>>& base) {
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

// Shear spring update with a Coulomb limit, shared by the frictional models: rotates the
// spring force with the contact frame, adds -k dus, caps it at `limit` and books the slip
// energy. Returns whether it slid.
bool shear_with_friction(Vec3& fs, const Kinematics& k, const Vec3& dus, double stiffness,
                         double limit, ForceResult& out);

// Normal and shear dashpots c = 2 beta sqrt(mc k) with PFC's modes (0 full, 1 no-tension
// normal, 2 no shear dashpot while sliding, 3 both): returns the dashpot force on piece 2
// and books its energy. `fn` is the spring's normal force (compression positive).
Vec3 dashpot_force(double fn, double kn, double ks, double beta_n, double beta_s,
                   std::int64_t mode, bool sliding, const Kinematics& k, ForceResult& out);

// Critical-damping factor of the time step for damping ratio beta: (sqrt(1+b^2) - b)^2.
double dashpot_timestep_factor(double beta);

}  // namespace talus
