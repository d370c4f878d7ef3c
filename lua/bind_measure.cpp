// Measurement regions from Lua: m:measure{sphere = {...} | box = {...} | cylinder = {...}}
// returns stress, strain rate, porosity and coordination number of what is inside; and
// the sample's geometry: m:extent (bounding box, centre, enclosing cylinder) and
// m:nearest (the ball nearest a point).
#include <cmath>

#include "bindings.hpp"
#include "lua_util.hpp"
#include "measure/extent.hpp"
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

// An axis given as "x", "y", "z" or 1, 2, 3 (none: z): its index 0-2.
int check_axis(lua_State* L, int idx, const char* fn) {
  if (lua_isnoneornil(L, idx)) return 2;
  if (lua_type(L, idx) == LUA_TSTRING) {
    const std::string a = lua_tostring(L, idx);
    if (a == "x" || a == "y" || a == "z") return a[0] - 'x';
  } else if (lua_isinteger(L, idx)) {
    const lua_Integer k = lua_tointeger(L, idx);
    if (k >= 1 && k <= 3) return int(k - 1);
  }
  raise(L, std::string(fn) + ": axis must be \"x\", \"y\", \"z\" or 1, 2, 3, got " + luaL_tolstring(L, idx, nullptr));
}

// m:extent([axis = "z" [, range]]) -> {count, lo, hi, length, center, radius, half_width, mean_radius}
int m_extent(lua_State* L) {
  LuaModel& lm = check_model(L, 1);
  const int axis = check_axis(L, 2, "model:extent");
  auto r = opt_range(L, 3, 1);
  const auto slots = range_slots(L, *lm.model, r.get(), 1);
  if (slots.empty()) raise(L, "model:extent: no balls in the range");
  const BallExtent e = ball_extent(lm.model->balls, slots, axis);
  lua_createtable(L, 0, 8);
  set_integer(L, "count", std::int64_t(e.count));
  set_vec3(L, "lo", e.lo);
  set_vec3(L, "hi", e.hi);
  set_number(L, "length", e.hi[axis] - e.lo[axis]);
  set_vec3(L, "center", e.center);
  set_number(L, "radius", e.radius);
  set_vec3(L, "half_width", e.half_width);
  set_number(L, "mean_radius", e.mean_radius);
  return 1;
}

// m:nearest(point [, range]) -> id or nil; m:nearest({point, ...} [, range]) -> {id, ...}
int m_nearest(lua_State* L) {
  LuaModel& lm = check_model(L, 1);
  auto r = opt_range(L, 3, 1);
  const auto slots = range_slots(L, *lm.model, r.get(), 1);
  const Balls& B = lm.model->balls;
  if (is_vec3(L, 2)) {
    const auto id = nearest_ball(B, slots, check_vec3(L, 2, "model:nearest: point"));
    if (id) lua_pushinteger(L, lua_Integer(*id));
    else lua_pushnil(L);
    return 1;
  }
  if (lua_type(L, 2) != LUA_TTABLE || lua_rawlen(L, 2) == 0)
    raise(L, "model:nearest: give a point {x, y, z} or a list of points {{x, y, z}, ...}");
  if (slots.empty()) raise(L, "model:nearest: no balls in the range");
  const lua_Integer n = lua_Integer(lua_rawlen(L, 2));
  lua_createtable(L, int(n), 0);
  for (lua_Integer i = 1; i <= n; ++i) {
    lua_rawgeti(L, 2, i);
    const Vec3 p = check_vec3(L, -1, "model:nearest: point " + std::to_string(i));
    lua_pop(L, 1);
    lua_pushinteger(L, lua_Integer(*nearest_ball(B, slots, p)));
    lua_rawseti(L, -2, i);
  }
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
    {"extent", guarded<m_extent>,
     "m:extent([axis = \"z\" [, range]]) -> {count, lo, hi, length, center, radius, half_width, mean_radius}",
     "The balls' geometry along an axis, without copying them out: lo and hi, the corners of the box bounding "
     "their surfaces; length along the axis; center, the mean of their centres but mid-way between lo and hi "
     "along the axis; radius, of the least axis-parallel cylinder about center that holds them all; half_width, "
     "the farthest surface from center along each other axis (0 along the axis); mean_radius. An empty range is "
     "an error."},
    {"nearest", guarded<m_nearest>, "m:nearest(point [, range]) -> id or nil; m:nearest({point, ...} [, range]) -> {id, ...}",
     "The id of the ball whose centre is nearest the point (ties: the lower id; plain distance, no periodic "
     "images), or one per point of a list (an empty range is then an error)."},
};

}  // namespace talus::lua
