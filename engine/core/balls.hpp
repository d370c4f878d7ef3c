#pragma once
// Balls, stored as a structure of arrays indexed by slot. Ids are stable: deleting a
// ball or reordering storage changes slots, never ids.
#include <algorithm>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/groups.hpp"
#include "core/vec.hpp"

namespace talus {

inline double sphere_volume(double r) { return 4.0 / 3.0 * kPi * r * r * r; }

// Fixity bits: velocity components 0..2, spin components 3..5.
enum FixBits : std::uint8_t {
  kFixVx = 1, kFixVy = 2, kFixVz = 4, kFixWx = 8, kFixWy = 16, kFixWz = 32,
  kFixVel = 7, kFixSpin = 56, kFixAll = 63
};

// Status flags. A ghost is a copy of a ball owned by a neighbouring domain: detection
// and forces see it, integration skips it (room for MPI decomposition).
enum BallFlags : std::uint8_t { kGhost = 1 };

struct BallSpec {
  Vec3 pos = Vec3::Zero();
  double radius = 0;
  double density = 2650;
  Vec3 vel = Vec3::Zero();
  Vec3 spin = Vec3::Zero();
  double damp = 0;
  GroupMask groups = 0;
};

class Balls {
 public:
  static constexpr std::uint32_t kNoSlot = 0xffffffffu;

  std::size_t size() const { return id.size(); }

  // Creates a ball (validated) and returns its id. `forced_id` restores a saved id.
  BallId create(const BallSpec& spec, BallId forced_id = 0);
  // Takes the balls whose columns were just moved in (a restore: no second copy of a whole
  // sample at its peak), with these ids: every column must hold one row per id (applied
  // loads: none, or one too), and each ball passes the checks `create` makes.
  void adopt(std::vector<BallId> ids);
  // Removes the ball; the last ball moves into its slot.
  void remove(BallId id);

  std::optional<std::uint32_t> find(BallId id) const;
  // Slot of `id`, or an error naming the id.
  std::uint32_t slot(BallId id) const;
  bool exists(BallId id) const { return find(id).has_value(); }
  BallId next_id() const { return next_id_; }
  void set_next_id(BallId n) { next_id_ = n; }

  // Mass and moment of inertia follow from radius and density: computed where used, not
  // stored (16 B a ball), with the same arithmetic as ever, so the same bits.
  double mass(std::size_t s) const { return density[s] * sphere_volume(radius[s]); }
  double inertia(std::size_t s) const { return 0.4 * mass(s) * radius[s] * radius[s]; }
  // The ball's least m/k for the automatic time step, given its summed translational and
  // rotational timestep stiffnesses: min(m/kt, I/kr), a zero sum not counting; inf for a
  // ghost (its own domain steps it).
  double least_m_over_k(std::size_t s, double kt, double kr) const {
    double least = kInf;
    if (flags[s] & kGhost) return least;
    if (kt > 0) least = std::min(least, mass(s) / kt);
    if (kr > 0) least = std::min(least, inertia(s) / kr);
    return least;
  }

  // Setters that validate.
  void set_radius(std::uint32_t s, double r);
  void set_density(std::uint32_t s, double rho);
  void set_damp(std::uint32_t s, double d);

  // Named user attributes, one column per name (created on first set, default 0).
  std::vector<double>& attribute(const std::string& name);
  const std::vector<double>* find_attribute(const std::string& name) const;
  const std::map<std::string, std::vector<double>>& attributes() const { return attrs_; }

  // Applies a permutation: new slot k holds the ball that was at slot order[k].
  void permute(const std::vector<std::uint32_t>& order);

  bool has_applied() const { return !applied_force.empty(); }
  Vec3 applied_force_at(std::size_t s) const { return has_applied() ? applied_force[s] : Vec3::Zero(); }
  Vec3 applied_moment_at(std::size_t s) const { return has_applied() ? applied_moment[s] : Vec3::Zero(); }
  // Makes the applied-load columns (zero for every ball) if they are not there yet.
  void use_applied();

  // Bytes the per-ball arrays and the id index hold.
  std::size_t held_bytes() const;

  // The per-ball arrays.
  std::vector<BallId> id;
  std::vector<Vec3> pos, vel, spin;
  std::vector<Vec3> force, moment;                  // from contacts, this step
  // Set by the user (or a pressure layer): empty while no ball has one, as in most models
  // (48 bytes a ball saved). Read them through applied_force_at/applied_moment_at; call
  // use_applied() before writing them.
  std::vector<Vec3> applied_force, applied_moment;
  std::vector<Vec3> disp;                           // displacement since creation
  std::vector<double> radius, density, damp;
  std::vector<std::uint8_t> fix, flags;
  std::vector<GroupMask> groups;
  std::vector<std::int32_t> clump;  // -1: a free ball (clumps will own pebbles)

 private:
  // f(column) for every per-ball array (Self: Balls or const Balls).
  template <class Self, class F>
  static void for_each_column(Self& b, F&& f);
  std::vector<std::uint32_t> slot_of_id_;  // indexed by id
  std::map<std::string, std::vector<double>> attrs_;
  BallId next_id_ = 1;
};

}  // namespace talus
