#pragma once
// The model: balls, walls, contacts and the cycle that advances them in time.
// Cycle (one step): time step -> velocities and positions -> wall controllers and wall
// motion -> detection if the skin is used up -> contacts created or deleted -> hooks
// before forces -> force laws per model -> gather per ball and wall -> hooks after forces
// -> contact events -> histories sampled.
#include <array>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "contact/assignment.hpp"
#include "contact/contact_group.hpp"
#include "core/balls.hpp"
#include "core/clump.hpp"
#include "core/groups.hpp"
#include "core/memory_use.hpp"
#include "core/periodic.hpp"
#include "core/wall.hpp"
#include "detect/broad_phase.hpp"
#include "detect/pairs.hpp"
#include "detect/rebuild_reference.hpp"
#include "core/range.hpp"
#include "measure/crack.hpp"
#include "measure/energy.hpp"
#include "measure/history.hpp"
#include "motion/pressure_layer.hpp"

namespace talus {

struct TimestepMode {
  enum Kind : std::uint8_t { Auto = 0, Fixed = 1, Measure = 2 };
  Kind kind = Auto;
  double fixed = 0;              // Fixed: the time step
  std::uint64_t measure_steps = 0;  // Measure: automatic for this many steps, then frozen
  double safety = 0.8;           // Auto: fraction of the critical time step
  double max = 1e-3;             // Auto: cap when nothing limits the step
};

// The model domain (PFC's domain extent): along its periodic axes a ball leaving through
// one face comes back through the other; along the others a ball whose centre leaves the
// box is deleted (Destroy) or stops the run with an error naming the ball (Stop).
// Inactive by default.
struct Domain {
  enum Condition : std::uint8_t { Destroy = 0, Stop = 1 };
  bool active = false;
  Vec3 lo = Vec3::Zero(), hi = Vec3::Zero();
  Condition condition = Destroy;   // the axes that are not periodic
  std::array<bool, 3> periodic{};  // x, y, z
  // Inside along the axes that are not periodic (a periodic axis has no outside).
  bool contains(const Vec3& p) const {
    for (int k = 0; k < 3; ++k)
      if (!periodic[k] && (p[k] < lo[k] || p[k] > hi[k])) return false;
    return true;
  }
  PeriodicCell cell() const {
    PeriodicCell c;
    if (!active) return c;
    c.lo = lo;
    for (int k = 0; k < 3; ++k)
      if (periodic[k]) c.length[k] = hi[k] - lo[k], c.any = true;
    return c;
  }
};

struct SolveLimits {
  double mean_ratio = 1e-5;      // stop when mean and max unbalanced-force ratios are below
  double max_ratio = 1e-5;
  std::uint64_t max_steps = 1000000;
  double max_time = kInf;        // model time cap
  std::uint64_t check_every = 10;
  // FIRE relaxation (Bitzek et al. 2006) instead of local damping: for static states
  // (packing), not for dynamics. keep_fire_state continues an earlier solve's FIRE state.
  bool fire = false;
  bool keep_fire_state = false;
  // FIRE's time step grows while the power stays positive, up to this multiple of the
  // automatic one, and halves (not below it) when the power turns negative.
  double fire_dt_max = 1;
};

// State of the FIRE relaxation between steps: the mixing coefficient, the number of
// steps since the power F.v last turned negative, and the time-step factor.
struct FireState {
  double mix = 0.1;
  std::uint32_t downhill = 0;
  double dt_factor = 1;
};

struct SolveResult {
  bool converged = false;
  std::uint64_t steps = 0;
  double mean_ratio = 0, max_ratio = 0;
};

struct ContactEvent {
  enum Kind : std::uint8_t { Created, Deleted, SlipChanged, BondBroken } kind;
  ContactType type;
  BallId id1;
  std::uint64_t piece2;
  std::uint8_t model;
  std::uint32_t crack = 0;  // BondBroken: index into Model::cracks
};

// Which contacts m.bond / m.unbond act on: those of bondable models whose gap lies in
// [gap_lo, gap_hi] and, when `range` is set, whose balls are all inside it.
struct BondSelection {
  double gap_lo = -kInf, gap_hi = 0;
  const Range* range = nullptr;
  int type = -1;  // -1: any contact type
};

// A distribution for strength scatter: uniform within +- fraction of each contact's
// value, or Gaussian with an absolute standard deviation, redrawn while negative.
struct Scatter {
  enum Kind : std::uint8_t { Uniform, Gaussian } kind = Uniform;
  double width = 0;  // Uniform: fraction; Gaussian: standard deviation (property units)
};

// A handle to one contact, valid until contacts are next created or deleted.
struct ContactRef {
  std::uint8_t model;
  std::uint32_t index;
};

class Model {
 public:
  explicit Model(std::uint64_t seed = 0);
  ~Model();
  Model(const Model&) = delete;
  Model& operator=(const Model&) = delete;

