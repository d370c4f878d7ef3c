// Clumps from Lua: m:clump{pebbles = {{pos = p, radius = r}, ...}, ...} creates a rigid body
// of pebbles; m:clump_info(k) reads its state.
#include <algorithm>

#include "bindings.hpp"
#include "lua_util.hpp"

namespace talus::lua {

namespace {

// The list of {pos = p, radius = r} in option `key` of the table at idx.
void read_pebbles(lua_State* L, int idx, const char* fn, const char* key, std::vector<Vec3>& pos,
                  std::vector<double>& radius) {
  if (!get_field(L, idx, key)) raise(L, std::string(fn) + ": missing option '" + key + "' (a list of {pos = p, radius = r})");
  const int pi = lua_gettop(L);
  if (lua_type(L, pi) != LUA_TTABLE) type_error(L, key, "a list of {pos = p, radius = r}", pi);
  for (lua_Integer k = 1; k <= lua_Integer(lua_rawlen(L, pi)); ++k) {
    lua_rawgeti(L, pi, k);
    const int e = lua_gettop(L);
    const std::string what = std::string(key) + "[" + std::to_string(k) + "]";
    check_keys(L, e, what, {"pos", "radius"});
    pos.push_back(req_vec3(L, e, "pos", what));
    radius.push_back(req_finite(L, e, "radius", what));
    lua_pop(L, 1);
  }
  lua_pop(L, 1);
}

int m_clump(lua_State* L) {
  LuaModel& lm = check_model(L, 1);
  const char* fn = "model:clump";
  check_keys(L, 2, fn, {"pebbles", "density", "vel", "spin", "damp", "group", "grid"});
  ClumpSpec s;
  read_pebbles(L, 2, fn, "pebbles", s.pos, s.radius);
  s.density = opt_finite(L, 2, "density", s.density);
  s.vel = opt_vec3(L, 2, "vel", s.vel);
  s.spin = opt_vec3(L, 2, "spin", s.spin);
  s.damp = opt_finite(L, 2, "damp", s.damp);
  s.grid = int(opt_integer(L, 2, "grid", s.grid));
  if (get_field(L, 2, "group")) {
    s.groups = lm.model->group_names.mask(check_string(L, -1, "group"));
    lua_pop(L, 1);
  }
  lua_pushinteger(L, lua_Integer(lm.model->add_clump(s)) + 1);
  return 1;
}

int m_clump_info(lua_State* L) {
  LuaModel& lm = check_model(L, 1);
  const std::int64_t k = check_integer(L, 2, "model:clump_info: index");
  if (k < 1 || std::size_t(k) > lm.model->clumps.size())
    raise(L, "model:clump_info: no clump " + std::to_string(k) + " (there are " +
                 std::to_string(lm.model->clumps.size()) + ")");
  const Clump& c = lm.model->clumps[std::size_t(k - 1)];
  lua_createtable(L, 0, 8);
  set_vec3(L, "pos", c.pos);
  set_vec3(L, "vel", c.vel);
  set_vec3(L, "spin", c.spin());
  set_vec3(L, "angular_momentum", c.L);
  set_number(L, "mass", c.mass);
  set_vec3(L, "inertia", c.inertia);
  set_number(L, "kinetic_energy", c.kinetic_energy());
  lua_createtable(L, int(c.pebbles.size()), 0);
  for (std::size_t i = 0; i < c.pebbles.size(); ++i) {
    lua_pushinteger(L, lua_Integer(c.pebbles[i]));
    lua_rawseti(L, -2, lua_Integer(i + 1));
  }
  lua_setfield(L, -2, "pebbles");
  return 1;
}

// m:replace_by_clumps{template = {{pos, radius}, ...} [, range, grid = 96]} -> n
int m_replace_by_clumps(lua_State* L) {
  LuaModel& lm = check_model(L, 1);
  const char* fn = "model:replace_by_clumps";
  check_keys(L, 2, fn, {"template", "range", "grid"});
  std::vector<Vec3> pos;
  std::vector<double> radius;
  read_pebbles(L, 2, fn, "template", pos, radius);
  const int grid = int(opt_integer(L, 2, "grid", 96));
  std::shared_ptr<const Range> r;
  if (get_field(L, 2, "range")) r = opt_range(L, -1, 1);
  const Model& m = *lm.model;
  std::vector<BallId> ids;
  for (auto s : range_slots(L, m, r.get(), 1))
    if (m.balls.clump[s] < 0 && !(m.balls.flags[s] & kGhost)) ids.push_back(m.balls.id[s]);
  std::sort(ids.begin(), ids.end());  // the orientations are drawn in id order
  lm.model->replace_by_clumps(make_clump_template(pos, radius, grid), ids);
  lua_pushinteger(L, lua_Integer(ids.size()));
  return 1;
}

}  // namespace

const std::vector<Method> kModelClumpMethods = {
    {"clump", guarded<m_clump>,
     "m:clump{pebbles = {{pos = p, radius = r}, ...} [, density = 2650, vel, spin, damp = 0, group, grid = 96]} -> index",
     "Creates a clump: a rigid body of overlapping pebbles (balls) with the mass, centre of mass and principal inertia "
     "of their union (grid quadrature, grid^3 cells), moved by Newton's and Euler's equations; pebbles of one clump "
     "do not touch each other and cannot be deleted alone. Clumps are saved in checkpoints."},
    {"replace_by_clumps", guarded<m_replace_by_clumps>,
     "m:replace_by_clumps{template = {{pos = p, radius = r}, ...} [, range, grid = 96]} -> n",
     "Replaces every ball in the range (default: all that are not pebbles) by a clump of the template's shape, "
     "scaled to the ball's volume, centred on it (centre of mass), turned to a uniformly random orientation from "
     "the model's generator (balls in id order), with the ball's density, velocity, spin, damping and groups. "
     "One quadrature of the template (grid^3 cells) serves every clump. Returns the number replaced."},
    {"clump_info", guarded<m_clump_info>,
     "m:clump_info(index) -> {pos, vel, spin, angular_momentum, mass, inertia, kinetic_energy, pebbles}",
     "The state of a clump (pos: centre of mass; inertia: principal moments; pebbles: ball ids)."},
};

}  // namespace talus::lua
