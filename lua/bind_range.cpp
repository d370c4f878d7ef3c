// Ranges from Lua: talus.range.box{...}, sphere, cylinder, halfspace, group, predicate,
// union, intersection, complement (also r1 + r2, r1 * r2, -r). A Lua range is a small
// table; it is compiled into an engine Range for a model when a command uses it, which is
// when group names are resolved and predicates get bound to the model's balls.
#include <cmath>

#include "bindings.hpp"
#include "lua_util.hpp"

namespace talus::lua {

namespace {

void new_range(lua_State* L, const char* kind) {
  lua_newtable(L);
  lua_pushstring(L, kind);
  lua_setfield(L, -2, "kind");
  luaL_setmetatable(L, kRangeT);
}

int r_box(lua_State* L) {
  check_keys(L, 1, "range.box", {"lo", "hi"});
  const Vec3 lo = req_vec3(L, 1, "lo", "range.box"), hi = req_vec3(L, 1, "hi", "range.box");
  (void)Range::box(lo, hi);  // validates now, at the line that builds it
  new_range(L, "box");
  set_vec3(L, "lo", lo);
  set_vec3(L, "hi", hi);
  return 1;
}

int r_sphere(lua_State* L) {
  check_keys(L, 1, "range.sphere", {"center", "radius"});
  const Vec3 c = req_vec3(L, 1, "center", "range.sphere");
  const double r = req_finite(L, 1, "radius", "range.sphere");
  (void)Range::sphere(c, r);
  new_range(L, "sphere");
  set_vec3(L, "center", c);
  set_number(L, "radius", r);
  return 1;
}

int r_cylinder(lua_State* L) {
  check_keys(L, 1, "range.cylinder", {"base", "top", "radius"});
  const Vec3 b = req_vec3(L, 1, "base", "range.cylinder"), t = req_vec3(L, 1, "top", "range.cylinder");
  const double r = req_finite(L, 1, "radius", "range.cylinder");
  (void)Range::cylinder(b, t, r);
  new_range(L, "cylinder");
  set_vec3(L, "base", b);
  set_vec3(L, "top", t);
  set_number(L, "radius", r);
  return 1;
}

int r_halfspace(lua_State* L) {
  check_keys(L, 1, "range.halfspace", {"point", "normal"});
  const Vec3 p = req_vec3(L, 1, "point", "range.halfspace"), n = req_vec3(L, 1, "normal", "range.halfspace");
  (void)Range::halfspace(p, n);
  new_range(L, "halfspace");
  set_vec3(L, "point", p);
  set_vec3(L, "normal", n);
  return 1;
}

int r_group(lua_State* L) {
  const std::string g = check_string(L, 1, "range.group: name");
  if (g.empty()) raise(L, "range.group: empty group name");
  new_range(L, "group");
  lua_pushstring(L, g.c_str());
  lua_setfield(L, -2, "name");
  return 1;
}

int r_predicate(lua_State* L) {
  check_function(L, 1, "range.predicate");
  new_range(L, "predicate");
  lua_pushvalue(L, 1);
  lua_setfield(L, -2, "fn");
  return 1;
}

bool is_range(lua_State* L, int idx) {
  if (lua_type(L, idx) != LUA_TTABLE || !lua_getmetatable(L, idx)) return false;
  luaL_getmetatable(L, kRangeT);
  const bool same = lua_rawequal(L, -1, -2);
  lua_pop(L, 2);
  return same;
}

void check_range_arg(lua_State* L, int idx, const char* what) {
  if (!is_range(L, idx)) type_error(L, what, "a range (or a group name)", idx);
}

int combine(lua_State* L, const char* kind, const char* what) {
  const int n = lua_gettop(L);
  if (n == 0) raise(L, std::string(what) + ": needs at least one range");
  for (int i = 1; i <= n; ++i) check_range_arg(L, i, what);
  new_range(L, kind);
  lua_createtable(L, n, 0);
  for (int i = 1; i <= n; ++i) {
    lua_pushvalue(L, i);
    lua_rawseti(L, -2, i);
  }
  lua_setfield(L, -2, "parts");
  return 1;
}

int r_union(lua_State* L) { return combine(L, "union", "range.union"); }
int r_intersection(lua_State* L) { return combine(L, "intersection", "range.intersection"); }
int r_complement(lua_State* L) {
  lua_settop(L, 1);
  return combine(L, "complement", "range.complement");
}

// -r passes the operand twice (Lua's __unm convention).
int r_unm(lua_State* L) {
  lua_settop(L, 1);
  return combine(L, "complement", "range complement");
}

int r_tostring(lua_State* L) {
  lua_getfield(L, 1, "kind");
  lua_pushfstring(L, "range(%s)", lua_tostring(L, -1));
  return 1;
}

Range compile(lua_State* L, int idx, int model_idx, Model& m) {
  idx = lua_absindex(L, idx);
  lua_getfield(L, idx, "kind");
  const std::string kind = lua_tostring(L, -1);
  lua_pop(L, 1);
  auto vec = [&](const char* k) {
    lua_getfield(L, idx, k);
    const Vec3 v = check_vec3(L, -1, k);
    lua_pop(L, 1);
    return v;
  };
  auto num = [&](const char* k) {
    lua_getfield(L, idx, k);
    const double v = check_finite(L, -1, k);
    lua_pop(L, 1);
    return v;
  };
  if (kind == "box") return Range::box(vec("lo"), vec("hi"));
  if (kind == "sphere") return Range::sphere(vec("center"), num("radius"));
  if (kind == "cylinder") return Range::cylinder(vec("base"), vec("top"), num("radius"));
  if (kind == "halfspace") return Range::halfspace(vec("point"), vec("normal"));
  if (kind == "group") {
    lua_getfield(L, idx, "name");
    const std::string g = lua_tostring(L, -1);
    lua_pop(L, 1);
    const auto bit = m.group_names.find(g);
    return Range::group(bit ? GroupMask{1} << *bit : 0);  // an unused group is empty
  }
  if (kind == "predicate") {
    luaL_checkstack(L, 4, "range predicate");
    lua_getfield(L, idx, "fn");  // stays on the stack while the range is used
    const int fidx = lua_gettop(L);
    return Range::predicate([L, fidx, model_idx](const Balls& b, std::uint32_t s) {
      lua_pushvalue(L, fidx);
      push_ball(L, model_idx, b.id[s]);
      call_protected(L, 1, 1, "range predicate");
      const bool in = lua_toboolean(L, -1);
      lua_pop(L, 1);
      return in;
    });
  }
  std::vector<Range> parts;
  lua_getfield(L, idx, "parts");
  const int pidx = lua_gettop(L);
  for (lua_Integer k = 1; k <= lua_Integer(lua_rawlen(L, pidx)); ++k) {
    lua_rawgeti(L, pidx, k);
    // The part stays on the stack: predicates compiled from it refer to stack slots above.
    parts.push_back(compile(L, lua_gettop(L), model_idx, m));
  }
  if (kind == "union") return Range::unite(std::move(parts));
  if (kind == "intersection") return Range::intersect(std::move(parts));
  return Range::complement(std::move(parts[0]));
}

}  // namespace

std::shared_ptr<const Range> opt_range(lua_State* L, int idx, int model_idx) {
  idx = lua_absindex(L, idx);
  model_idx = lua_absindex(L, model_idx);
  if (lua_isnoneornil(L, idx)) return nullptr;
  LuaModel& lm = check_model(L, model_idx);
  if (lua_type(L, idx) == LUA_TSTRING) {
    const auto bit = lm.model->group_names.find(lua_tostring(L, idx));
    return std::make_shared<Range>(Range::group(bit ? GroupMask{1} << *bit : 0));
  }
  check_range_arg(L, idx, "range");
  return std::make_shared<Range>(compile(L, idx, model_idx, *lm.model));
}

std::vector<std::uint32_t> range_slots(lua_State*, const Model& m, const Range* r, int) {
  if (!r) {
    std::vector<std::uint32_t> all(m.balls.size());
    for (std::uint32_t s = 0; s < all.size(); ++s) all[s] = s;
    return all;
  }
  return r->slots(m.balls);
}

const std::vector<Method> kRangeMethods = {
    {"box", guarded<r_box>, "talus.range.box{lo = {x, y, z}, hi = {x, y, z}}",
     "Balls whose centre lies in the axis-aligned box."},
    {"sphere", guarded<r_sphere>, "talus.range.sphere{center = {x, y, z}, radius = r}",
     "Balls whose centre lies in the sphere."},
    {"cylinder", guarded<r_cylinder>, "talus.range.cylinder{base = p, top = q, radius = r}",
     "Balls whose centre lies within radius of the segment from base to top."},
    {"halfspace", guarded<r_halfspace>, "talus.range.halfspace{point = p, normal = n}",
     "Balls on the side of the plane that the normal points to."},
    {"group", guarded<r_group>, "talus.range.group(name)",
     "Balls in the named group (a group name string is accepted wherever a range is)."},
    {"predicate", guarded<r_predicate>, "talus.range.predicate(function(ball) ... end)",
     "Balls for which the Lua function returns true (slow: one Lua call per ball)."},
    {"union", guarded<r_union>, "talus.range.union(r1, r2, ...)  or  r1 + r2",
     "Balls in any of the ranges."},
    {"intersection", guarded<r_intersection>, "talus.range.intersection(r1, r2, ...)  or  r1 * r2",
     "Balls in all of the ranges."},
    {"complement", guarded<r_complement>, "talus.range.complement(r)  or  -r",
     "Balls not in the range."},
};

void open_ranges(lua_State* L) {
  luaL_newmetatable(L, kRangeT);
  lua_pushcfunction(L, guarded<r_union>);
  lua_setfield(L, -2, "__add");
  lua_pushcfunction(L, guarded<r_intersection>);
  lua_setfield(L, -2, "__mul");
  lua_pushcfunction(L, guarded<r_unm>);
  lua_setfield(L, -2, "__unm");
  lua_pushcfunction(L, r_tostring);
  lua_setfield(L, -2, "__tostring");
  lua_pop(L, 1);
  lua_newtable(L);
  for (const auto& m : kRangeMethods) {
    lua_pushcfunction(L, m.fn);
    lua_setfield(L, -2, m.name);
  }
  lua_setfield(L, -2, "range");  // into the module table on top
}

}  // namespace talus::lua