  // ---- settings
  Vec3 gravity = Vec3::Zero();
  Domain domain;
  TimestepMode timestep;
  // Verlet skin: pairs within this distance of touching are candidates. <= 0: automatic
  // (0.2 times the mean radius at the first detection).
  double skin = 0;
  bool energy_tracking = false;
  std::uint32_t reorder_every = 20;  // rebuilds between space-filling-curve reorders (0: never)
  // OpenMP threads for this model's runs (cycle, solve, update_forces set them on entry,
  // so two models in one script keep their own counts); 0 (default) uses the process's.
  void set_threads(int n);
  int threads() const;

  // ---- balls
  BallId add_ball(const BallSpec& spec);
  void delete_ball(BallId id);
  void delete_balls(const std::vector<BallId>& ids);  // one pass over the contacts
  Balls balls;

  // ---- clumps (rigid bodies of pebbles; see core/clump.hpp)
  ClumpId add_clump(const ClumpSpec& spec);
  ClumpId add_clump(const ClumpTemplate& shape, const ClumpPlacement& at);
  // Replaces each ball by a clump of the template's shape with the same volume, centre,
  // density, velocity, spin, damping and groups, turned to a uniformly random
  // orientation drawn from the model's generator (in the order of `ids`).
  void replace_by_clumps(const ClumpTemplate& shape, const std::vector<BallId>& ids);
  std::vector<Clump> clumps;  // indexed by ClumpId; do not add directly

  // ---- walls
  WallId add_wall(Wall w);
  void delete_wall(WallId id);
  Wall& wall(WallId id);
  const Wall& wall(WallId id) const;
  Wall& wall(const std::string& name);
  std::vector<Wall> walls;  // do not add or remove directly: use add_wall / delete_wall

  // ---- pressure layers (membranes: balls pushed towards an axis; motion/pressure_layer.hpp)
  // Adds a layer (validated; applied at once and every step) and returns its id.
  int add_pressure_layer(PressureLayer p);
  void remove_pressure_layer(int id);
  const std::vector<PressureLayer>& pressure_layers() const { return pressure_layers_; }
  // For checkpoints: the layers as saved (ids, unit axes) and the next id, not applied
  // (the balls' applied forces are restored with them).
  int next_pressure_layer_id() const { return next_pressure_layer_id_; }
  void restore_pressure_layers(std::vector<PressureLayer> layers, int next_id);

  // ---- groups
  GroupNames group_names;
  void set_ball_group(BallId id, const std::string& group, bool member = true);
  void set_wall_group(WallId id, const std::string& group, bool member = true);
  // Call after changing group masks directly, so rules are matched again.
  void groups_changed() { rules_dirty_ = true; }
  // Call after editing ball or wall positions, radii or velocities directly, so forces are
  // recomputed and detection runs again before the next step.
  void geometry_changed() { invalidate(); }
  // After a density change: the automatic time step's m/k is summed again before the
  // next step (a lighter ball needs a shorter step at once).
  void masses_changed() { stiffness_valid_ = false; }

