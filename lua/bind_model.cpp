// The model from Lua: talus.model{...}, its settings and read-outs as properties, cycling
// (cycle, solve, with a progress line on a terminal), callbacks at cycle points and on
// contact events, and the module table that ties every binding file together.
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>

#include "bindings.hpp"
#include "handle_type.hpp"
#include "lua_util.hpp"
#include "core/random.hpp"
#include "core/suggest.hpp"

namespace talus::lua {

namespace {

using Clock = std::chrono::steady_clock;

struct ModelBox {
  LuaModel* lm;
};

Model& M(lua_State* L) { return *check_model(L, 1).model; }

void push_timestep(lua_State* L, const TimestepMode& t) {
  if (t.kind == TimestepMode::Fixed) return lua_pushnumber(L, t.fixed);
  const TimestepMode def;
  if (t.kind == TimestepMode::Auto && t.safety == def.safety && t.max == def.max) {
    lua_pushstring(L, "auto");
    return;
  }
  lua_newtable(L);
  lua_pushstring(L, t.kind == TimestepMode::Auto ? "auto" : "measure");
  lua_setfield(L, -2, "mode");
  if (t.kind == TimestepMode::Measure) {
    set_integer(L, "steps", std::int64_t(t.measure_steps));
  }
  set_number(L, "safety", t.safety);
  set_number(L, "max", t.max);
}

// "auto", a number (fixed), or {mode = "auto" | "measure" | "fixed", steps, safety, max, dt}.
TimestepMode read_timestep(lua_State* L, int idx, TimestepMode t) {
  if (lua_type(L, idx) == LUA_TSTRING) {
    const std::string s = lua_tostring(L, idx);
    if (s != "auto") raise(L, "timestep: expected \"auto\", a number or a table, got \"" + s + "\"");
    t.kind = TimestepMode::Auto;
    return t;
  }
  if (lua_type(L, idx) == LUA_TNUMBER) {
    t.kind = TimestepMode::Fixed;
    t.fixed = check_finite(L, idx, "timestep");
    require_positive("timestep", "dt", t.fixed);
    return t;
  }
  check_keys(L, idx, "timestep", {"mode", "steps", "safety", "max", "dt"});
  const std::string mode = opt_string(L, idx, "mode", "auto");
  if (mode == "auto") t.kind = TimestepMode::Auto;
  else if (mode == "measure") t.kind = TimestepMode::Measure;
  else if (mode == "fixed") t.kind = TimestepMode::Fixed;
  else raise(L, "timestep: unknown mode '" + mode + "' (auto, measure or fixed)");
  t.measure_steps = std::uint64_t(opt_integer(L, idx, "steps", std::int64_t(t.measure_steps)));
  t.safety = opt_finite(L, idx, "safety", t.safety);
  require_range("timestep", "safety", t.safety, 1e-6, 1);
  t.max = opt_finite(L, idx, "max", t.max);
  require_positive("timestep", "max", t.max);
  if (t.kind == TimestepMode::Fixed) {
    t.fixed = req_finite(L, idx, "dt", "timestep");
    require_positive("timestep", "dt", t.fixed);
  }
  if (t.kind == TimestepMode::Measure && t.measure_steps == 0)
    raise(L, "timestep: mode \"measure\" needs steps >= 1");
  return t;
}

const char* condition_name(const Domain& d, int axis) {
  return d.periodic[axis] ? "periodic" : d.condition == Domain::Stop ? "stop" : "destroy";
}

void push_domain(lua_State* L, const Domain& d) {
  if (!d.active) return lua_pushnil(L);
  lua_createtable(L, 0, 3);
  set_vec3(L, "lo", d.lo);
  set_vec3(L, "hi", d.hi);
  if (d.periodic[0] == d.periodic[1] && d.periodic[1] == d.periodic[2]) {
    lua_pushstring(L, condition_name(d, 0));
  } else {
    lua_createtable(L, 3, 0);
    for (int k = 0; k < 3; ++k) {
      lua_pushstring(L, condition_name(d, k));
      lua_rawseti(L, -2, k + 1);
    }
  }
  lua_setfield(L, -2, "condition");
}

// {lo = p, hi = q [, condition = c | {cx, cy, cz}]}, c one of "destroy", "stop",
// "periodic" (one of destroy and stop for the axes that are not periodic), or nil /
// false for none.
Domain read_domain(lua_State* L, int idx) {
  Domain d;
  if (lua_isnoneornil(L, idx) || (lua_isboolean(L, idx) && !lua_toboolean(L, idx))) return d;
  idx = lua_absindex(L, idx);
  check_keys(L, idx, "domain", {"lo", "hi", "condition"});
  d.lo = req_vec3(L, idx, "lo", "domain");
  d.hi = req_vec3(L, idx, "hi", "domain");
  if (!((d.hi.array() > d.lo.array()).all()))
    raise(L, "domain: hi " + format_value(d.hi) + " must exceed lo " + format_value(d.lo) + " in every component");
  std::array<std::string, 3> c{"destroy", "destroy", "destroy"};
  lua_getfield(L, idx, "condition");
  if (lua_type(L, -1) == LUA_TSTRING) {
    c.fill(lua_tostring(L, -1));
  } else if (lua_istable(L, -1)) {
    if (lua_rawlen(L, -1) != 3) raise(L, "domain: condition as a table needs 3 entries (x, y, z)");
    for (int k = 0; k < 3; ++k) {
      lua_rawgeti(L, -1, k + 1);
      if (lua_type(L, -1) != LUA_TSTRING)
        raise(L, std::string("domain: condition[") + char('1' + k) + "] must be a string, got " + luaL_typename(L, -1));
      c[k] = lua_tostring(L, -1);
      lua_pop(L, 1);
    }
  } else if (!lua_isnil(L, -1)) {
    raise(L, std::string("domain: condition must be a string or a table of 3, got ") + luaL_typename(L, -1));
  }
  lua_pop(L, 1);
  bool stop = false, destroy = false;
  for (int k = 0; k < 3; ++k) {
    if (c[k] == "periodic") d.periodic[k] = true;
    else if (c[k] == "stop") stop = true;
    else if (c[k] == "destroy") destroy = true;
    else throw_unknown("condition", c[k], "domain", {"destroy", "stop", "periodic"});
  }
  if (stop && destroy) raise(L, "domain: the axes that are not periodic take one condition, \"destroy\" or \"stop\", not both");
  d.condition = stop ? Domain::Stop : Domain::Destroy;
  d.active = true;
  return d;
}

// Mean coordination number: contacts that carry force, per ball (a ball-ball contact
// counts for both balls, a ball-facet contact for its ball).
double coordination(const Model& m) {
  if (m.balls.size() == 0) return 0;
  double n = 0;
  for (std::uint8_t g = 0; g < m.model_count(); ++g)
    for (const auto& c : m.group(g).common)
      if (c.force.squaredNorm() > 0) n += c.type == ContactType::BallBall ? 2 : 1;
  return n / double(m.balls.size());
}

using MP = Property<ModelBox>;
Model& mb(ModelBox& b) { return *b.lm->model; }

const std::vector<MP> kModelProps = {
    {"time", "s", "Model time.", [](lua_State* L, ModelBox& b) { lua_pushnumber(L, mb(b).time()); }, nullptr},
    {"step", "-", "Steps taken.", [](lua_State* L, ModelBox& b) { lua_pushinteger(L, lua_Integer(mb(b).step())); }, nullptr},
    {"dt", "s", "Time step of the last step.", [](lua_State* L, ModelBox& b) { lua_pushnumber(L, mb(b).dt()); }, nullptr},
    {"gravity", "m/s^2", "Gravitational acceleration.",
     [](lua_State* L, ModelBox& b) { push_vec3(L, mb(b).gravity); },
     [](lua_State* L, ModelBox& b, int i) { mb(b).gravity = check_vec3(L, i, "gravity"); }},
    {"domain", "m",
     "{lo = p, hi = q, condition = c | {cx, cy, cz}}, c \"destroy\" (default), \"stop\" or \"periodic\": balls "
     "leaving it are deleted or stop the run, or along a periodic axis come back in through the opposite face, with "
     "contacts to the nearest image (nil: none). Walls are not periodic.",
     [](lua_State* L, ModelBox& b) { push_domain(L, mb(b).domain); },
     [](lua_State* L, ModelBox& b, int i) {
       mb(b).domain = read_domain(L, i);
       mb(b).geometry_changed();  // pairs through periodic faces are found again
     }},
    {"timestep", "s", "\"auto\" (critical step times safety), a fixed number, or {mode = \"measure\", steps = n}.",
     [](lua_State* L, ModelBox& b) { push_timestep(L, mb(b).timestep); },
     [](lua_State* L, ModelBox& b, int i) { mb(b).timestep = read_timestep(L, i, mb(b).timestep); }},
    {"skin", "m", "Verlet skin of the detection (<= 0: 0.2 times the mean radius).",
     [](lua_State* L, ModelBox& b) { lua_pushnumber(L, mb(b).skin > 0 ? mb(b).skin : mb(b).effective_skin()); },
     [](lua_State* L, ModelBox& b, int i) {
       mb(b).skin = check_finite(L, i, "skin");
       mb(b).geometry_changed();
     }},
    {"energy_tracking", "-", "Track work and dissipation (see energy).",
     [](lua_State* L, ModelBox& b) { lua_pushboolean(L, mb(b).energy_tracking); },
     [](lua_State* L, ModelBox& b, int i) { mb(b).energy_tracking = check_boolean(L, i, "energy_tracking"); }},
    {"threads", "-", "OpenMP threads for this model's runs (results are identical for any count); unset: the process's (--threads).",
     [](lua_State* L, ModelBox& b) { lua_pushinteger(L, mb(b).threads()); },
     [](lua_State* L, ModelBox& b, int i) { mb(b).set_threads(int(check_integer(L, i, "threads"))); }},
    {"reorder_every", "-", "Detection rebuilds between space-filling-curve reorders (0: never).",
     [](lua_State* L, ModelBox& b) { lua_pushinteger(L, mb(b).reorder_every); },
     [](lua_State* L, ModelBox& b, int i) { mb(b).reorder_every = std::uint32_t(check_count(L, i, "reorder_every")); }},
    {"progress", "-", "Show a progress line for long cycle/solve calls on a terminal.",
     [](lua_State* L, ModelBox& b) { lua_pushboolean(L, b.lm->progress); },
     [](lua_State* L, ModelBox& b, int i) { b.lm->progress = check_boolean(L, i, "progress"); }},
    {"seed", "-", "Seed of the model's random generator.",
     [](lua_State* L, ModelBox& b) { lua_pushinteger(L, lua_Integer(mb(b).seed())); }, nullptr},
    {"ball_count", "-", "Number of balls.", [](lua_State* L, ModelBox& b) { lua_pushinteger(L, lua_Integer(mb(b).balls.size())); }, nullptr},
    {"wall_count", "-", "Number of walls.", [](lua_State* L, ModelBox& b) { lua_pushinteger(L, lua_Integer(mb(b).walls.size())); }, nullptr},
    {"contact_count", "-", "Number of contacts (including those not touching yet).",
     [](lua_State* L, ModelBox& b) { lua_pushinteger(L, lua_Integer(mb(b).contact_count())); }, nullptr},
    {"coordination", "-", "Mean coordination number: force-carrying contacts per ball.",
     [](lua_State* L, ModelBox& b) { lua_pushnumber(L, coordination(mb(b))); }, nullptr},
    {"kinetic_energy", "J", "Kinetic energy of the balls (translation and rotation).",
     [](lua_State* L, ModelBox& b) { lua_pushnumber(L, mb(b).kinetic_energy()); }, nullptr},
    {"strain_energy", "J", "Strain energy stored in the contacts.",
     [](lua_State* L, ModelBox& b) { lua_pushnumber(L, mb(b).strain_energy()); }, nullptr},
    {"energy", "J", "Table: kinetic, strain, body_work, boundary_work, local_damping, slip, dashpot, bond_break.",
     [](lua_State* L, ModelBox& b) {
       const Energy& e = mb(b).energy();
       lua_createtable(L, 0, 7);
       const std::pair<const char*, double> kv[] = {
           {"kinetic", mb(b).kinetic_energy()}, {"strain", mb(b).strain_energy()},
           {"body_work", e.body_work}, {"boundary_work", e.boundary_work},
           {"local_damping", e.local_damping}, {"slip", e.slip}, {"dashpot", e.dashpot},
           {"bond_break", e.bond_break}};
       for (const auto& [k, v] : kv) {
         lua_pushnumber(L, v);
         lua_setfield(L, -2, k);
       }
     },
     nullptr},
    {"crack_count", "-", "Number of crack records (bond failures) so far.",
     [](lua_State* L, ModelBox& b) { lua_pushinteger(L, lua_Integer(mb(b).cracks.size())); }, nullptr},
    {"mean_ratio", "-", "Mean unbalanced-force ratio (sum |F unbalanced| / sum |loads|).",
     [](lua_State* L, ModelBox& b) { lua_pushnumber(L, mb(b).unbalanced_ratios().first); }, nullptr},
    {"max_ratio", "-", "Largest unbalanced-force ratio of any ball.",
     [](lua_State* L, ModelBox& b) { lua_pushnumber(L, mb(b).unbalanced_ratios().second); }, nullptr},
};

// ---------------------------------------------------------------- cycling

// Shows "step k/n  rate  eta" on stderr when it is a terminal; silent otherwise.
class Progress {
 public:
  Progress(LuaModel& lm, std::uint64_t total)
      : on_(lm.progress && isatty(2) && total >= 1000), total_(total), balls_(lm.model->balls.size()),
        start_(Clock::now()), last_(start_) {}
  ~Progress() {
    if (shown_) std::fprintf(stderr, "\r%80s\r", "");
  }
  bool on() const { return on_; }
  void update(std::uint64_t done) {
    const auto now = Clock::now();
    if (now - last_ < std::chrono::milliseconds(500)) return;
    last_ = now;
    const double s = std::chrono::duration<double>(now - start_).count();
    const double rate = double(done) / s;
    std::fprintf(stderr, "\r  step %llu/%llu  %.3g steps/s  %.3g ball-steps/s  %.0f s left   ",
                 (unsigned long long)done, (unsigned long long)total_, rate, rate * double(balls_),
                 double(total_ - done) / rate);
    shown_ = true;
  }

