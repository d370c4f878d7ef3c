// Measurement regions from Lua: m:measure{sphere = {...} | box = {...} | cylinder = {...}}
// returns stress, strain rate, porosity and coordination number of what is inside.
#include <cmath>

#include "bindings.hpp"
#include "lua_util.hpp"
#include "measure/measurement.hpp"

namespace talus::lua {

namespace {

void push_matrix(lua_State* L, const Eigen::Matrix3d& a) {
  lua_createtable(L, 3, 0);
  for (int i = 0; i < 3; ++i) {
    lua_createtable(L, 3, 0);
    for (int j = 0; j < 3; ++j) {
      lua_pushnumber(L, a(i, j));
      lua_rawseti(L, -2, j + 1);
    }
    lua_rawseti(L, -2, i + 1);
  }
}

Region read_region(lua_State* L, int t, const char* fn) {
  check_keys(L, t, fn, {"sphere", "box", "cylinder"});
  int found = 0;
  Region r;
  if (get_field(L, t, "sphere")) {
    const int s = lua_gettop(L);
    check_keys(L, s, "sphere", {"center", "radius"});
    r = Region::sphere(req_vec3(L, s, "center", "sphere"), req_finite(L, s, "radius", "sphere"));
    lua_pop(L, 1);
    ++found;
  }
  if (get_field(L, t, "box")) {
    const int s = lua_gettop(L);
    check_keys(L, s, "box", {"lo", "hi"});
    r = Region::box(req_vec3(L, s, "lo", "box"), req_vec3(L, s, "hi", "box"));
    lua_pop(L, 1);
    ++found;
  }
  if (get_field(L, t, "cylinder")) {
    const int s = lua_gettop(L);
    check_keys(L, s, "cylinder", {"base", "top", "radius"});
    r = Region::cylinder(req_vec3(L, s, "base", "cylinder"), req_vec3(L, s, "top", "cylinder"),
                         req_finite(L, s, "radius", "cylinder"));
    lua_pop(L, 1);
    ++found;
  }
  if (found != 1) raise(L, std::string(fn) + ": give exactly one of sphere, box or cylinder");
  return r;
}

int m_measure(lua_State* L) {
  LuaModel& lm = check_model(L, 1);
  const Region r = read_region(L, 2, "model:measure");
  const Measurement x = measure(*lm.model, r);
  lua_createtable(L, 0, 7);
  set_number(L, "volume", x.volume);
  set_integer(L, "balls", std::int64_t(x.balls));
  set_integer(L, "contacts", std::int64_t(x.contacts));
  push_matrix(L, x.stress);
  lua_setfield(L, -2, "stress");
  push_matrix(L, x.strain_rate);
  lua_setfield(L, -2, "strain_rate");
  set_number(L, "coordination", x.coordination);
  if (!std::isnan(x.porosity)) set_number(L, "porosity", x.porosity);
  return 1;
}

}  // namespace

const std::vector<Method> kModelMeasureMethods = {
    {"measure", guarded<m_measure>,
     "m:measure{sphere = {center, radius} | box = {lo, hi} | cylinder = {base, top, radius}} -> "
     "{stress, strain_rate, porosity, coordination, balls, contacts, volume}",
     "A measurement region: average stress -(1/V) sum F (x) L over contacts whose point is inside (3x3, tension "
     "positive), least-squares strain rate of the balls whose centre is inside (3x3), coordination number "
     "(force-carrying contacts per ball inside), and for spheres the porosity with exact ball-region overlap volumes. "
     "Use it from callbacks or in a history function."},
};

}  // namespace talus::lua