  // ---- contact models
  Assignment assignment;
  void rules_changed() { rules_dirty_ = true; need_rebuild_ = true; }
  // Re-creates every contact with the model and properties its rule now gives (fresh
  // state). Used after the assignment rules changed.
  void reassign_contacts();
  std::size_t contact_count() const;
  // What the model's storage holds, part by part (memory_use.hpp), in a fixed order.
  std::vector<MemoryPart> memory_use() const;
  ContactGroupBase& group(std::uint8_t model) { return *groups_[model]; }
  const ContactGroupBase& group(std::uint8_t model) const { return *groups_[model]; }
  std::size_t model_count() const { return groups_.size(); }
  // Puts in the contacts of a model built elsewhere (a restore reads them into a group of
  // their own before it changes the model).
  void adopt_group(std::uint8_t model, std::unique_ptr<ContactGroupBase> g) {
    if (g->name() != groups_[model]->name())
      throw Error("model: contacts of '" + std::string(g->name()) + "' offered for '" +
                  std::string(groups_[model]->name()) + "'");
    groups_[model] = std::move(g);
  }
  std::vector<ContactRef> contacts_of_ball(BallId id) const;
  // Installs bonds (fresh, at zero force) at the selected contacts; returns how many.
  std::size_t bond(const BondSelection& sel);
  // Removes the bonds of the selected contacts (gap ignored unless set); returns how many.
  std::size_t unbond(const BondSelection& sel);
  // Draws a property of every contact of `model` (in a range, if given) from the
  // distribution around its current value, in a fixed contact order from the model's
  // generator: the same seed gives the same sample. Returns how many were drawn.
  std::size_t scatter(std::string_view model, std::string_view field, const Scatter& d,
                      const Range* range = nullptr);

  // ---- metadata: named strings kept with the model and in checkpoints (for example the
  // parameters a sample was generated with)
  std::map<std::string, std::string> metadata;

  // ---- crack records (one per bond or element failure, in order)
  std::vector<Crack> cracks;

  // ---- cycling
  void cycle(std::uint64_t steps);
  SolveResult solve(const SolveLimits& lim);
  double time() const { return time_; }
  std::uint64_t step() const { return step_; }
  double dt() const { return dt_; }  // the time step of the last step
  // Mean (sum |F_unbalanced| / sum |F_loads|) and maximum per-ball unbalanced-force ratios.
  std::pair<double, double> unbalanced_ratios() const;

  // Hooks run every `every` steps, before or after the force computation.
  enum class HookPoint { BeforeForces, AfterForces };
  int add_hook(HookPoint at, std::function<void(Model&)> fn, std::uint64_t every = 1);
  void remove_hook(int handle);
  // Contact events (created, deleted, slip change), delivered after each step's forces.
  std::function<void(Model&, const std::vector<ContactEvent>&)> on_contact_events;

  // ---- energy
  const Energy& energy() const { return energy_; }
  double kinetic_energy() const;
  double strain_energy() const;

  // ---- histories (time series sampled at the end of every step; saved in checkpoints)
  Histories histories;

  // ---- random numbers (seeded; saved in checkpoints)
  std::mt19937_64 rng;
  std::uint64_t seed() const { return seed_; }

  // Forces up to date with positions (false after balls or walls were edited).
  bool forces_valid() const { return forces_valid_; }
  // Computes contact forces at the current positions without moving anything (and
  // without incrementing incremental springs: no time passes).
  void update_forces();

  // ---- internals exposed for checkpoints and output
  const BallBallPairs& ball_pairs() const { return bb_; }
  const BallFacetPairs& facet_pairs() const { return bf_; }
  RebuildReference& rebuild_reference() { return ref_pos_; }
  const RebuildReference& rebuild_reference() const { return ref_pos_; }
  std::vector<double>& wall_travel() { return wall_travel_; }
  const std::vector<double>& wall_travel() const { return wall_travel_; }
  double effective_skin() const { return skin_; }
  std::uint32_t rebuild_count() const { return rebuilds_; }
  // keep_order: the contacts stay in the saved order (a file of this format, whose run
  // sorted them as its pairs are sorted), else they are sorted into pair order.
  void set_state_after_restore(double time, std::uint64_t step, double dt, double skin,
                               std::uint32_t rebuilds, bool forces_valid, bool stiffness_valid,
                               Energy e, WallId next_wall, std::uint64_t seed, bool keep_order);
  std::size_t wall_index(WallId id) const;

  WallId next_wall_id() const { return next_wall_id_; }
  // Also for checkpoints: the frozen time step of TimestepMode::Measure (inf until
  // measured), and whether a full rebuild is due at the next force computation.
  double measured_dt() const { return measured_dt_; }
  void set_measured_dt(double dt) { measured_dt_ = dt; }
  double least_m_over_k() const { return least_m_over_k_; }
  // whether it is from the forces' last gather (not after fixed steps, which skip the sums)
  bool stiffness_valid() const { return stiffness_valid_; }
  void set_least_m_over_k(double v) { least_m_over_k_ = v; }
  bool rebuild_pending() const { return need_rebuild_; }

