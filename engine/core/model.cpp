#include "core/model.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>

#include "core/det_sum.hpp"
#include "core/error.hpp"

namespace talus {

namespace {
constexpr std::uint32_t kNoWall = 0xffffffffu;
}

Model::Model(std::uint64_t seed) : rng(seed), seed_(seed) {
  for (const auto& m : contact_models()) {
    if (m.state_bytes != m.declared_bytes)
      throw Error("contact model " + std::string(m.name) +
                  ": its State has members without a field declaration");
    if (m.fields.size() > ContactGroupBase::kMaxFields)
      throw Error("contact model " + std::string(m.name) + ": more than " +
                  std::to_string(ContactGroupBase::kMaxFields) + " fields");
    groups_.push_back(m.make());
  }
}

Model::~Model() = default;

void Model::set_threads(int n) {
  if (n < 1) throw Error("model: invalid threads " + std::to_string(n) + " (must be >= 1)");
  threads_ = n;
  omp_set_num_threads(n);
}

int Model::threads() const { return threads_ > 0 ? threads_ : omp_get_max_threads(); }

void Model::use_threads() const {
  if (threads_ > 0 && omp_get_max_threads() != threads_) omp_set_num_threads(threads_);
}

// ---------------------------------------------------------------- balls and walls

BallId Model::add_ball(const BallSpec& spec) {
  const BallId id = balls.create(spec);
  invalidate();
  return id;
}

void Model::delete_ball(BallId id) { delete_balls({id}); }

void Model::delete_balls(const std::vector<BallId>& ids) {
  if (ids.empty()) return;
  for (BallId id : ids) {
    const std::uint32_t s = balls.slot(id);  // (error if it does not exist)
    if (balls.clump[s] >= 0)
      throw Error("ball " + std::to_string(id) + " is a pebble of clump " + std::to_string(balls.clump[s] + 1) +
                  ": pebbles cannot be deleted on their own");
  }
  std::vector<BallId> doomed(ids);
  std::sort(doomed.begin(), doomed.end());
  auto is_doomed = [&](std::uint64_t id) { return std::binary_search(doomed.begin(), doomed.end(), BallId(id)); };
  // one sweep over the contacts, from the back so indices below stay valid
  for (std::uint8_t g = 0; g < groups_.size(); ++g) {
    auto& G = *groups_[g];
    for (std::size_t i = G.size(); i-- > 0;) {
      const ContactCommon& c = G.common[i];
      if (is_doomed(c.id1) || (c.type == ContactType::BallBall && is_doomed(c.piece2)))
        delete_contact(g, std::uint32_t(i));
    }
  }
  for (BallId id : ids) balls.remove(id);
  invalidate();
}

WallId Model::add_wall(Wall w) {
  w.id = next_wall_id_++;
  if (w.name.empty()) w.name = "wall" + std::to_string(w.id);
  for (const auto& o : walls)
    if (o.name == w.name) throw Error("wall '" + w.name + "': a wall with this name exists");
  walls.push_back(std::move(w));
  wall_travel_.push_back(0.0);
  wall_slot_.resize(next_wall_id_, kNoWall);
  wall_slot_[walls.back().id] = std::uint32_t(walls.size() - 1);
  invalidate();
  return walls.back().id;
}

void Model::delete_wall(WallId id) {
  const std::size_t w = wall_index(id);
  for (std::uint8_t g = 0; g < groups_.size(); ++g) {
    auto& G = *groups_[g];
    for (std::size_t i = G.size(); i-- > 0;) {
      const ContactCommon& c = G.common[i];
      if (c.type == ContactType::BallFacet && key_wall(c.piece2) == id)
        delete_contact(g, std::uint32_t(i));
    }
  }
  walls.erase(walls.begin() + std::ptrdiff_t(w));
  wall_travel_.erase(wall_travel_.begin() + std::ptrdiff_t(w));
  std::fill(wall_slot_.begin(), wall_slot_.end(), kNoWall);
  for (std::size_t k = 0; k < walls.size(); ++k) wall_slot_[walls[k].id] = std::uint32_t(k);
  invalidate();
}

std::size_t Model::wall_index(WallId id) const {
  if (id >= wall_slot_.size() || wall_slot_[id] == kNoWall)
    throw Error("wall " + std::to_string(id) + ": no such wall");
  return wall_slot_[id];
}

Wall& Model::wall(WallId id) { return walls[wall_index(id)]; }
const Wall& Model::wall(WallId id) const { return walls[wall_index(id)]; }

Wall& Model::wall(const std::string& name) {
  std::vector<std::string> names;
  for (auto& w : walls) {
    if (w.name == name) return w;
    names.push_back(w.name);
  }
  throw Error("unknown wall '" + name + "'");
}

void Model::set_ball_group(BallId id, const std::string& group, bool member) {
  const std::uint32_t s = balls.slot(id);
  const GroupMask m = group_names.mask(group);
  balls.groups[s] = member ? (balls.groups[s] | m) : (balls.groups[s] & ~m);
  rules_dirty_ = true;
}

void Model::set_wall_group(WallId id, const std::string& group, bool member) {
  Wall& w = wall(id);
  const GroupMask m = group_names.mask(group);
  w.groups = member ? (w.groups | m) : (w.groups & ~m);
  rules_dirty_ = true;
}

std::size_t Model::contact_count() const {
  std::size_t n = 0;
  for (const auto& g : groups_) n += g->size();
  return n;
}

std::vector<MemoryPart> Model::memory_use() const {
  std::vector<MemoryPart> out{{"balls", balls.held_bytes()}};
  for (const auto& g : groups_) {
    const std::string m = "contacts." + std::string(g->name());
    out.push_back({m + ".common", g->common_bytes()});
    out.push_back({m + ".state", g->state_bytes()});
    out.push_back({m + ".sets", g->set_bytes()});
    out.push_back({m + ".results", g->result_bytes()});
  }
  out.push_back({"pairs", held_bytes(bb_.a) + held_bytes(bb_.b) + held_bytes(bb_.contact) + held_bytes(bb_.model) +
                              held_bytes(bb_.rule) + held_bytes(bb_.persistent) + held_bytes(bf_.ball) +
                              held_bytes(bf_.wall) + held_bytes(bf_.facet) + held_bytes(bf_.contact) +
                              held_bytes(bf_.model) + held_bytes(bf_.rule) + held_bytes(bf_.persistent) +
                              held_bytes(bf_.closest)});
  out.push_back({"pair lists", held_bytes(lists_.first) + held_bytes(lists_.second_start) +
                                   held_bytes(lists_.second) + held_bytes(lists_.bf_start) + held_bytes(lists_.bf)});
  out.push_back({"rebuild reference", ref_pos_.held_bytes() + held_bytes(wall_travel_)});
  std::size_t w = held_bytes(walls) + held_bytes(wall_slot_);
  for (const Wall& x : walls)
    w += held_bytes(x.vertices) + held_bytes(x.facets) + held_bytes(x.normal) + held_bytes(x.edge_neighbor) +
         held_bytes(x.vertex_facet_start) + held_bytes(x.vertex_facet);
  out.push_back({"walls", w});
  std::size_t c = held_bytes(clumps);
  for (const Clump& x : clumps) c += held_bytes(x.pebbles) + held_bytes(x.body);
  out.push_back({"clumps", c});
  out.push_back({"cracks", held_bytes(cracks)});
  std::size_t h = held_bytes(histories.all());
  for (const History& x : histories.all()) h += held_bytes(x.steps) + held_bytes(x.times) + held_bytes(x.values);
  out.push_back({"histories", h});
  return out;
}

std::vector<ContactRef> Model::contacts_of_ball(BallId id) const {
  std::vector<ContactRef> out;
  // The ball's own pair lists hold every pair (so every contact) since the last rebuild:
  // no scan over all contacts (a loop over the balls of a CF 3 core asking each for its
  // contacts took six minutes). While a rebuild is pending (balls added or deleted) the
  // lists may be stale, and the scan below answers.
  const auto slot = balls.find(id);
  if (slot && !need_rebuild_ && *slot + 1 < lists_.first.size() && *slot + 1 < lists_.bf_start.size()) {
    for_each_listed_contact(*slot, [&](std::uint8_t g, std::uint32_t c, bool) { out.push_back({g, c}); });
    // in storage order, as the scan gives them
    std::sort(out.begin(), out.end(), [](const ContactRef& a, const ContactRef& b) {
      return a.model != b.model ? a.model < b.model : a.index < b.index;
    });
    return out;
  }
  for (std::uint8_t g = 0; g < groups_.size(); ++g)
    for (std::uint32_t i = 0; i < groups_[g]->size(); ++i) {
      const ContactCommon& c = groups_[g]->common[i];
      if (c.id1 == id || (c.type == ContactType::BallBall && c.piece2 == id))
        out.push_back({g, i});
    }
  return out;
}

// ---------------------------------------------------------------- hooks and events

int Model::add_hook(HookPoint at, std::function<void(Model&)> fn, std::uint64_t every) {
  if (every == 0) throw Error("hook: invalid every 0 (must be >= 1)");
  hooks_.push_back({next_hook_, at, every, std::move(fn)});
  return next_hook_++;
}

void Model::remove_hook(int handle) {
  std::erase_if(hooks_, [&](const Hook& h) { return h.handle == handle; });
}

void Model::run_hooks(HookPoint at) {
  for (std::size_t i = 0; i < hooks_.size(); ++i) {
    const Hook h = hooks_[i];  // a hook may add or remove hooks
    if (h.at == at && step_ % h.every == 0) h.fn(*this);
  }
}

void Model::deliver_events() {
  if (on_contact_events) {
    for (std::uint8_t g = 0; g < groups_.size(); ++g) {
      const auto& G = *groups_[g];
      for (std::size_t i = 0; i < G.size(); ++i)
        if (G.common[i].slip_changed)
          events_.push_back({ContactEvent::SlipChanged, G.common[i].type, G.common[i].id1,
                             G.common[i].piece2, g});
    }
    if (!events_.empty()) on_contact_events(*this, events_);
  }
  events_.clear();
}

// ---------------------------------------------------------------- cycling

void Model::update_forces() {
  use_threads();
  refresh_forces(0);
}

// `dt` is the time since the last force computation: the increments of incremental laws
// (shear springs, bonds) are taken over it, so a refresh without a step adds nothing.
void Model::refresh_forces(double dt) {
  if (rebuild_needed())
    rebuild();
  else if (rules_dirty_)
    match_rules();
  narrow_phase();
  const bool stiffness = needs_stiffness();
  compute_forces(dt, stiffness);
  gather(stiffness);
  stiffness_valid_ = stiffness;
  forces_valid_ = true;
}

void Model::one_step() {
  if (!forces_valid_) refresh_forces(0);
  const double dt = compute_dt();
  integrate(dt);
  if (!clumps.empty()) integrate_clumps(dt);
  // Positions have moved: should a wall controller or a hook throw before the forces
  // are recomputed, the model must still know that its forces are stale.
  forces_valid_ = false;
  if (domain.active) apply_domain();
  move_walls(dt);
  if (!pressure_layers_.empty()) apply_pressure_layers();
  time_ += dt;
  ++step_;
  dt_ = dt;
  run_hooks(HookPoint::BeforeForces);
  refresh_forces(dt);
  run_hooks(HookPoint::AfterForces);
  deliver_events();
  histories.sample(*this);
}

void Model::apply_domain() {
  if (const PeriodicCell cell = domain.cell(); cell.any) {
    // Through a periodic face: back in at the other. A clump goes by its centre of mass,
    // its pebbles with it (they may stick out of the cell; distances take the nearest
    // image anyway).
    const std::size_t n = balls.size();
#pragma omp parallel for schedule(static)
    for (std::size_t s = 0; s < n; ++s)
      if (balls.clump[s] < 0) balls.pos[s] = cell.wrap(balls.pos[s]);
    for (Clump& c : clumps) {
      if (c.pebbles.empty()) continue;
      const Vec3 shift = cell.wrap(c.pos) - c.pos;
      if (shift.squaredNorm() == 0) continue;
      c.pos += shift;
      for (BallId id : c.pebbles) balls.pos[balls.slot(id)] += shift;
    }
  }
  std::vector<BallId> out;
  for (std::uint32_t s = 0; s < balls.size(); ++s)
    if (!domain.contains(balls.pos[s])) out.push_back(balls.id[s]);
  if (out.empty()) return;
  if (domain.condition == Domain::Stop) {
    const std::uint32_t s = balls.slot(out[0]);
    throw Error("ball " + std::to_string(out[0]) + " left the domain at step " +
                std::to_string(step_ + 1) + " (position " + format_value(balls.pos[s]) +
                ", velocity " + format_value(balls.vel[s]) + ")");
  }
  delete_balls(out);
}

void Model::cycle(std::uint64_t steps) {
  use_threads();
  for (std::uint64_t i = 0; i < steps; ++i) one_step();
}

SolveResult Model::solve(const SolveLimits& lim) {
  if (lim.check_every == 0) throw Error("solve: invalid check_every 0 (must be >= 1)");
  require_positive("solve", "mean_ratio", lim.mean_ratio);
  require_positive("solve", "max_ratio", lim.max_ratio);
  SolveResult r;
  const double t_end = time_ + lim.max_time;
  require_range("solve", "fire_dt", lim.fire_dt_max, 1, 10);
  if (lim.fire) {
    if (!lim.keep_fire_state) fire_ = FireState{};
    fire_.dt_factor = std::min(fire_.dt_factor, lim.fire_dt_max);  // a continued solve may lower it
  }
  use_threads();
  // local damping comes back (or stays off, for a solve inside a hook of a FIRE solve)
  // even when a step throws
  struct Restore { bool& flag; bool was; ~Restore() { flag = was; } } restore{relaxing_, relaxing_};
  relaxing_ = lim.fire;
  while (r.steps < lim.max_steps && time_ < t_end) {
    const std::uint64_t n = std::min(lim.check_every, lim.max_steps - r.steps);
    for (std::uint64_t i = 0; i < n; ++i) {
      one_step();
      if (lim.fire) fire_adjust(lim.fire_dt_max);
    }
    r.steps += n;
    std::tie(r.mean_ratio, r.max_ratio) = unbalanced_ratios();
    if (r.mean_ratio <= lim.mean_ratio && r.max_ratio <= lim.max_ratio) {
      r.converged = true;
      break;
    }
  }
  return r;
}

// Each ball's sum of its contacts' force magnitudes, from the last force computation: the
// ratios' loads. Summed only when a ratio is asked for (a solve's check, a history), not by
// the gather every step: one serial pass in contact order, the same bits for any thread
// count, valid whether or not the pair lists are (contacts never outlive their balls).
std::vector<double> Model::contact_loads() const {
  std::vector<double> load(balls.size(), 0.0);
  for (const auto& g : groups_)
    for (const ContactCommon& c : g->common) {
      const double f = c.force.norm();
      load[balls.slot(c.id1)] += f;
      if (c.type == ContactType::BallBall) load[balls.slot(BallId(c.piece2))] += f;
    }
  return load;
}

std::pair<double, double> Model::unbalanced_ratios() const {
  const std::size_t n = balls.size();
  auto free_ball = [&](std::size_t s) {
    return !(balls.flags[s] & kGhost) && (balls.fix[s] & kFixVel) != kFixVel;
  };
  auto unbalanced = [&](std::size_t s) {
    return (balls.force[s] + balls.applied_force_at(s) + balls.mass(s) * gravity).norm();
  };
  const std::vector<double> contact = contact_loads();
  auto loads = [&](std::size_t s) {
    return contact[s] + balls.mass(s) * gravity.norm() + balls.applied_force_at(s).norm();
  };
  const double su = det_sum<double>(n, [&](std::size_t s) { return free_ball(s) ? unbalanced(s) : 0.0; });
  const double sl = det_sum<double>(n, [&](std::size_t s) { return free_ball(s) ? loads(s) : 0.0; });
  double mx = 0;
#pragma omp parallel for reduction(max : mx)
  for (std::size_t s = 0; s < n; ++s) {
    if (!free_ball(s)) continue;
    const double l = loads(s);
    if (l > 0) mx = std::max(mx, unbalanced(s) / l);
  }
  return {sl > 0 ? su / sl : 0.0, mx};
}

double Model::kinetic_energy() const {
  // a clump counts once, as a rigid body, not as the sum of its overlapping pebbles
  const double free = det_sum<double>(balls.size(), [&](std::size_t s) {
    if (balls.clump[s] >= 0) return 0.0;
    return 0.5 * (balls.mass(s) * balls.vel[s].squaredNorm() + balls.inertia(s) * balls.spin[s].squaredNorm());
  });
  double rigid = 0;
  for (const Clump& c : clumps) rigid += c.kinetic_energy();
  return free + rigid;
}

double Model::strain_energy() const {
  double e = 0;
  for (const auto& g : groups_) e += g->strain_energy(balls);
  return e;
}

void Model::set_state_after_restore(double time, std::uint64_t step, double dt, double skin_used,
                                    std::uint32_t rebuilds, bool forces_valid, bool stiffness_valid,
                                    Energy e, WallId next_wall, std::uint64_t seed, bool keep_order) {
  time_ = time;
  step_ = step;
  dt_ = dt;
  skin_ = skin_used;
  rebuilds_ = rebuilds;
  energy_ = e;
  seed_ = seed;
  next_wall_id_ = next_wall;
  wall_slot_.assign(next_wall_id_, kNoWall);
  for (std::size_t k = 0; k < walls.size(); ++k) wall_slot_[walls[k].id] = std::uint32_t(k);
  wall_travel_.resize(walls.size(), 0.0);
  if (balls.size() > 0) rebuild(true, keep_order);
  forces_valid_ = forces_valid;
  stiffness_valid_ = forces_valid && stiffness_valid;  // the saved least m/k
}

}  // namespace talus
