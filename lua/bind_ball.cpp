// Balls from Lua: one-at-a-time handles (m:ball{...}, m:find_ball(id), b.radius = ...)
// and bulk commands over ranges that move whole arrays across the bridge in one call
// (m:create_balls, m:get, m:set, m:fix, m:group, m:delete_balls).
#include "bindings.hpp"
#include "handle_type.hpp"
#include "lua_util.hpp"

namespace talus::lua {

namespace {

BallHandle& self(lua_State* L) { return *static_cast<BallHandle*>(check_udata(L, 1, kBallT, "ball")); }
Model& model_of(const BallHandle& h) { return *h.lm->model; }

// "vx vy", "vel", "spin", "all" -> fixity bits.
std::uint8_t parse_fix(lua_State* L, const std::string& spec, const char* fn) {
  static const std::vector<std::pair<std::string, std::uint8_t>> words = {
      {"vx", kFixVx}, {"vy", kFixVy}, {"vz", kFixVz}, {"wx", kFixWx}, {"wy", kFixWy},
      {"wz", kFixWz}, {"vel", kFixVel}, {"spin", kFixSpin}, {"all", kFixAll}};
  std::uint8_t bits = 0;
  std::size_t i = 0;
  bool any = false;
  while (i < spec.size()) {
    while (i < spec.size() && (spec[i] == ' ' || spec[i] == ',')) ++i;
    std::size_t j = i;
    while (j < spec.size() && spec[j] != ' ' && spec[j] != ',') ++j;
    if (j == i) break;
    const std::string w = spec.substr(i, j - i);
    bool found = false;
    for (const auto& [name, b] : words)
      if (name == w) bits |= b, found = true;
    if (!found) {
      std::vector<std::string> names;
      for (const auto& p : words) names.push_back(p.first);
      std::string msg;
      try {
        throw_unknown("fixity component", w, fn, names);
      } catch (const Error& e) {
        msg = e.what();
      }
      raise(L, msg);
    }
    any = true;
    i = j;
  }
  if (!any) raise(L, std::string(fn) + ": empty fixity (use vx, vy, vz, wx, wy, wz, vel, spin or all)");
  return bits;
}

std::string fix_string(std::uint8_t f) {
  static const char* names[6] = {"vx", "vy", "vz", "wx", "wy", "wz"};
  std::string s;
  for (int k = 0; k < 6; ++k)
    if (f & (1 << k)) {
      if (!s.empty()) s += ' ';
      s += names[k];
    }
  return s;
}

void push_groups(lua_State* L, const Model& m, GroupMask g) {
  const auto names = m.group_names.names_in(g);
  lua_createtable(L, int(names.size()), 0);
  for (std::size_t k = 0; k < names.size(); ++k) {
    lua_pushstring(L, names[k].c_str());
    lua_rawseti(L, -2, lua_Integer(k + 1));
  }
}

// A group argument: a name or a list of names.
GroupMask check_groups(lua_State* L, int idx, Model& m, const char* what) {
  idx = lua_absindex(L, idx);
  if (lua_type(L, idx) == LUA_TSTRING) return m.group_names.mask(lua_tostring(L, idx));
  if (lua_type(L, idx) != LUA_TTABLE) type_error(L, what, "a group name or a list of names", idx);
  GroupMask g = 0;
  for (lua_Integer k = 1; k <= lua_Integer(lua_rawlen(L, idx)); ++k) {
    lua_rawgeti(L, idx, k);
    g |= m.group_names.mask(check_string(L, -1, what));
    lua_pop(L, 1);
  }
  return g;
}

#define BALL_VEC(NAME, FIELD, UNIT, DOC)                                                   \
  Property<BallHandle> {                                                                   \
    NAME, UNIT, DOC,                                                                       \
        [](lua_State* L, BallHandle& h) { push_vec3(L, model_of(h).balls.FIELD[ball_slot(L, h)]); }, \
        [](lua_State* L, BallHandle& h, int i) {                                           \
          const std::uint32_t s = ball_slot(L, h);                                         \
          model_of(h).balls.FIELD[s] = check_vec3(L, i, NAME);                             \
          model_of(h).geometry_changed();                                                  \
        }                                                                                  \
  }
#define BALL_VEC_RO(NAME, FIELD, UNIT, DOC)                                                \
  Property<BallHandle> {                                                                   \
    NAME, UNIT, DOC,                                                                       \
        [](lua_State* L, BallHandle& h) { push_vec3(L, model_of(h).balls.FIELD[ball_slot(L, h)]); }, \
        nullptr                                                                            \
  }
// Applied loads: read as zero while no ball has one; the first write makes the columns.
#define BALL_APPLIED(NAME, FIELD, UNIT, DOC)                                               \
  Property<BallHandle> {                                                                   \
    NAME, UNIT, DOC,                                                                       \
        [](lua_State* L, BallHandle& h) { push_vec3(L, model_of(h).balls.FIELD##_at(ball_slot(L, h))); }, \
        [](lua_State* L, BallHandle& h, int i) {                                           \
          const std::uint32_t s = ball_slot(L, h);                                         \
          const Vec3 v = check_vec3(L, i, NAME);                                           \
          model_of(h).balls.use_applied();                                                 \
          model_of(h).balls.FIELD[s] = v;                                                  \
          model_of(h).geometry_changed();                                                  \
        }                                                                                  \
  }

const std::vector<Property<BallHandle>> kBallProps = {
    {"id", "-", "Stable id (survives deletion of other balls and storage reordering).",
     [](lua_State* L, BallHandle& h) { ball_slot(L, h), lua_pushinteger(L, lua_Integer(h.id)); }, nullptr},
    BALL_VEC("pos", pos, "m", "Centre position."),
    BALL_VEC("vel", vel, "m/s", "Translational velocity."),
    BALL_VEC("spin", spin, "rad/s", "Angular velocity."),
    {"radius", "m", "Radius (> 0); mass and inertia follow.",
     [](lua_State* L, BallHandle& h) { lua_pushnumber(L, model_of(h).balls.radius[ball_slot(L, h)]); },
     [](lua_State* L, BallHandle& h, int i) {
       const std::uint32_t s = ball_slot(L, h);
       model_of(h).balls.set_radius(s, check_number(L, i, "radius"));
       model_of(h).geometry_changed();
     }},
    {"density", "kg/m^3", "Density (> 0); mass and inertia follow.",
     [](lua_State* L, BallHandle& h) { lua_pushnumber(L, model_of(h).balls.density[ball_slot(L, h)]); },
     [](lua_State* L, BallHandle& h, int i) {
       model_of(h).balls.set_density(ball_slot(L, h), check_number(L, i, "density"));
       model_of(h).masses_changed();
     }},
    {"mass", "kg", "Mass, from radius and density.",
     [](lua_State* L, BallHandle& h) { lua_pushnumber(L, model_of(h).balls.mass(ball_slot(L, h))); }, nullptr},
    {"inertia", "kg m^2", "Moment of inertia of the sphere, 2/5 m R^2.",
     [](lua_State* L, BallHandle& h) { lua_pushnumber(L, model_of(h).balls.inertia(ball_slot(L, h))); }, nullptr},
    {"damp", "-", "Local damping coefficient (0 to 1; PFC's local damping).",
     [](lua_State* L, BallHandle& h) { lua_pushnumber(L, model_of(h).balls.damp[ball_slot(L, h)]); },
     [](lua_State* L, BallHandle& h, int i) {
       model_of(h).balls.set_damp(ball_slot(L, h), check_number(L, i, "damp"));
     }},
    BALL_VEC_RO("force", force, "N", "Sum of contact forces on the ball, last step."),
    BALL_VEC_RO("moment", moment, "N m", "Sum of contact moments on the ball, last step."),
    BALL_APPLIED("applied_force", applied_force, "N", "Force applied by the user, every step."),
    BALL_APPLIED("applied_moment", applied_moment, "N m", "Moment applied by the user, every step."),
    BALL_VEC_RO("disp", disp, "m", "Displacement since creation."),
    // Not "fix": that name is the method ball:fix(...), which a property would never reach.
    {"fixed", "-", "Fixed velocity and spin components, e.g. \"vx vy vz\" (\"\" when free).",
     [](lua_State* L, BallHandle& h) {
       lua_pushstring(L, fix_string(model_of(h).balls.fix[ball_slot(L, h)]).c_str());
     },
     [](lua_State* L, BallHandle& h, int i) {
       const std::uint32_t s = ball_slot(L, h);
       const std::string spec = check_string(L, i, "fixed");
       model_of(h).balls.fix[s] = spec.empty() ? 0 : parse_fix(L, spec, "ball.fixed");
     }},
    {"groups", "-", "Names of the groups the ball belongs to.",
     [](lua_State* L, BallHandle& h) {
       push_groups(L, model_of(h), model_of(h).balls.groups[ball_slot(L, h)]);
     },
     nullptr},
    {"contact_count", "-", "Number of contacts of the ball.",
     [](lua_State* L, BallHandle& h) {
       ball_slot(L, h);
       lua_pushinteger(L, lua_Integer(model_of(h).contacts_of_ball(h.id).size()));
     },
     nullptr},
};

int b_group(lua_State* L) {
  BallHandle& h = self(L);
  const std::string g = check_string(L, 2, "ball:group: name");
  const bool member = lua_isnoneornil(L, 3) ? true : check_boolean(L, 3, "ball:group: member");
  ball_slot(L, h);
  model_of(h).set_ball_group(h.id, g, member);
  return 0;
}

int b_in_group(lua_State* L) {
  BallHandle& h = self(L);
  const std::string g = check_string(L, 2, "ball:in_group: name");
  const std::uint32_t s = ball_slot(L, h);
  const auto bit = model_of(h).group_names.find(g);
  lua_pushboolean(L, bit && (model_of(h).balls.groups[s] >> *bit) & 1);
  return 1;
}

int b_attr(lua_State* L) {
  BallHandle& h = self(L);
  const std::string name = check_string(L, 2, "ball:attr: name");
  const std::uint32_t s = ball_slot(L, h);
  Balls& B = model_of(h).balls;
  if (lua_gettop(L) >= 3) {
    B.attribute(name)[s] = check_finite(L, 3, "ball:attr: value");
    return 0;
  }
  const auto* col = B.find_attribute(name);
  if (!col) {
    std::vector<std::string> names;
    for (const auto& [k, v] : B.attributes()) names.push_back(k);
    std::string msg;
    try {
      throw_unknown("ball attribute", name, "", names);
    } catch (const Error& e) {
      msg = e.what();
    }
    raise(L, msg + " (set it first with ball:attr(name, value))");
  }
  lua_pushnumber(L, (*col)[s]);
  return 1;
}

int b_fix(lua_State* L) {
  BallHandle& h = self(L);
  const std::uint8_t bits = parse_fix(L, check_string(L, 2, "ball:fix"), "ball:fix");
  model_of(h).balls.fix[ball_slot(L, h)] |= bits;
  return 0;
}

int b_free(lua_State* L) {
  BallHandle& h = self(L);
  const std::uint8_t bits =
      lua_isnoneornil(L, 2) ? std::uint8_t(kFixAll) : parse_fix(L, check_string(L, 2, "ball:free"), "ball:free");
  model_of(h).balls.fix[ball_slot(L, h)] &= std::uint8_t(~bits);
  return 0;
}

int b_delete(lua_State* L) {
  BallHandle& h = self(L);
  ball_slot(L, h);
  model_of(h).delete_ball(h.id);
  return 0;
}

int b_exists(lua_State* L) {
  BallHandle& h = self(L);
  lua_pushboolean(L, model_of(h).balls.exists(h.id));
  return 1;
}

int b_contacts(lua_State* L) {
  BallHandle& h = self(L);
  ball_slot(L, h);
  const auto refs = model_of(h).contacts_of_ball(h.id);
  push_owner(L, 1);
  const int mi = lua_gettop(L);
  lua_createtable(L, int(refs.size()), 0);
  for (std::size_t k = 0; k < refs.size(); ++k) {
    push_contact(L, mi, refs[k].model, refs[k].index);
    lua_rawseti(L, -2, lua_Integer(k + 1));
  }
  return 1;
}

int b_tostring(lua_State* L) {
  BallHandle& h = self(L);
  if (!model_of(h).balls.exists(h.id)) {
    lua_pushfstring(L, "ball %d (deleted)", int(h.id));
    return 1;
  }
  const std::uint32_t s = ball_slot(L, h);
  const Balls& B = model_of(h).balls;
  lua_pushfstring(L, "ball %d  pos {%s}  radius %s", int(h.id),
                  (format_value(B.pos[s][0]) + ", " + format_value(B.pos[s][1]) + ", " +
                   format_value(B.pos[s][2])).c_str(),
                  format_value(B.radius[s]).c_str());
  return 1;
}

int b_eq(lua_State* L) {
  auto* a = static_cast<BallHandle*>(luaL_testudata(L, 1, kBallT));
  auto* b = static_cast<BallHandle*>(luaL_testudata(L, 2, kBallT));
  lua_pushboolean(L, a && b && a->lm == b->lm && a->id == b->id);
  return 1;
}

// ---------------------------------------------------------------- model methods

BallSpec read_spec(lua_State* L, int t, Model& m, const char* fn) {
  BallSpec sp;
  sp.pos = req_vec3(L, t, "pos", fn);
  sp.radius = req_finite(L, t, "radius", fn);
  sp.density = opt_finite(L, t, "density", sp.density);
  sp.vel = opt_vec3(L, t, "vel", sp.vel);
  sp.spin = opt_vec3(L, t, "spin", sp.spin);
  sp.damp = opt_finite(L, t, "damp", sp.damp);
  if (get_field(L, t, "group")) {
    sp.groups = check_groups(L, -1, m, "group");
    lua_pop(L, 1);
  }
  return sp;
}

int m_ball(lua_State* L) {
  LuaModel& lm = check_model(L, 1);
  check_keys(L, 2, "model:ball", {"pos", "radius", "density", "vel", "spin", "damp", "group", "fix"});
  const BallSpec sp = read_spec(L, 2, *lm.model, "model:ball");
  std::uint8_t fix = 0;
  if (get_field(L, 2, "fix")) fix = parse_fix(L, check_string(L, -1, "fix"), "model:ball");
  const BallId id = lm.model->add_ball(sp);
  lm.model->balls.fix[lm.model->balls.slot(id)] = fix;
  push_ball(L, 1, id);
  return 1;
}

// Bulk creation: pos is a flat array {x1, y1, z1, x2, ...}; radius and density are a
// number or an array with one value per ball.
int m_create_balls(lua_State* L) {
  LuaModel& lm = check_model(L, 1);
  const char* fn = "model:create_balls";
  check_keys(L, 2, fn, {"pos", "radius", "density", "damp", "group"});
  if (!get_field(L, 2, "pos")) raise(L, std::string(fn) + ": missing option 'pos' (a flat array x1, y1, z1, ...)");
  const std::vector<double> pos = check_numbers(L, -1, "pos");
  lua_pop(L, 1);
  if (pos.size() % 3 != 0)
    raise(L, std::string(fn) + ": 'pos' has " + std::to_string(pos.size()) +
                 " numbers, not a multiple of 3");
  const std::size_t n = pos.size() / 3;
  auto per_ball = [&](const char* key, double def, bool required) {
    std::vector<double> v;
    if (!get_field(L, 2, key)) {
      if (required) raise(L, std::string(fn) + ": missing option '" + key + "'");
      return std::vector<double>(n, def);
    }
    if (lua_type(L, -1) == LUA_TNUMBER) {
      v.assign(n, check_finite(L, -1, key));
    } else {
      v = check_numbers(L, -1, key);
      if (v.size() != n)
        raise(L, std::string(fn) + ": '" + key + "' has " + std::to_string(v.size()) +
                     " values for " + std::to_string(n) + " balls");
    }
    lua_pop(L, 1);
    return v;
  };
  const auto radius = per_ball("radius", 0, true);
  const auto density = per_ball("density", BallSpec{}.density, false);
  const auto damp = per_ball("damp", 0, false);
  GroupMask g = 0;
  if (get_field(L, 2, "group")) {
    g = check_groups(L, -1, *lm.model, "group");
    lua_pop(L, 1);
  }
  // Validate everything first, so that a bad ball creates none.
  for (std::size_t i = 0; i < n; ++i) {
    const std::string obj = "model:create_balls: ball " + std::to_string(i + 1);
    require_positive(obj, "radius", radius[i]);
    require_positive(obj, "density", density[i]);
    require_range(obj, "damp", damp[i], 0, 1);
  }
  lua_createtable(L, int(n), 0);
  for (std::size_t i = 0; i < n; ++i) {
    BallSpec sp;
    sp.pos = Vec3(pos[3 * i], pos[3 * i + 1], pos[3 * i + 2]);
    sp.radius = radius[i];
    sp.density = density[i];
    sp.damp = damp[i];
    sp.groups = g;
    lua_pushinteger(L, lua_Integer(lm.model->add_ball(sp)));
    lua_rawseti(L, -2, lua_Integer(i + 1));
  }
  return 1;
}

int m_find_ball(lua_State* L) {
  LuaModel& lm = check_model(L, 1);
  const std::int64_t id = check_integer(L, 2, "model:find_ball: id");
  if (id <= 0 || !lm.model->balls.exists(BallId(id))) {
    lua_pushnil(L);
    return 1;
  }
  push_ball(L, 1, BallId(id));
  return 1;
}

int balls_iter(lua_State* L) {
  // upvalues: model, id array, position
  const lua_Integer k = lua_tointeger(L, lua_upvalueindex(3)) + 1;
  lua_pushinteger(L, k);
  lua_replace(L, lua_upvalueindex(3));
  if (lua_rawgeti(L, lua_upvalueindex(2), k) == LUA_TNIL) return 1;
  const BallId id = BallId(lua_tointeger(L, -1));
  lua_pop(L, 1);
  push_ball(L, lua_upvalueindex(1), id);
  return 1;
}

void push_ids(lua_State* L, const Model& m, const std::vector<std::uint32_t>& slots) {
  lua_createtable(L, int(slots.size()), 0);
  for (std::size_t k = 0; k < slots.size(); ++k) {
    lua_pushinteger(L, lua_Integer(m.balls.id[slots[k]]));
    lua_rawseti(L, -2, lua_Integer(k + 1));
  }
}

// for b in m:balls(range) do ... end  (the set is fixed when the loop starts)
int m_balls(lua_State* L) {
  LuaModel& lm = check_model(L, 1);
  auto r = opt_range(L, 2, 1);
  const auto slots = range_slots(L, *lm.model, r.get(), 1);
  lua_pushvalue(L, 1);
  push_ids(L, *lm.model, slots);
  lua_pushinteger(L, 0);
  lua_pushcclosure(L, guarded<balls_iter>, 3);
  return 1;
}

int m_ids(lua_State* L) {
  LuaModel& lm = check_model(L, 1);
  auto r = opt_range(L, 2, 1);
  push_ids(L, *lm.model, range_slots(L, *lm.model, r.get(), 1));
  return 1;
}

int m_count(lua_State* L) {
  LuaModel& lm = check_model(L, 1);
  auto r = opt_range(L, 2, 1);
  lua_pushinteger(L, lua_Integer(r ? range_slots(L, *lm.model, r.get(), 1).size() : lm.model->balls.size()));
  return 1;
}

// The quantities m:get and m:set move in bulk.
struct Column {
  const char* name;
  std::vector<Vec3> Balls::*vec = nullptr;
  std::vector<double> Balls::*num = nullptr;
  double (Balls::*computed)(std::size_t) const = nullptr;  // read-only, from the rest
  bool writable;
  bool geometry;  // writing changes geometry (forces and detection must be redone)
};
const std::vector<Column> kColumns = {
    {"pos", &Balls::pos, nullptr, nullptr, true, true},
    {"vel", &Balls::vel, nullptr, nullptr, true, true},
    {"spin", &Balls::spin, nullptr, nullptr, true, true},
    {"force", &Balls::force, nullptr, nullptr, false, false},
    {"moment", &Balls::moment, nullptr, nullptr, false, false},
    {"applied_force", &Balls::applied_force, nullptr, nullptr, true, false},
    {"applied_moment", &Balls::applied_moment, nullptr, nullptr, true, false},
    {"disp", &Balls::disp, nullptr, nullptr, false, false},
    {"radius", nullptr, &Balls::radius, nullptr, true, true},
    {"density", nullptr, &Balls::density, nullptr, true, false},
    {"mass", nullptr, nullptr, &Balls::mass, false, false},
    {"inertia", nullptr, nullptr, &Balls::inertia, false, false},
    {"damp", nullptr, &Balls::damp, nullptr, true, false},
};

const Column& find_column(lua_State* L, const std::string& q, const char* fn) {
  std::vector<std::string> names;
  for (const auto& c : kColumns) {
    if (q == c.name) return c;
    names.emplace_back(c.name);
  }
  names.emplace_back("id");
  std::string msg;
  try {
    throw_unknown("ball quantity", q, fn, names);
  } catch (const Error& e) {
    msg = e.what();
  }
  raise(L, msg + " (or a ball attribute set with attr)");
}

// m:get(quantity, range) -> a flat array: 3 numbers per ball for vectors, 1 for scalars,
// in ascending storage order, matching m:ids(range).
int m_get(lua_State* L) {
  LuaModel& lm = check_model(L, 1);
  const std::string q = check_string(L, 2, "model:get: quantity");
  auto r = opt_range(L, 3, 1);
  const Balls& B = lm.model->balls;
  const auto slots = range_slots(L, *lm.model, r.get(), 1);
  if (q == "id") {
    push_ids(L, *lm.model, slots);
    return 1;
  }
  // a user attribute, as "attr.name" (the spelling m:set takes) or plain "name"
  const std::string an = q.rfind("attr.", 0) == 0 ? q.substr(5) : q;
  if (const auto* col = B.find_attribute(an)) {
    lua_createtable(L, int(slots.size()), 0);
    for (std::size_t k = 0; k < slots.size(); ++k) {
      lua_pushnumber(L, (*col)[slots[k]]);
      lua_rawseti(L, -2, lua_Integer(k + 1));
    }
    return 1;
  }
  const Column& c = find_column(L, q, "model:get");
  if (c.vec) {
    const auto& v = B.*c.vec;
    lua_createtable(L, int(3 * slots.size()), 0);
    for (std::size_t k = 0; k < slots.size(); ++k)
      for (int d = 0; d < 3; ++d) {
        lua_pushnumber(L, v.empty() ? 0.0 : v[slots[k]][d]);  // (empty: no applied loads yet)
        lua_rawseti(L, -2, lua_Integer(3 * k + d + 1));
      }
  } else {
    lua_createtable(L, int(slots.size()), 0);
    for (std::size_t k = 0; k < slots.size(); ++k) {
      lua_pushnumber(L, c.computed ? (B.*c.computed)(slots[k]) : (B.*c.num)[slots[k]]);
      lua_rawseti(L, -2, lua_Integer(k + 1));
    }
  }
  return 1;
}

// m:set(quantity, value, range): value is one number or vector for all, or a flat array
// with one entry (3 numbers for vectors) per ball of the range.
int m_set(lua_State* L) {
  LuaModel& lm = check_model(L, 1);
  const std::string q = check_string(L, 2, "model:set: quantity");
  auto r = opt_range(L, 4, 1);
  Balls& B = lm.model->balls;
  const auto slots = range_slots(L, *lm.model, r.get(), 1);
  const Column* c = nullptr;
  for (const auto& k : kColumns)
    if (q == k.name) c = &k;
  std::vector<double>* attr = nullptr;
  if (!c) {
    if (q.rfind("attr.", 0) == 0) attr = &B.attribute(q.substr(5));
    else find_column(L, q, "model:set");
  } else if (!c->writable) {
    raise(L, "model:set: ball quantity '" + q + "' is read-only");
  }
  const bool vec = c && c->vec;
  std::vector<double> vals;
  if (vec && is_vec3(L, 3)) {
    const Vec3 v = check_vec3(L, 3, q);
    for (std::size_t k = 0; k < slots.size(); ++k) vals.insert(vals.end(), {v[0], v[1], v[2]});
  } else if (lua_type(L, 3) == LUA_TNUMBER) {
    if (vec) raise(L, "model:set: '" + q + "' takes a vector {x, y, z} or a flat array");
    vals.assign(slots.size(), check_finite(L, 3, q));
  } else {
    vals = check_numbers(L, 3, q);
    const std::size_t want = slots.size() * (vec ? 3 : 1);
    if (vals.size() != want)
      raise(L, "model:set: '" + q + "' has " + std::to_string(vals.size()) + " numbers for " +
                   std::to_string(slots.size()) + " balls (expected " + std::to_string(want) + ")");
  }
  if (vec && (c->vec == &Balls::applied_force || c->vec == &Balls::applied_moment)) B.use_applied();
  for (std::size_t k = 0; k < slots.size(); ++k) {
    const std::uint32_t s = slots[k];
    if (attr) (*attr)[s] = vals[k];
    else if (vec) (B.*c->vec)[s] = Vec3(vals[3 * k], vals[3 * k + 1], vals[3 * k + 2]);
    else if (q == "radius") B.set_radius(s, vals[k]);
    else if (q == "density") B.set_density(s, vals[k]);
    else if (q == "damp") B.set_damp(s, vals[k]);
  }
  if (c && c->geometry) lm.model->geometry_changed();
  if (q == "density") lm.model->masses_changed();
  lua_pushinteger(L, lua_Integer(slots.size()));
  return 1;
}

int m_fix(lua_State* L) {
  LuaModel& lm = check_model(L, 1);
  const std::uint8_t bits = parse_fix(L, check_string(L, 2, "model:fix"), "model:fix");
  auto r = opt_range(L, 3, 1);
  const auto slots = range_slots(L, *lm.model, r.get(), 1);
  for (auto s : slots) lm.model->balls.fix[s] |= bits;
  lua_pushinteger(L, lua_Integer(slots.size()));
  return 1;
}

int m_free(lua_State* L) {
  LuaModel& lm = check_model(L, 1);
  const std::uint8_t bits = parse_fix(L, check_string(L, 2, "model:free"), "model:free");
  auto r = opt_range(L, 3, 1);
  const auto slots = range_slots(L, *lm.model, r.get(), 1);
  for (auto s : slots) lm.model->balls.fix[s] &= std::uint8_t(~bits);
  lua_pushinteger(L, lua_Integer(slots.size()));
  return 1;
}

int m_group(lua_State* L) {
  LuaModel& lm = check_model(L, 1);
  const std::string g = check_string(L, 2, "model:group: name");
  if (g.empty()) raise(L, "model:group: empty group name");
  // read before the range: compiling it may push values above the arguments
  const bool member = lua_isnoneornil(L, 4) ? true : check_boolean(L, 4, "model:group: member");
  auto r = opt_range(L, 3, 1);
  const auto slots = range_slots(L, *lm.model, r.get(), 1);
  const GroupMask mk = lm.model->group_names.mask(g);
  for (auto s : slots) {
    auto& gs = lm.model->balls.groups[s];
    gs = member ? (gs | mk) : (gs & ~mk);
  }
  lm.model->groups_changed();
  lua_pushinteger(L, lua_Integer(slots.size()));
  return 1;
}

int m_delete_balls(lua_State* L) {
  LuaModel& lm = check_model(L, 1);
  if (lua_isnoneornil(L, 2)) raise(L, "model:delete_balls: give a range (to delete every ball: m:delete_balls(-talus.range.group(\"none\")), the complement of an empty group)");
  auto r = opt_range(L, 2, 1);
  const auto slots = range_slots(L, *lm.model, r.get(), 1);
  std::vector<BallId> ids;
  for (auto s : slots) ids.push_back(lm.model->balls.id[s]);
  lm.model->delete_balls(ids);
  lua_pushinteger(L, lua_Integer(ids.size()));
  return 1;
}

}  // namespace

const std::vector<Method> kBallMethods = {
    {"group", guarded<b_group>, "ball:group(name [, member = true])",
     "Adds the ball to a group (or removes it with member = false)."},
    {"in_group", guarded<b_in_group>, "ball:in_group(name) -> boolean", "Whether the ball is in the group."},
    {"attr", guarded<b_attr>, "ball:attr(name [, value])",
     "Reads or sets a named user attribute (a number per ball, 0 until set)."},
    {"fix", guarded<b_fix>, "ball:fix(\"vx vy vz wx wy wz | vel | spin | all\")",
     "Fixes velocity or spin components (they keep their current value)."},
    {"free", guarded<b_free>, "ball:free([components])", "Frees components (all when omitted)."},
    {"delete", guarded<b_delete>, "ball:delete()", "Deletes the ball and its contacts."},
    {"exists", guarded<b_exists>, "ball:exists() -> boolean", "False once the ball was deleted."},
    {"contacts", guarded<b_contacts>, "ball:contacts() -> {contact, ...}", "The ball's contacts."},
};

const std::vector<Method> kModelBallMethods = {
    {"ball", guarded<m_ball>,
     "m:ball{pos = {x, y, z}, radius = r [, density = 2650, vel, spin, damp = 0, group, fix]} -> ball",
     "Creates one ball."},
    {"create_balls", guarded<m_create_balls>,
     "m:create_balls{pos = {x1, y1, z1, x2, ...}, radius = r or {r1, ...} [, density, damp, group]} -> {id, ...}",
     "Creates many balls from flat arrays in one call; nothing is created if any value is bad."},
    {"find_ball", guarded<m_find_ball>, "m:find_ball(id) -> ball or nil", "The ball with this id."},
    {"balls", guarded<m_balls>, "for b in m:balls([range]) do ... end", "Iterates over balls (in a range)."},
    {"ids", guarded<m_ids>, "m:ids([range]) -> {id, ...}", "Ids of the balls (in a range), in storage order."},
    {"count", guarded<m_count>, "m:count([range]) -> n", "Number of balls (in a range)."},
    {"get", guarded<m_get>, "m:get(quantity [, range]) -> flat array",
     "Bulk query: pos, vel, spin, force, moment, applied_force, applied_moment, disp (3 numbers per "
     "ball), radius, density, mass, inertia, damp, id or attr.<name> (1 per ball), ordered as m:ids."},
    {"set", guarded<m_set>, "m:set(quantity, value or flat array [, range]) -> n",
     "Bulk assignment of pos, vel, spin, applied_force, applied_moment, radius, density, damp or "
     "attr.<name>; one value for all or one per ball."},
    {"fix", guarded<m_fix>, "m:fix(components [, range]) -> n", "Fixes components of the balls in a range."},
    {"free", guarded<m_free>, "m:free(components [, range]) -> n", "Frees components of the balls in a range."},
    {"group", guarded<m_group>, "m:group(name [, range [, member = true]]) -> n",
     "Puts the balls of a range into a group (or takes them out)."},
    {"delete_balls", guarded<m_delete_balls>, "m:delete_balls(range) -> n", "Deletes the balls in a range."},
};

std::vector<std::array<const char*, 4>> ball_property_docs() { return property_docs(kBallProps); }

std::uint32_t ball_slot(lua_State* L, const BallHandle& h) {
  const auto s = h.lm->model->balls.find(h.id);
  if (!s) raise(L, "ball " + std::to_string(h.id) + " was deleted");
  return *s;
}

void push_ball(lua_State* L, int model_idx, BallId id) {
  model_idx = lua_absindex(L, model_idx);
  auto* h = new_handle<BallHandle>(L, kBallT, model_idx);
  h->lm = &check_model(L, model_idx);
  h->id = id;
}

void open_balls(lua_State* L) {
  static const TypeSpec<BallHandle> spec{kBallT, "ball", &kBallMethods, &kBallProps};
  register_handle_type(L, spec);
  luaL_getmetatable(L, kBallT);
  lua_pushcfunction(L, guarded<b_tostring>);
  lua_setfield(L, -2, "__tostring");
  lua_pushcfunction(L, b_eq);
  lua_setfield(L, -2, "__eq");
  lua_pop(L, 1);
}

}  // namespace talus::lua