 private:
  struct Hook {
    int handle;
    HookPoint at;
    std::uint64_t every;
    std::function<void(Model&)> fn;
  };
  void one_step();
  double compute_dt();
  void integrate(double dt);
  void fire_adjust(double dt_max);
  void integrate_clumps(double dt);
  void move_walls(double dt);
  void apply_domain();
  void apply_pressure_layers();
  bool rebuild_needed() const;
  // restoring: rebuild from the saved reference positions without resetting them;
  // keep_order: the contacts keep their order (else sorted into pair order).
  void rebuild(bool restoring = false, bool keep_order = false);
  void map_contacts_to_pairs(bool sort);
  void match_rules();
  void narrow_phase();
  void create_contact(ContactType t, std::uint32_t pair);
  void delete_contact(std::uint8_t model, std::uint32_t index);
  void refresh_forces(double dt);
  // The per-ball timestep stiffnesses are summed only when the time step is computed
  // from them (a fixed time step skips that work).
  bool needs_stiffness() const;
  void compute_forces(double dt, bool stiffness);
  void collect_breaks();
  void gather(bool stiffness);
  // Calls f(model, contact, second) for each contact of the ball in slot s, from its pair
  // lists (valid while no rebuild is pending): ball-ball pairs first, then facets;
  // `second` when the ball is piece 2.
  template <class F>
  void for_each_listed_contact(std::uint32_t s, F&& f) const {
    // by partner id: first the partners with lower ids (the ball is piece 2), then the rest
    for (std::uint32_t k = lists_.second_start[s]; k < lists_.second_start[s + 1]; ++k) {
      const std::uint32_t p = lists_.second[k];
      if (bb_.contact[p] != kNoContact) f(bb_.model[p], std::uint32_t(bb_.contact[p]), true);
    }
    for (std::uint32_t p = lists_.first[s]; p < lists_.first[s + 1]; ++p)
      if (bb_.contact[p] != kNoContact) f(bb_.model[p], std::uint32_t(bb_.contact[p]), false);
    for (std::uint32_t k = lists_.bf_start[s]; k < lists_.bf_start[s + 1]; ++k) {
      const std::uint32_t p = lists_.bf[k];
      if (bf_.contact[p] != kNoContact) f(bf_.model[p], std::uint32_t(bf_.contact[p]), false);
    }
  }
  std::vector<double> contact_loads() const;
  void run_hooks(HookPoint at);
  void deliver_events();
  void reorder_balls();
  void invalidate() { forces_valid_ = false; need_rebuild_ = true; }

  std::vector<std::unique_ptr<ContactGroupBase>> groups_;
  BallBallPairs bb_;
  BallFacetPairs bf_;
  BallPairLists lists_;
  RebuildReference ref_pos_;           // ball positions at the last rebuild
  std::vector<double> wall_travel_;    // wall vertex travel bound since the last rebuild
  std::vector<std::uint32_t> wall_slot_;  // wall id -> index into walls, or kNoWall
  std::vector<Hook> hooks_;
  std::vector<PressureLayer> pressure_layers_;
  int next_pressure_layer_id_ = 1;
  std::vector<ContactEvent> events_;
  Energy energy_;
  double time_ = 0, dt_ = 0, skin_ = 0, measured_dt_ = kInf;
  std::uint64_t step_ = 0, seed_ = 0;
  std::uint32_t rebuilds_ = 0;
  WallId next_wall_id_ = 1;
  int next_hook_ = 1;
  bool forces_valid_ = false, need_rebuild_ = true, rules_dirty_ = true;
  bool stiffness_valid_ = false;  // least_m_over_k_ is from the last force gather
  // The least m/k over the balls (mass over the summed translational stiffnesses of its
  // contacts, inertia over the rotational ones) at the last gather that summed them: the
  // square of the critical time step. One number, not the sums per ball (16 B a ball).
  double least_m_over_k_ = kInf;
  bool relaxing_ = false;  // FIRE solve in progress: local damping is off
  FireState fire_;
  int threads_ = 0;
  void use_threads() const;
};

}  // namespace talus
