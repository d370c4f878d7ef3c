// Walls from Lua: the generators (plane, box, cylinder, disk, polygon, mesh, STL), wall
// handles with their motion and loads, and the two ways to drive a wall every step: the
// built-in force servo (no Lua call per step) or a Lua controller function.
#include "bindings.hpp"
#include "core/suggest.hpp"
#include "core/wall_generators.hpp"
#include "handle_type.hpp"
#include "io/stl.hpp"
#include "lua_util.hpp"
#include "motion/servo.hpp"

namespace talus::lua {

namespace {

WallHandle& self(lua_State* L) { return *static_cast<WallHandle*>(check_udata(L, 1, kWallT, "wall")); }
Model& model_of(const WallHandle& h) { return *h.lm->model; }

#define WALL_VEC(NAME, FIELD, UNIT, DOC)                                                  \
  Property<WallHandle> {                                                                  \
    NAME, UNIT, DOC, [](lua_State* L, WallHandle& h) { push_vec3(L, handle_wall(L, h).FIELD); }, \
        [](lua_State* L, WallHandle& h, int i) { handle_wall(L, h).FIELD = check_vec3(L, i, NAME); } \
  }
#define WALL_VEC_RO(NAME, EXPR, UNIT, DOC)                                                 \
  Property<WallHandle> {                                                                  \
    NAME, UNIT, DOC, [](lua_State* L, WallHandle& h) { const Wall& w = handle_wall(L, h); push_vec3(L, EXPR); }, \
        nullptr                                                                           \
  }

const std::vector<Property<WallHandle>> kWallProps = {
    {"id", "-", "Stable id.", [](lua_State* L, WallHandle& h) { handle_wall(L, h), lua_pushinteger(L, lua_Integer(h.id)); }, nullptr},
    {"name", "-", "Name (unique names make m:find_wall useful).",
     [](lua_State* L, WallHandle& h) { lua_pushstring(L, handle_wall(L, h).name.c_str()); }, nullptr},
    WALL_VEC("velocity", velocity, "m/s", "Translational velocity (a controller may set it every step)."),
    WALL_VEC("spin", spin, "rad/s", "Angular velocity about the pivot."),
    {"pivot", "m", "Centre of rotation; moves with the wall.",
     [](lua_State* L, WallHandle& h) { push_vec3(L, handle_wall(L, h).pivot); },
     [](lua_State* L, WallHandle& h, int i) { handle_wall(L, h).pivot = check_vec3(L, i, "pivot"); }},
    WALL_VEC_RO("force", w.force, "N", "Total contact force of the balls on the wall, last step."),
    WALL_VEC_RO("moment", w.moment, "N m", "Total contact moment about the pivot, last step."),
    WALL_VEC_RO("disp", w.disp, "m", "Translation of the pivot since creation."),
    WALL_VEC_RO("centroid", w.centroid(), "m", "Area-weighted centroid of the facets."),
    {"stiffness", "N/m", "Sum of the stiffnesses of the wall's contacts, last step (the adaptive servo uses it).",
     [](lua_State* L, WallHandle& h) { lua_pushnumber(L, handle_wall(L, h).stiffness); }, nullptr},
    {"area", "m^2", "Total facet area.", [](lua_State* L, WallHandle& h) { lua_pushnumber(L, handle_wall(L, h).area()); }, nullptr},
    {"facet_count", "-", "Number of triangular facets.",
     [](lua_State* L, WallHandle& h) { lua_pushinteger(L, lua_Integer(handle_wall(L, h).facet_count())); }, nullptr},
    {"vertex_count", "-", "Number of vertices.",
     [](lua_State* L, WallHandle& h) { lua_pushinteger(L, lua_Integer(handle_wall(L, h).vertices.size())); }, nullptr},
    {"one_sided", "-", "When true, balls behind a facet (against its normal) are ignored.",
     [](lua_State* L, WallHandle& h) { lua_pushboolean(L, handle_wall(L, h).one_sided); },
     [](lua_State* L, WallHandle& h, int i) {
       handle_wall(L, h).one_sided = check_boolean(L, i, "one_sided");
       model_of(h).geometry_changed();
     }},
    {"groups", "-", "Names of the groups the wall belongs to.",
     [](lua_State* L, WallHandle& h) {
       const auto names = model_of(h).group_names.names_in(handle_wall(L, h).groups);
       lua_createtable(L, int(names.size()), 0);
       for (std::size_t k = 0; k < names.size(); ++k) {
         lua_pushstring(L, names[k].c_str());
         lua_rawseti(L, -2, lua_Integer(k + 1));
       }
     },
     nullptr},
};

int w_translate(lua_State* L) {
  WallHandle& h = self(L);
  handle_wall(L, h).translate(check_vec3(L, 2, "wall:translate"));
  model_of(h).geometry_changed();
  return 0;
}

int w_delete(lua_State* L) {
  WallHandle& h = self(L);
  handle_wall(L, h);
  model_of(h).delete_wall(h.id);
  return 0;
}

int w_exists(lua_State* L) {
  WallHandle& h = self(L);
  bool ok = false;
  for (const auto& w : model_of(h).walls) ok = ok || w.id == h.id;
  lua_pushboolean(L, ok);
  return 1;
}

int w_group(lua_State* L) {
  WallHandle& h = self(L);
  const std::string g = check_string(L, 2, "wall:group: name");
  const bool member = lua_isnoneornil(L, 3) ? true : check_boolean(L, 3, "wall:group: member");
  handle_wall(L, h);
  model_of(h).set_wall_group(h.id, g, member);
  return 0;
}

int w_attr(lua_State* L) {
  WallHandle& h = self(L);
  const std::string name = check_string(L, 2, "wall:attr: name");
  Wall& w = handle_wall(L, h);
  if (lua_gettop(L) >= 3) {
    w.attributes[name] = check_finite(L, 3, "wall:attr: value");
    model_of(h).rules_changed();
    return 0;
  }
  auto it = w.attributes.find(name);
  if (it == w.attributes.end()) {
    std::vector<std::string> names;
    for (const auto& [k, v] : w.attributes) names.push_back(k);
    throw_unknown("wall attribute", name, "wall '" + w.name + "'", names);
  }
  lua_pushnumber(L, it->second);
  return 1;
}

// w:servo{force = F | stress = s, axis = {0, 0, -1} [, gain = G | alpha = 0.5, max_speed = v]},
// or w:servo(nil) to stop.
int w_servo(lua_State* L) {
  WallHandle& h = self(L);
  Wall& w = handle_wall(L, h);
  if (lua_isnoneornil(L, 2)) {
    w.controller = nullptr;
    return 0;
  }
  const char* fn = "wall:servo";
  check_keys(L, 2, fn, {"force", "stress", "axis", "gain", "alpha", "max_speed"});
  ForceServo s;
  const bool has_force = get_field(L, 2, "force");
  if (has_force) lua_pop(L, 1);
  const bool has_stress = get_field(L, 2, "stress");
  if (has_stress) lua_pop(L, 1);
  if (has_force == has_stress) raise(L, std::string(fn) + ": give exactly one of 'force' (N) or 'stress' (Pa, over the wall's area)");
  s.target = has_force ? req_finite(L, 2, "force", fn) : req_finite(L, 2, "stress", fn) * w.area();
  s.axis = opt_vec3(L, 2, "axis", s.axis);
  s.gain = opt_finite(L, 2, "gain", 0);
  s.alpha = opt_finite(L, 2, "alpha", s.alpha);
  s.max_speed = opt_number(L, 2, "max_speed", s.max_speed);
  w.controller = make_force_servo(s);
  return 0;
}

// w:controller(function(wall, time, dt) ... end): called every step before walls move.
int w_controller(lua_State* L) {
  WallHandle& h = self(L);
  Wall& w = handle_wall(L, h);
  if (lua_isnoneornil(L, 2)) {
    w.controller = nullptr;
    return 0;
  }
  check_function(L, 2, "wall:controller");
  LuaModel* lm = h.lm;
  lua_pushvalue(L, 2);
  const int fref = luaL_ref(L, LUA_REGISTRYINDEX);
  lua_pushvalue(L, 1);
  const int wref = luaL_ref(L, LUA_REGISTRYINDEX);
  lm->refs.push_back(fref);
  lm->refs.push_back(wref);
  w.controller = [lm, fref, wref](Wall&, double t, double dt) {
    lua_State* S = lm->L;
    lua_rawgeti(S, LUA_REGISTRYINDEX, fref);
    lua_rawgeti(S, LUA_REGISTRYINDEX, wref);
    lua_pushnumber(S, t);
    lua_pushnumber(S, dt);
    call_protected(S, 3, 0, "wall controller");
  };
  return 0;
}

int w_tostring(lua_State* L) {
  WallHandle& h = self(L);
  for (const auto& w : model_of(h).walls)
    if (w.id == h.id) {
      lua_pushfstring(L, "wall %d '%s' (%d facets)", int(h.id), w.name.c_str(), int(w.facet_count()));
      return 1;
    }
  lua_pushfstring(L, "wall %d (deleted)", int(h.id));
  return 1;
}

int w_eq(lua_State* L) {
  auto* a = static_cast<WallHandle*>(luaL_testudata(L, 1, kWallT));
  auto* b = static_cast<WallHandle*>(luaL_testudata(L, 2, kWallT));
  lua_pushboolean(L, a && b && a->lm == b->lm && a->id == b->id);
  return 1;
}

// ---------------------------------------------------------------- generators

std::string wall_name(lua_State* L, LuaModel& lm, const char* kind) {
  std::string n = opt_string(L, 2, "name", "");
  if (n.empty()) n = std::string(kind) + std::to_string(lm.model->next_wall_id());
  for (const auto& w : lm.model->walls)
    if (w.name == n) raise(L, std::string("model:wall_") + kind + ": a wall named '" + n + "' exists already");
  return n;
}

void add_group(lua_State* L, Model& m, Wall& w) {
  if (!get_field(L, 2, "group")) return;
  w.groups |= m.group_names.mask(check_string(L, -1, "group"));
  lua_pop(L, 1);
}

int finish(lua_State* L, LuaModel& lm, Wall w) {
  add_group(L, *lm.model, w);
  const WallId id = lm.model->add_wall(std::move(w));
  push_wall(L, 1, id);
  return 1;
}

int m_wall_plane(lua_State* L) {
  LuaModel& lm = check_model(L, 1);
  check_keys(L, 2, "model:wall_plane", {"name", "origin", "normal", "size", "group"});
  const std::string n = wall_name(L, lm, "plane");
  return finish(L, lm, make_plane(n, opt_vec3(L, 2, "origin", Vec3::Zero()),
                                  req_vec3(L, 2, "normal", "model:wall_plane"),
                                  req_finite(L, 2, "size", "model:wall_plane")));
}

int m_wall_box(lua_State* L) {
  LuaModel& lm = check_model(L, 1);
  check_keys(L, 2, "model:wall_box", {"name", "lo", "hi", "one_wall", "group"});
  const std::string n = wall_name(L, lm, "box");
  const bool one = opt_boolean(L, 2, "one_wall", false);
  auto ws = make_box(n, req_vec3(L, 2, "lo", "model:wall_box"), req_vec3(L, 2, "hi", "model:wall_box"), one);
  if (one) return finish(L, lm, std::move(ws[0]));
  lua_newtable(L);
  const int t = lua_gettop(L);
  for (auto& w : ws) {
    const std::string side = w.name.substr(n.size() + 1);
    finish(L, lm, std::move(w));
    lua_setfield(L, t, side.c_str());
  }
  return 1;
}

int m_wall_cylinder(lua_State* L) {
  LuaModel& lm = check_model(L, 1);
  const char* fn = "model:wall_cylinder";
  check_keys(L, 2, fn, {"name", "base", "axis", "radius", "height", "resolution", "inner_facing",
                        "cap_bottom", "cap_top", "group"});
  const std::string n = wall_name(L, lm, "cylinder");
  CylinderSpec s;
  s.base = opt_vec3(L, 2, "base", s.base);
  s.axis = opt_vec3(L, 2, "axis", s.axis);
  s.radius = req_finite(L, 2, "radius", fn);
  s.height = req_finite(L, 2, "height", fn);
  s.resolution = int(opt_integer(L, 2, "resolution", s.resolution));
  s.inner_facing = opt_boolean(L, 2, "inner_facing", s.inner_facing);
  s.cap_bottom = opt_boolean(L, 2, "cap_bottom", false);
  s.cap_top = opt_boolean(L, 2, "cap_top", false);
  return finish(L, lm, make_cylinder(n, s));
}

int m_wall_disk(lua_State* L) {
  LuaModel& lm = check_model(L, 1);
  const char* fn = "model:wall_disk";
  check_keys(L, 2, fn, {"name", "center", "normal", "radius", "resolution", "group"});
  const std::string n = wall_name(L, lm, "disk");
  return finish(L, lm, make_disk(n, opt_vec3(L, 2, "center", Vec3::Zero()), req_vec3(L, 2, "normal", fn),
                                 req_finite(L, 2, "radius", fn), int(opt_integer(L, 2, "resolution", 32))));
}

std::vector<Vec3> check_points(lua_State* L, int t, const char* key, const char* fn) {
  if (!get_field(L, t, key)) raise(L, std::string(fn) + ": missing option '" + key + "' (a list of {x, y, z})");
  const int idx = lua_gettop(L);
  if (lua_type(L, idx) != LUA_TTABLE) type_error(L, key, "a list of {x, y, z}", idx);
  std::vector<Vec3> out;
  for (lua_Integer k = 1; k <= lua_Integer(lua_rawlen(L, idx)); ++k) {
    lua_rawgeti(L, idx, k);
    out.push_back(check_vec3(L, -1, std::string(key) + "[" + std::to_string(k) + "]"));
    lua_pop(L, 1);
  }
  lua_pop(L, 1);
  return out;
}

int m_wall_polygon(lua_State* L) {
  LuaModel& lm = check_model(L, 1);
  const char* fn = "model:wall_polygon";
  check_keys(L, 2, fn, {"name", "vertices", "group"});
  const std::string n = wall_name(L, lm, "polygon");
  return finish(L, lm, make_polygon(n, check_points(L, 2, "vertices", fn)));
}

// A general facet wall: vertices and facets (1-based vertex indices, counter-clockwise
// seen from the side the normal points to), e.g. a cutter.
int m_wall_mesh(lua_State* L) {
  LuaModel& lm = check_model(L, 1);
  const char* fn = "model:wall_mesh";
  check_keys(L, 2, fn, {"name", "vertices", "facets", "group"});
  const std::string n = wall_name(L, lm, "mesh");
  auto verts = check_points(L, 2, "vertices", fn);
  if (!get_field(L, 2, "facets")) raise(L, std::string(fn) + ": missing option 'facets'");
  const int idx = lua_gettop(L);
  std::vector<std::array<std::uint32_t, 3>> facets;
  for (lua_Integer k = 1; k <= lua_Integer(lua_rawlen(L, idx)); ++k) {
    lua_rawgeti(L, idx, k);
    std::array<std::uint32_t, 3> f{};
    for (int c = 0; c < 3; ++c) {
      lua_rawgeti(L, -1, c + 1);
      const std::int64_t v = check_integer(L, -1, "facets[" + std::to_string(k) + "]");
      if (v < 1 || v > std::int64_t(verts.size()))
        raise(L, std::string(fn) + ": facet " + std::to_string(k) + " names vertex " + std::to_string(v) +
                     " (vertices are 1.." + std::to_string(verts.size()) + ")");
      f[c] = std::uint32_t(v - 1);
      lua_pop(L, 1);
    }
    facets.push_back(f);
    lua_pop(L, 1);
  }
  lua_pop(L, 1);
  return finish(L, lm, Wall(n, std::move(verts), std::move(facets)));
}

int m_wall_stl(lua_State* L) {
  LuaModel& lm = check_model(L, 1);
  const char* fn = "model:wall_stl";
  check_keys(L, 2, fn, {"name", "file", "weld", "group"});
  const std::string n = wall_name(L, lm, "stl");
  return finish(L, lm, load_stl(n, req_string(L, 2, "file", fn), opt_finite(L, 2, "weld", -1)));
}

int m_find_wall(lua_State* L) {
  LuaModel& lm = check_model(L, 1);
  std::vector<std::string> names;
  if (lua_type(L, 2) == LUA_TNUMBER) {
    const std::int64_t id = check_integer(L, 2, "model:find_wall: id");
    for (const auto& w : lm.model->walls)
      if (std::int64_t(w.id) == id) return push_wall(L, 1, w.id), 1;
    lua_pushnil(L);
    return 1;
  }
  const std::string n = check_string(L, 2, "model:find_wall: name or id");
  for (const auto& w : lm.model->walls) {
    if (w.name == n) return push_wall(L, 1, w.id), 1;
    names.push_back(w.name);
  }
  throw_unknown("wall", n, "", names);
}

int m_walls(lua_State* L) {
  LuaModel& lm = check_model(L, 1);
  lua_createtable(L, int(lm.model->walls.size()), 0);
  for (std::size_t k = 0; k < lm.model->walls.size(); ++k) {
    push_wall(L, 1, lm.model->walls[k].id);
    lua_rawseti(L, -2, lua_Integer(k + 1));
  }
  return 1;
}

}  // namespace

const std::vector<Method> kWallMethods = {
    {"translate", guarded<w_translate>, "wall:translate({dx, dy, dz})", "Moves the wall (and its pivot) at once."},
    {"delete", guarded<w_delete>, "wall:delete()", "Deletes the wall and its contacts."},
    {"exists", guarded<w_exists>, "wall:exists() -> boolean", "False once the wall was deleted."},
    {"group", guarded<w_group>, "wall:group(name [, member = true])", "Adds the wall to a group (or removes it)."},
    {"attr", guarded<w_attr>, "wall:attr(name [, value])",
     "Reads or sets a named attribute; contact properties with inheritance (kn, ks, fric) read them."},
    {"servo", guarded<w_servo>,
     "wall:servo{force = F | stress = s, axis = {0, 0, -1} [, gain = G | alpha = 0.5, max_speed = v]}",
     "Drives the wall along axis (the direction it pushes in) so the load of the balls on it approaches F (or s times "
     "the wall's area). Without a gain the gain adapts every step to the wall's contact stiffness k: v = alpha "
     "(F - load)/(k dt), closing the fraction alpha of the error per step. wall:servo(nil) stops it."},
    {"controller", guarded<w_controller>, "wall:controller(function(wall, time, dt) ... end)",
     "A Lua function run every step before walls move, to set velocity or spin (nil removes it)."},
};

const std::vector<Method> kModelWallMethods = {
    {"wall_plane", guarded<m_wall_plane>, "m:wall_plane{normal = n, size = s [, origin, name, group]} -> wall",
     "A square plane (two facets) through origin with the given normal."},
    {"wall_box", guarded<m_wall_box>, "m:wall_box{lo = p, hi = q [, name, one_wall = false, group]} -> {xmin = wall, ...}",
     "An axis-aligned box with inward normals: six walls name.xmin ... name.zmax, or one wall with one_wall."},
    {"wall_cylinder", guarded<m_wall_cylinder>,
     "m:wall_cylinder{radius = r, height = h [, base, axis, resolution = 32, inner_facing = true, cap_bottom, cap_top, name, group]} -> wall",
     "A cylinder, inner- or outer-facing, open or capped."},
    {"wall_disk", guarded<m_wall_disk>, "m:wall_disk{normal = n, radius = r [, center, resolution = 32, name, group]} -> wall",
     "A flat disk."},
    {"wall_polygon", guarded<m_wall_polygon>, "m:wall_polygon{vertices = {p1, p2, ...} [, name, group]} -> wall",
     "A planar polygon, vertices counter-clockwise about its normal."},
    {"wall_mesh", guarded<m_wall_mesh>, "m:wall_mesh{vertices = {p1, ...}, facets = {{1, 2, 3}, ...} [, name, group]} -> wall",
     "A general facet wall (1-based vertex indices, counter-clockwise seen from the normal side)."},
    {"wall_stl", guarded<m_wall_stl>, "m:wall_stl{file = path [, weld, name, group]} -> wall",
     "Imports an ASCII or binary STL file (vertices welded within weld)."},
    {"find_wall", guarded<m_find_wall>, "m:find_wall(name or id) -> wall", "The wall with this name (error with close matches) or id (nil if none)."},
    {"walls", guarded<m_walls>, "m:walls() -> {wall, ...}", "All walls, in creation order."},
};

std::vector<std::array<const char*, 4>> wall_property_docs() { return property_docs(kWallProps); }

Wall& handle_wall(lua_State* L, const WallHandle& h) {
  for (auto& w : h.lm->model->walls)
    if (w.id == h.id) return w;
  raise(L, "wall " + std::to_string(h.id) + " was deleted");
}

void push_wall(lua_State* L, int model_idx, WallId id) {
  model_idx = lua_absindex(L, model_idx);
  auto* h = new_handle<WallHandle>(L, kWallT, model_idx);
  h->lm = &check_model(L, model_idx);
  h->id = id;
}

void open_walls(lua_State* L) {
  static const TypeSpec<WallHandle> spec{kWallT, "wall", &kWallMethods, &kWallProps};
  register_handle_type(L, spec);
  luaL_getmetatable(L, kWallT);
  lua_pushcfunction(L, guarded<w_tostring>);
  lua_setfield(L, -2, "__tostring");
  lua_pushcfunction(L, w_eq);
  lua_setfield(L, -2, "__eq");
  lua_pop(L, 1);
}

}  // namespace talus::lua
