// Clumps from Lua: m:clump{pebbles = {{pos = p, radius = r}, ...}, ...} creates a rigid body
// of pebbles; m:clump_info(k) reads its state.
#include "bindings.hpp"
#include "lua_util.hpp"

namespace talus::lua {

namespace {

int m_clump(lua_State* L) {
  LuaModel& lm = check_model(L, 1);
  const char* fn = "model:clump";
  check_keys(L, 2, fn, {"pebbles", "density", "vel", "spin", "damp", "group", "grid"});
  ClumpSpec s;
  if (!get_field(L, 2, "pebbles")) raise(L, std::string(fn) + ": missing option 'pebbles' (a list of {pos = p, radius = r})");
  const int pi = lua_gettop(L);
  if (lua_type(L, pi) != LUA_TTABLE) type_error(L, "pebbles", "a list of {pos = p, radius = r}", pi);
  for (lua_Integer k = 1; k <= lua_Integer(lua_rawlen(L, pi)); ++k) {
    lua_rawgeti(L, pi, k);
    const int e = lua_gettop(L);
    const std::string what = "pebbles[" + std::to_string(k) + "]";
    check_keys(L, e, what, {"pos", "radius"});
    s.pos.push_back(req_vec3(L, e, "pos", what));
    s.radius.push_back(req_finite(L, e, "radius", what));
    lua_pop(L, 1);
  }
  lua_pop(L, 1);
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

}  // namespace

const std::vector<Method> kModelClumpMethods = {
    {"clump", guarded<m_clump>,
     "m:clump{pebbles = {{pos = p, radius = r}, ...} [, density = 2650, vel, spin, damp = 0, group, grid = 96]} -> index",
     "Creates a clump: a rigid body of overlapping pebbles (balls) with the mass, centre of mass and principal inertia "
     "of their union (grid quadrature, grid^3 cells), moved by Newton's and Euler's equations; pebbles of one clump "
     "do not touch each other and cannot be deleted alone. Clumps are not saved in checkpoints yet."},
    {"clump_info", guarded<m_clump_info>,
     "m:clump_info(index) -> {pos, vel, spin, angular_momentum, mass, inertia, kinetic_energy, pebbles}",
     "The state of a clump (pos: centre of mass; inertia: principal moments; pebbles: ball ids)."},
};

}  // namespace talus::lua