 private:
  bool on_, shown_ = false;
  std::uint64_t total_;
  std::size_t balls_;
  Clock::time_point start_, last_;
};

struct ActiveThread {
  ActiveThread(LuaModel& lm, lua_State* L) : lm_(lm), prev_(lm.L) { lm.L = L; }
  ~ActiveThread() { lm_.L = prev_; }
  LuaModel& lm_;
  lua_State* prev_;
};

int m_cycle(lua_State* L) {
  LuaModel& lm = check_model(L, 1);
  const std::uint64_t n = check_count(L, 2, "model:cycle: steps");
  ActiveThread at(lm, L);
  Progress p(lm, n);
  if (!p.on()) {
    lm.model->cycle(n);
    return 0;
  }
  const std::uint64_t chunk = std::max<std::uint64_t>(1, n / 1000);
  for (std::uint64_t done = 0; done < n;) {
    const std::uint64_t k = std::min(chunk, n - done);
    lm.model->cycle(k);
    done += k;
    p.update(done);
  }
  return 0;
}

// m:solve{ratio = 1e-5, max_ratio = 1e-5, steps = 1e6, time = inf, check_every = 10, method, fire_dt}
int m_solve(lua_State* L) {
  LuaModel& lm = check_model(L, 1);
  SolveLimits lim;
  if (!lua_isnoneornil(L, 2)) {
    check_keys(L, 2, "model:solve", {"ratio", "max_ratio", "steps", "time", "check_every", "method", "fire_dt"});
    lim.fire_dt_max = opt_finite(L, 2, "fire_dt", lim.fire_dt_max);
    lim.mean_ratio = opt_finite(L, 2, "ratio", lim.mean_ratio);
    lim.max_ratio = opt_finite(L, 2, "max_ratio", lim.max_ratio);
    if (get_field(L, 2, "steps")) {
      lim.max_steps = check_count(L, -1, "steps");
      lua_pop(L, 1);
    }
    lim.max_time = opt_number(L, 2, "time", lim.max_time);
    if (get_field(L, 2, "check_every")) {
      lim.check_every = check_count(L, -1, "check_every");
      lua_pop(L, 1);
    }
    if (get_field(L, 2, "method")) {
      const std::string method = check_string(L, -1, "method");
      if (method != "damping" && method != "fire")
        raise(L, "model:solve: unknown method '" + method + "' (damping or fire)");
      lim.fire = method == "fire";
      lua_pop(L, 1);
    }
  }
  ActiveThread at(lm, L);
  Progress p(lm, lim.max_steps);
  SolveResult r;
  if (!p.on()) {
    r = lm.model->solve(lim);
  } else {
    // Chunks that are whole multiples of check_every check at the same steps as one call.
    const double t_end = lm.model->time() + lim.max_time;
    const std::uint64_t chunk = lim.check_every * std::max<std::uint64_t>(1, lim.max_steps / lim.check_every / 500);
    while (r.steps < lim.max_steps && lm.model->time() < t_end && !r.converged) {
      SolveLimits part = lim;
      part.max_steps = std::min(chunk, lim.max_steps - r.steps);
      part.max_time = t_end - lm.model->time();
      part.keep_fire_state = r.steps > 0;
      const SolveResult q = lm.model->solve(part);
      r.steps += q.steps;
      r.converged = q.converged;
      r.mean_ratio = q.mean_ratio;
      r.max_ratio = q.max_ratio;
      p.update(r.steps);
    }
  }
  lua_createtable(L, 0, 4);
  lua_pushboolean(L, r.converged);
  lua_setfield(L, -2, "converged");
  set_integer(L, "steps", std::int64_t(r.steps));
  set_number(L, "mean_ratio", r.mean_ratio);
  set_number(L, "max_ratio", r.max_ratio);
  return 1;
}

int m_update_forces(lua_State* L) {
  LuaModel& lm = check_model(L, 1);
  ActiveThread at(lm, L);
  lm.model->update_forces();
  return 0;
}

// m:memory() -> {total = bytes, [part] = bytes, ...}
int m_memory(lua_State* L) {
  LuaModel& lm = check_model(L, 1);
  lua_newtable(L);
  double total = 0;
  for (const MemoryPart& p : lm.model->memory_use()) {
    set_number(L, p.name.c_str(), double(p.bytes));
    total += double(p.bytes);
  }
  set_number(L, "total", total);
  return 1;
}

// ---------------------------------------------------------------- callbacks

// m:every(n, function(m) ... end [, "after" | "before"]) -> handle
int m_every(lua_State* L) {
  LuaModel& lm = check_model(L, 1);
  const std::uint64_t every = check_count(L, 2, "model:every: steps");
  if (every == 0) raise(L, "model:every: steps must be >= 1");
  check_function(L, 3, "model:every: callback");
  const std::string at = lua_isnoneornil(L, 4) ? "after" : check_string(L, 4, "model:every: point");
  Model::HookPoint hp;
  if (at == "after") hp = Model::HookPoint::AfterForces;
  else if (at == "before") hp = Model::HookPoint::BeforeForces;
  else raise(L, "model:every: point must be \"before\" or \"after\" (forces), got \"" + at + "\"");
  lua_pushvalue(L, 3);
  const int fref = luaL_ref(L, LUA_REGISTRYINDEX);
  lua_pushvalue(L, 1);
  const int mref = luaL_ref(L, LUA_REGISTRYINDEX);
  lm.refs.push_back(fref);
  lm.refs.push_back(mref);
  LuaModel* p = &lm;
  const int h = lm.model->add_hook(hp, [p, fref, mref](Model&) {
    lua_State* S = p->L;
    lua_rawgeti(S, LUA_REGISTRYINDEX, fref);
    lua_rawgeti(S, LUA_REGISTRYINDEX, mref);
    call_protected(S, 1, 0, "callback");
  }, every);
  lua_pushinteger(L, h);
  return 1;
}

int m_remove_callback(lua_State* L) {
  LuaModel& lm = check_model(L, 1);
  lm.model->remove_hook(int(check_integer(L, 2, "model:remove_callback: handle")));
  return 0;
}

// m:pressure_layer{group, stress, arc, height [, point, axis, lo_wall, hi_wall]} -> id
int m_pressure_layer(lua_State* L) {
  LuaModel& lm = check_model(L, 1);
  const char* fn = "model:pressure_layer";
  check_table(L, 2, fn);
  check_keys(L, 2, fn, {"group", "stress", "arc", "height", "point", "axis", "lo_wall", "hi_wall"});
  Model& m = *lm.model;
  PressureLayer p;
  p.group = m.group_names.mask(req_string(L, 2, "group", fn));
  p.stress = req_finite(L, 2, "stress", fn);
  p.arc = req_finite(L, 2, "arc", fn);
  p.height = req_finite(L, 2, "height", fn);
  p.point = opt_vec3(L, 2, "point", Vec3::Zero());
  p.axis = opt_vec3(L, 2, "axis", Vec3::UnitZ());
  for (auto [key, id] : {std::pair{"lo_wall", &p.lo_wall}, std::pair{"hi_wall", &p.hi_wall}}) {
    if (get_field(L, 2, key)) {
      auto* h = static_cast<WallHandle*>(check_udata(L, -1, kWallT, std::string(fn) + ": " + key));
      *id = handle_wall(L, *h).id;
      lua_pop(L, 1);
    }
  }
  lua_pushinteger(L, m.add_pressure_layer(p));
  return 1;
}

int m_remove_pressure_layer(lua_State* L) {
  LuaModel& lm = check_model(L, 1);
  lm.model->remove_pressure_layer(int(check_integer(L, 2, "model:remove_pressure_layer: id")));
  return 0;
}

const char* kEventNames[4] = {"contact_created", "contact_deleted", "slip_changed", "bond_break"};

void deliver(LuaModel& lm, const std::vector<ContactEvent>& evs) {
  lua_State* S = lm.L;
  for (const ContactEvent& e : evs) {
    const int ref = lm.event_ref[e.kind];
    if (ref == LUA_NOREF) continue;
    lua_rawgeti(S, LUA_REGISTRYINDEX, ref);
    lua_createtable(S, 0, 7);
    lua_pushstring(S, kEventNames[e.kind]);
    lua_setfield(S, -2, "event");
    lua_pushstring(S, e.type == ContactType::BallBall ? "ball-ball" : "ball-facet");
    lua_setfield(S, -2, "type");
    set_integer(S, "ball1", std::int64_t(e.id1));
    if (e.type == ContactType::BallBall) {
      set_integer(S, "ball2", std::int64_t(e.piece2));
    } else {
      set_integer(S, "wall", std::int64_t(key_wall(e.piece2)));
      lua_pushinteger(S, lua_Integer(key_facet(e.piece2)) + 1);
      lua_setfield(S, -2, "facet");
    }
    const auto name = contact_models()[e.model].name;
    lua_pushlstring(S, name.data(), name.size());
    lua_setfield(S, -2, "model");
    set_integer(S, "step", std::int64_t(lm.model->step()));
    if (e.kind == ContactEvent::BondBroken) {
      const Crack& c = lm.model->cracks[e.crack];
      lua_pushstring(S, c.mode == Crack::Tension ? "tension" : "shear");
      lua_setfield(S, -2, "mode");
      set_vec3(S, "pos", c.pos);
      set_number(S, "size", c.size);
      lua_pushinteger(S, lua_Integer(e.crack) + 1);
      lua_setfield(S, -2, "crack");
      if (c.element >= 0) {
        lua_pushinteger(S, c.element + 1);
        lua_setfield(S, -2, "element");
      }
    }
    call_protected(S, 1, 0, kEventNames[e.kind]);
  }
}

// m:on(event, function(ev) ... end), event one of contact_created, contact_deleted,
// slip_changed; m:on(event, nil) removes it.
int m_on(lua_State* L) {
  LuaModel& lm = check_model(L, 1);
  const std::string ev = check_string(L, 2, "model:on: event");
  int k = -1;
  std::vector<std::string> names;
  for (int i = 0; i < 4; ++i) {
    if (ev == kEventNames[i]) k = i;
    names.emplace_back(kEventNames[i]);
  }
  if (k < 0) throw_unknown("event", ev, "model:on", names);
  if (lm.event_ref[k] != LUA_NOREF) luaL_unref(L, LUA_REGISTRYINDEX, lm.event_ref[k]);
  lm.event_ref[k] = LUA_NOREF;
  if (!lua_isnoneornil(L, 3)) {
    check_function(L, 3, "model:on: callback");
    lua_pushvalue(L, 3);
    lm.event_ref[k] = luaL_ref(L, LUA_REGISTRYINDEX);
  }
  bool any = false;
  for (int r : lm.event_ref) any = any || r != LUA_NOREF;
  LuaModel* p = &lm;
  if (any) lm.model->on_contact_events = [p](Model&, const std::vector<ContactEvent>& e) { deliver(*p, e); };
  else lm.model->on_contact_events = nullptr;
  return 0;
}

// m:random() in [0, 1), m:random(a, b) in [a, b): from the model's seeded generator
// (saved in checkpoints), 53 random bits, the same on every platform.
int m_random(lua_State* L) {
  Model& m = M(L);
  const double u = uniform01(m.rng);
  if (lua_gettop(L) == 1) {
    lua_pushnumber(L, u);
    return 1;
  }
  const double a = check_finite(L, 2, "model:random: a"), b = check_finite(L, 3, "model:random: b");
  if (!(b > a)) raise(L, "model:random: needs a < b, got " + format_value(a) + " and " + format_value(b));
  lua_pushnumber(L, a + (b - a) * u);
  return 1;
}

int m_tostring(lua_State* L) {
  const Model& m = M(L);
  lua_pushfstring(L, "model: %d balls, %d walls, %d contacts, step %d, time %s", int(m.balls.size()),
                  int(m.walls.size()), int(m.contact_count()), int(m.step()), format_value(m.time()).c_str());
  return 1;
}

int m_gc(lua_State* L) {
  auto* box = static_cast<ModelBox*>(luaL_testudata(L, 1, kModelT));
  if (!box || !box->lm) return 0;
  for (int r : box->lm->refs) luaL_unref(L, LUA_REGISTRYINDEX, r);
  for (int r : box->lm->event_ref)
    if (r != LUA_NOREF) luaL_unref(L, LUA_REGISTRYINDEX, r);
  delete box->lm;
  box->lm = nullptr;
  return 0;
}

const std::vector<Method> kModelOwnMethods = {
    {"cycle", guarded<m_cycle>, "m:cycle(steps)", "Advances the model by a number of steps."},
    {"solve", guarded<m_solve>,
     "m:solve{[ratio = 1e-5, max_ratio = 1e-5, steps = 1e6, time = inf, check_every = 10, method = \"damping\", fire_dt = 1]} -> {converged, steps, mean_ratio, max_ratio}",
     "Cycles until the mean and maximum unbalanced-force ratios are below the limits (or a cap is hit). method = "
     "\"fire\" relaxes with FIRE (Bitzek et al. 2006) instead of local damping, for static states of frictionless "
     "assemblies (grain-scaling packing reaches its jammed equilibrium in about 0.65 of the steps); it stalls where "
     "friction slips, and local damping is back when the solve returns. fire_dt (1 to 10) lets FIRE's time step "
     "grow, by 1.1 a step after five steps of positive power F.v, up to that multiple of the automatic one (it "
     "halves, not below the automatic step, when the power turns negative; only in the automatic time-step mode, "
     "and never past the kinematic limit). Beyond about 1.77 (1.4 / safety) a step can be unstable, which the "
     "halving catches: genesis.pack uses 2 (a settling pile: 34,830 steps at 1, 19,110 at 2)."},
    {"random", guarded<m_random>, "m:random([a, b]) -> number",
     "A uniform random number in [0, 1) (or [a, b)) from the model's seeded generator."},
    {"update_forces", guarded<m_update_forces>, "m:update_forces()", "Computes contact forces at the current positions without moving."},
    {"memory", guarded<m_memory>, "m:memory() -> {total = bytes, [part] = bytes}",
     "Bytes the model's storage holds, part by part: balls, contacts.<model>.common (pieces, normal, gap, force, "
     "moment), .state (the model's per-contact state), .sets (its shared property sets), .results (timestep "
     "stiffnesses, energy increments, events of the last step, dashpot forces while a model has dashpots), pairs (detection's candidates), pair lists, "
     "rebuild reference, walls, clumps, cracks, histories; and their total (detection's grids live only "
     "during a rebuild and are not counted). What the containers "
     "reserved: the interpreter, libraries and allocator slack are not in it (the process's resident size is)."},
    {"every", guarded<m_every>, "m:every(n, function(m) ... end [, \"after\" | \"before\"]) -> handle",
     "Calls the function every n steps, after (default) or before the force computation."},
    {"remove_callback", guarded<m_remove_callback>, "m:remove_callback(handle)", "Removes a callback added with every."},
    {"pressure_layer", guarded<m_pressure_layer>,
     "m:pressure_layer{group = name, stress = s, arc = a, height = h [, point = {0, 0, 0}, axis = {0, 0, 1}, lo_wall, hi_wall]} -> id",
     "Pushes every ball of the group towards the axis (through point, along axis) with stress * arc * share every "
     "step (its applied force), share the part of its row [x - h/2, x + h/2] along the axis between the pivots of "
     "lo_wall and hi_wall (the platens): the flexible membrane of the confined test, with no Lua call per step."},
    {"remove_pressure_layer", guarded<m_remove_pressure_layer>, "m:remove_pressure_layer(id)",
     "Removes a pressure layer (the balls keep their last applied force)."},
    {"on", guarded<m_on>,
     "m:on(\"contact_created\" | \"contact_deleted\" | \"slip_changed\" | \"bond_break\", function(ev) ... end)",
     "Calls the function for each event, after the step's forces; ev has event, type, ball1, ball2 or wall "
     "and facet, model and step (bond_break also mode, pos, size, crack index and element). nil removes it."},
};

ModelBox& model_box(lua_State* L) { return *static_cast<ModelBox*>(check_udata(L, 1, kModelT, "model")); }

}  // namespace

const std::vector<Method>& model_methods() {
  static const std::vector<Method> all = [] {
    std::vector<Method> v;
    for (const auto* t : {&kModelOwnMethods, &kModelBallMethods, &kModelWallMethods, &kModelContactMethods,
                          &kModelOutputMethods, &kModelMeasureMethods, &kModelClumpMethods})
      v.insert(v.end(), t->begin(), t->end());
    return v;
  }();
  return all;
}

std::vector<std::array<const char*, 4>> model_property_docs() { return property_docs(kModelProps); }

LuaModel& check_model(lua_State* L, int idx) {
  auto* box = static_cast<ModelBox*>(check_udata(L, idx, kModelT, "model"));
  if (!box->lm) raise(L, "model: used after it was closed");
  return *box->lm;
}

void push_owner(lua_State* L, int idx) { lua_getiuservalue(L, idx, 1); }

// Pushes a new model userdata owning `m`.
void push_model(lua_State* L, std::unique_ptr<Model> m) {
  auto* box = static_cast<ModelBox*>(lua_newuserdatauv(L, sizeof(ModelBox), 0));
  box->lm = nullptr;
  luaL_setmetatable(L, kModelT);
  box->lm = new LuaModel;
  box->lm->model = std::move(m);
  box->lm->L = L;
}

namespace {

// talus.model{seed = 0, gravity = {0, 0, 0}, threads, skin, timestep, energy_tracking}
int t_model(lua_State* L) {
  if (lua_isnoneornil(L, 1)) lua_newtable(L), lua_replace(L, 1);
  check_keys(L, 1, "talus.model", {"seed", "gravity", "domain", "threads", "skin", "timestep", "energy_tracking"});
  const std::int64_t seed = opt_integer(L, 1, "seed", 0);
  if (seed < 0) raise(L, "talus.model: seed must be >= 0, got " + std::to_string(seed));
  auto m = std::make_unique<Model>(std::uint64_t(seed));
  m->gravity = opt_vec3(L, 1, "gravity", Vec3::Zero());
  if (get_field(L, 1, "threads")) {
    m->set_threads(int(check_integer(L, -1, "threads")));
    lua_pop(L, 1);
  }
  m->skin = opt_finite(L, 1, "skin", 0);
  if (get_field(L, 1, "timestep")) {
    m->timestep = read_timestep(L, lua_gettop(L), m->timestep);
    lua_pop(L, 1);
  }
  m->energy_tracking = opt_boolean(L, 1, "energy_tracking", false);
  if (get_field(L, 1, "domain")) {
    m->domain = read_domain(L, lua_gettop(L));
    lua_pop(L, 1);
  }
  push_model(L, std::move(m));
  return 1;
}

}  // namespace

const std::vector<Method> kModelModuleFunctions = {
    {"model", guarded<t_model>,
     "talus.model{[seed = 0, gravity = {0, 0, 0}, domain, threads, skin, timestep = \"auto\", energy_tracking = false]} -> model",
     "Creates an empty model."},
};

void open_model(lua_State* L) {
  static const std::vector<Method>& methods = model_methods();
  static const TypeSpec<ModelBox> spec{kModelT, "model", &methods, &kModelProps};
  register_handle_type(L, spec);
  luaL_getmetatable(L, kModelT);
  lua_pushcfunction(L, guarded<m_tostring>);
  lua_setfield(L, -2, "__tostring");
  lua_pushcfunction(L, m_gc);
  lua_setfield(L, -2, "__gc");
  lua_pop(L, 1);
  (void)model_box;
}

}  // namespace talus::lua
