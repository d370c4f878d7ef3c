// Contacts from Lua: contact-model assignment (a default per contact type and ordered
// rules, with property tables checked against each model's declarations), contact
// handles whose fields come from those declarations, and model-wide contact queries.
#include <algorithm>
#include <cmath>

#include "bindings.hpp"
#include "core/suggest.hpp"
#include "handle_type.hpp"
#include "lua_util.hpp"

namespace talus::lua {

namespace {

const char* type_label(ContactType t) { return t == ContactType::BallBall ? "ball-ball" : "ball-facet"; }

// "ball-ball", "ball-facet" -> type; "any" -> -1.
int parse_type(lua_State* L, const std::string& s, const char* fn, bool allow_any) {
  if (s == "ball-ball") return 0;
  if (s == "ball-facet") return 1;
  if (allow_any && s == "any") return -1;
  std::vector<std::string> opts = {"ball-ball", "ball-facet"};
  if (allow_any) opts.push_back("any");
  std::string msg;
  try {
    throw_unknown("contact type", s, fn, opts);
  } catch (const Error& e) {
    msg = e.what();
  }
  raise(L, msg);
}

// Resolves a handle to its current storage place, or raises an error if it is gone.
ContactRef locate(lua_State* L, ContactHandle& h) {
  Model& m = *h.lm->model;
  auto matches = [&](std::uint8_t g, std::uint32_t i) {
    if (g >= m.model_count() || i >= m.group(g).size()) return false;
    const ContactCommon& c = m.group(g).common[i];
    return c.type == h.type && c.id1 == h.id1 && c.piece2 == h.piece2;
  };
  if (matches(h.model, h.index)) return {h.model, h.index};
  for (std::uint8_t g = 0; g < m.model_count(); ++g)
    for (std::uint32_t i = 0; i < m.group(g).size(); ++i)
      if (matches(g, i)) {
        h.model = g;
        h.index = i;
        return {g, i};
      }
  raise(L, "contact of ball " + std::to_string(h.id1) + " no longer exists");
}

ContactHandle& self(lua_State* L) {
  return *static_cast<ContactHandle*>(check_udata(L, 1, kContactT, "contact"));
}
const ContactCommon& common(lua_State* L, ContactHandle& h) {
  const ContactRef r = locate(L, h);
  return h.lm->model->group(r.model).common[r.index];
}

#define CONTACT_VEC(NAME, FIELD, UNIT, DOC)                                                       \
  Property<ContactHandle> {                                                                       \
    NAME, UNIT, DOC, [](lua_State* L, ContactHandle& h) { push_vec3(L, common(L, h).FIELD); }, nullptr \
  }

const std::vector<Property<ContactHandle>> kContactProps = {
    {"type", "-", "\"ball-ball\" or \"ball-facet\".",
     [](lua_State* L, ContactHandle& h) { lua_pushstring(L, type_label(common(L, h).type)); }, nullptr},
    {"model", "-", "Name of the contact model.",
     [](lua_State* L, ContactHandle& h) {
       const ContactRef r = locate(L, h);
       lua_pushstring(L, std::string(h.lm->model->group(r.model).name()).c_str());
     },
     nullptr},
    {"ball1", "-", "The first piece (always a ball).",
     [](lua_State* L, ContactHandle& h) {
       locate(L, h);
       push_owner(L, 1);
       push_ball(L, -1, h.id1);
       lua_remove(L, -2);
     },
     nullptr},
    {"ball2", "-", "The second ball of a ball-ball contact (nil for ball-facet).",
     [](lua_State* L, ContactHandle& h) {
       locate(L, h);
       if (h.type != ContactType::BallBall) return lua_pushnil(L);
       push_owner(L, 1);
       push_ball(L, -1, BallId(h.piece2));
       lua_remove(L, -2);
     },
     nullptr},
    {"wall", "-", "The wall of a ball-facet contact (nil for ball-ball).",
     [](lua_State* L, ContactHandle& h) {
       locate(L, h);
       if (h.type != ContactType::BallFacet) return lua_pushnil(L);
       push_owner(L, 1);
       push_wall(L, -1, key_wall(h.piece2));
       lua_remove(L, -2);
     },
     nullptr},
    {"facet", "-", "Facet index (1-based) within the wall of a ball-facet contact.",
     [](lua_State* L, ContactHandle& h) {
       locate(L, h);
       if (h.type != ContactType::BallFacet) return lua_pushnil(L);
       lua_pushinteger(L, lua_Integer(key_facet(h.piece2)) + 1);
     },
     nullptr},
    CONTACT_VEC("normal", normal, "-", "Unit normal from piece 1 to piece 2."),
    {"point", "m", "Contact point: on the normal from piece 1's centre, half-way through the gap (or overlap).",
     [](lua_State* L, ContactHandle& h) {
       const ContactCommon& c = common(L, h);
       const Balls& B = h.lm->model->balls;
       const std::uint32_t s1 = B.slot(c.id1);
       push_vec3(L, contact_point(c, B.pos[s1], B.radius[s1]));
     },
     nullptr},
    {"gap", "m", "Surface gap (negative when overlapping) at the last force computation, kept in single precision (7 digits).",
     [](lua_State* L, ContactHandle& h) { lua_pushnumber(L, common(L, h).gap); }, nullptr},
    CONTACT_VEC("force", force, "N", "Contact force on piece 2 (minus on piece 1)."),
    CONTACT_VEC("moment", moment, "N m", "Pure contact moment on piece 2."),
    {"normal_force", "N", "Normal component of the force (positive in compression).",
     [](lua_State* L, ContactHandle& h) {
       const ContactCommon& c = common(L, h);
       lua_pushnumber(L, c.force.dot(c.normal));
     },
     nullptr},
    {"shear_force", "N", "Shear part of the force (vector in the contact plane).",
     [](lua_State* L, ContactHandle& h) {
       const ContactCommon& c = common(L, h);
       push_vec3(L, c.force - c.force.dot(c.normal) * c.normal);
     },
     nullptr},
};

// A contact's model fields, readable by name; properties are writable (checked).
bool extra_get(lua_State* L, ContactHandle& h, const std::string& key) {
  const ContactRef r = locate(L, h);
  const auto& G = h.lm->model->group(r.model);
  const auto& fs = G.fields();
  for (std::size_t k = 0; k < fs.size(); ++k)
    if (fs[k].name == key) {
      const Vec3 v = G.get_derived(r.index, k, h.lm->model->balls);
      if (fs[k].kind == FieldKind::Vector) push_vec3(L, v);
      else if (fs[k].kind == FieldKind::Int) lua_pushinteger(L, lua_Integer(v[0]));
      else lua_pushnumber(L, v[0]);
      return true;
    }
  return false;
}

bool extra_set(lua_State* L, ContactHandle& h, const std::string& key, int idx) {
  const ContactRef r = locate(L, h);
  auto& G = h.lm->model->group(r.model);
  const auto& fs = G.fields();
  for (std::size_t k = 0; k < fs.size(); ++k)
    if (fs[k].name == key) {
      const bool vec = fs[k].kind == FieldKind::Vector;
      const NamedValue nv = vec ? NamedValue(key, check_vec3(L, idx, key)) : NamedValue(key, check_number(L, idx, key));
      const auto pv = validate_values(r.model, {nv});
      G.set(r.index, pv[0].field, pv[0].v);
      return true;
    }
  return false;
}

std::vector<std::string> extra_names(lua_State* L, ContactHandle& h) {
  std::vector<std::string> out;
  const ContactRef r = locate(L, h);
  for (const auto& f : h.lm->model->group(r.model).fields()) out.emplace_back(f.name);
  return out;
}

int c_exists(lua_State* L) {
  ContactHandle& h = self(L);
  Model& m = *h.lm->model;
  bool found = false;
  for (std::uint8_t g = 0; g < m.model_count() && !found; ++g)
    for (std::uint32_t i = 0; i < m.group(g).size() && !found; ++i) {
      const ContactCommon& c = m.group(g).common[i];
      found = c.type == h.type && c.id1 == h.id1 && c.piece2 == h.piece2;
    }
  lua_pushboolean(L, found);
  return 1;
}

// contact:element(k) -> {state, fn, fs, ...}: element k (1-based) of a flat joint.
int c_element(lua_State* L) {
  ContactHandle& h = self(L);
  const ContactRef r = locate(L, h);
  const auto& G = h.lm->model->group(r.model);
  const std::size_t n = G.element_count(r.index);
  const std::int64_t k = check_integer(L, 2, "contact:element: index");
  if (n == 0) raise(L, "contact:element: a " + std::string(G.name()) + " contact has no elements");
  if (k < 1 || std::size_t(k) > n)
    raise(L, "contact:element: index " + std::to_string(k) + " out of range 1.." + std::to_string(n));
  const auto& fs = G.element_fields();
  lua_createtable(L, 0, int(fs.size()));
  for (std::size_t j = 0; j < fs.size(); ++j) {
    const Vec3 v = G.get_derived_element(r.index, std::size_t(k - 1), j, h.lm->model->balls);
    if (fs[j].kind == FieldKind::Vector) push_vec3(L, v);
    else if (fs[j].kind == FieldKind::Int) lua_pushinteger(L, lua_Integer(v[0]));
    else lua_pushnumber(L, v[0]);
    lua_setfield(L, -2, std::string(fs[j].name).c_str());
  }
  return 1;
}

// contact:bond() / contact:unbond(): one contact, as m:bond / m:unbond do for a selection.
int bond_one(lua_State* L, bool on) {
  ContactHandle& h = self(L);
  const ContactRef r = locate(L, h);
  auto& G = h.lm->model->group(r.model);
  if (!G.can_bond()) raise(L, "contact:" + std::string(on ? "bond" : "unbond") + ": a " + std::string(G.name()) + " contact has no bond");
  if (on) G.bond(r.index);
  else G.unbond(r.index);
  h.lm->model->geometry_changed();  // forces are stale
  return 0;
}
int c_bond(lua_State* L) { return bond_one(L, true); }
int c_unbond(lua_State* L) { return bond_one(L, false); }

int c_element_count(lua_State* L) {
  ContactHandle& h = self(L);
  const ContactRef r = locate(L, h);
  lua_pushinteger(L, lua_Integer(h.lm->model->group(r.model).element_count(r.index)));
  return 1;
}

int c_tostring(lua_State* L) {
  ContactHandle& h = self(L);
  if (h.type == ContactType::BallBall)
    lua_pushfstring(L, "contact ball-ball %d-%d", int(h.id1), int(h.piece2));
  else
    lua_pushfstring(L, "contact ball-facet %d-wall %d facet %d", int(h.id1), int(key_wall(h.piece2)),
                    int(key_facet(h.piece2)) + 1);
  return 1;
}

// ---------------------------------------------------------------- assignment

// Reads the option table of contact_model / contact_rule: reserved keys, then every other
// key is a property of the chosen model.
struct RuleArgs {
  std::string name, model;
  int type = -1;
  GroupMask g1 = 0, g2 = 0;
  double gap = 0;
  std::vector<NamedValue> values;
};

RuleArgs read_rule(lua_State* L, Model& m, const char* fn, bool is_rule) {
  check_table(L, 2, fn);
  RuleArgs a;
  a.model = req_string(L, 2, "model", fn);
  model_index(a.model);  // unknown model: error with close matches
  a.type = parse_type(L, opt_string(L, 2, "type", "any"), fn, true);
  a.gap = opt_finite(L, 2, "gap", 0);
  a.name = opt_string(L, 2, "name", "");
  if (get_field(L, 2, "groups")) {
    if (!is_rule) raise(L, std::string(fn) + ": groups belong to rules (use model:contact_rule)");
    const int gi = lua_gettop(L);
    if (lua_type(L, gi) == LUA_TSTRING) {
      a.g1 = m.group_names.mask(lua_tostring(L, gi));
    } else {
      if (lua_type(L, gi) != LUA_TTABLE || lua_rawlen(L, gi) < 1 || lua_rawlen(L, gi) > 2)
        type_error(L, "groups", "a group name or {group1, group2}", gi);
      lua_rawgeti(L, gi, 1);
      a.g1 = m.group_names.mask(check_string(L, -1, "groups[1]"));
      lua_pop(L, 1);
      if (lua_rawlen(L, gi) == 2) {
        lua_rawgeti(L, gi, 2);
        a.g2 = m.group_names.mask(check_string(L, -1, "groups[2]"));
        lua_pop(L, 1);
      }
    }
    lua_pop(L, 1);
  }
  static const std::vector<std::string> reserved = {"model", "type", "gap", "name", "groups"};
  lua_pushnil(L);
  while (lua_next(L, 2)) {
    if (lua_type(L, -2) != LUA_TSTRING) raise(L, std::string(fn) + ": options must be named (key = value)");
    const std::string key = lua_tostring(L, -2);
    if (std::find(reserved.begin(), reserved.end(), key) == reserved.end()) {
      if (lua_type(L, -1) == LUA_TNUMBER) a.values.emplace_back(key, check_finite(L, -1, key));
      else if (lua_type(L, -1) == LUA_TTABLE) a.values.emplace_back(key, check_vec3(L, -1, key));
      else {
        field_index(model_index(a.model), key);  // an unknown key is reported as such first
        type_error(L, key, "a number or a vector", -1);
      }
    }
    lua_pop(L, 1);
  }
  // Keep the user's order out of the result: sort by name so rules do not depend on
  // table traversal order.
  std::sort(a.values.begin(), a.values.end(), [](const auto& x, const auto& y) { return x.name < y.name; });
  return a;
}

int m_contact_model(lua_State* L) {
  LuaModel& lm = check_model(L, 1);
  RuleArgs a = read_rule(L, *lm.model, "model:contact_model", false);
  for (int t = 0; t < kContactTypes; ++t)
    if (a.type < 0 || a.type == t) lm.model->assignment.set_default(ContactType(t), a.model, a.values, a.gap);
  lm.model->rules_changed();
  return 0;
}

int m_contact_rule(lua_State* L) {
  LuaModel& lm = check_model(L, 1);
  RuleArgs a = read_rule(L, *lm.model, "model:contact_rule", true);
  if (a.name.empty()) a.name = "rule " + std::to_string(lm.model->assignment.rules().size() + 1);
  lm.model->assignment.add_rule(
      lm.model->assignment.make_rule(a.name, a.type, a.g1, a.g2, a.model, a.values, a.gap));
  lm.model->rules_changed();
  return 0;
}

int m_contact_rules_clear(lua_State* L) {
  LuaModel& lm = check_model(L, 1);
  lm.model->assignment.clear_rules();
  lm.model->rules_changed();
  return 0;
}

int m_contact_apply(lua_State* L) {
  LuaModel& lm = check_model(L, 1);
  lm.model->reassign_contacts();
  lua_pushinteger(L, lua_Integer(lm.model->contact_count()));
  return 1;
}

// m:contacts{type = ..., model = ...} -> {contact, ...}
int m_contacts(lua_State* L) {
  LuaModel& lm = check_model(L, 1);
  int type = -1;
  int model = -1;
  if (!lua_isnoneornil(L, 2)) {
    check_keys(L, 2, "model:contacts", {"type", "model"});
    type = parse_type(L, opt_string(L, 2, "type", "any"), "model:contacts", true);
    const std::string mn = opt_string(L, 2, "model", "");
    if (!mn.empty()) model = model_index(mn);
  }
  Model& m = *lm.model;
  lua_newtable(L);
  lua_Integer n = 0;
  for (std::uint8_t g = 0; g < m.model_count(); ++g) {
    if (model >= 0 && g != model) continue;
    for (std::uint32_t i = 0; i < m.group(g).size(); ++i) {
      if (type >= 0 && int(m.group(g).common[i].type) != type) continue;
      push_contact(L, 1, g, i);
      lua_rawseti(L, -2, ++n);
    }
  }
  return 1;
}

// The option table of m:bond / m:unbond: gap = {lo, hi}, range, type.
BondSelection read_selection(lua_State* L, const char* fn, double default_hi, int& range_top) {
  BondSelection sel;
  sel.gap_hi = default_hi;
  if (lua_isnoneornil(L, 2)) return sel;
  check_keys(L, 2, fn, {"gap", "range", "type"});
  if (get_field(L, 2, "gap")) {
    const int gi = lua_gettop(L);
    if (lua_type(L, gi) != LUA_TTABLE || lua_rawlen(L, gi) != 2) type_error(L, "gap", "an interval {lo, hi}", gi);
    lua_rawgeti(L, gi, 1);
    sel.gap_lo = check_number(L, -1, "gap[1]");
    lua_rawgeti(L, gi, 2);
    sel.gap_hi = check_number(L, -1, "gap[2]");
    lua_pop(L, 3);
    if (std::isnan(sel.gap_lo) || std::isnan(sel.gap_hi) || sel.gap_lo > sel.gap_hi)
      raise(L, std::string(fn) + ": gap must be an interval {lo, hi} with lo <= hi");
  }
  sel.type = parse_type(L, opt_string(L, 2, "type", "any"), fn, true);
  range_top = lua_gettop(L);
  return sel;
}

// m:bond{[gap = {-inf, 0}, range, type]} -> n
int m_bond(lua_State* L) {
  LuaModel& lm = check_model(L, 1);
  int top = 0;
  BondSelection sel = read_selection(L, "model:bond", 0, top);
  std::shared_ptr<const Range> r;
  if (!lua_isnoneornil(L, 2) && get_field(L, 2, "range")) r = opt_range(L, -1, 1);
  sel.range = r.get();
  lua_pushinteger(L, lua_Integer(lm.model->bond(sel)));
  return 1;
}

// m:unbond{[gap = {lo, hi}, range, type]} -> n (every bond when no gap is given)
int m_unbond(lua_State* L) {
  LuaModel& lm = check_model(L, 1);
  int top = 0;
  BondSelection sel = read_selection(L, "model:unbond", kInf, top);
  std::shared_ptr<const Range> r;
  if (!lua_isnoneornil(L, 2) && get_field(L, 2, "range")) r = opt_range(L, -1, 1);
  sel.range = r.get();
  lua_pushinteger(L, lua_Integer(lm.model->unbond(sel)));
  return 1;
}

// m:scatter{model = name, property = p, uniform = fraction | sd = s [, range]} -> n
int m_scatter(lua_State* L) {
  LuaModel& lm = check_model(L, 1);
  const char* fn = "model:scatter";
  check_keys(L, 2, fn, {"model", "property", "uniform", "sd", "range"});
  const std::string model = req_string(L, 2, "model", fn), prop = req_string(L, 2, "property", fn);
  Scatter d;
  const bool u = get_field(L, 2, "uniform");
  if (u) lua_pop(L, 1);
  const bool g = get_field(L, 2, "sd");
  if (g) lua_pop(L, 1);
  if (u == g) raise(L, std::string(fn) + ": give exactly one of 'uniform' (a fraction) or 'sd' (a standard deviation)");
  d.kind = u ? Scatter::Uniform : Scatter::Gaussian;
  d.width = req_finite(L, 2, u ? "uniform" : "sd", fn);
  std::shared_ptr<const Range> r;
  if (get_field(L, 2, "range")) r = opt_range(L, -1, 1);
  lua_pushinteger(L, lua_Integer(lm.model->scatter(model, prop, d, r.get())));
  return 1;
}

void push_crack(lua_State* L, const Crack& c, std::size_t index) {
  lua_createtable(L, 0, 12);
  lua_pushinteger(L, lua_Integer(index) + 1);
  lua_setfield(L, -2, "index");
  set_number(L, "time", c.time);
  set_integer(L, "step", std::int64_t(c.step));
  set_vec3(L, "pos", c.pos);
  set_vec3(L, "normal", c.normal);
  set_number(L, "size", c.size);
  lua_pushstring(L, c.mode == Crack::Tension ? "tension" : "shear");
  lua_setfield(L, -2, "mode");
  lua_pushstring(L, type_label(c.type));
  lua_setfield(L, -2, "type");
  set_integer(L, "ball1", std::int64_t(c.ball1));
  if (c.type == ContactType::BallBall) {
    set_integer(L, "ball2", std::int64_t(c.piece2));
  } else {
    set_integer(L, "wall", std::int64_t(key_wall(c.piece2)));
    lua_pushinteger(L, lua_Integer(key_facet(c.piece2)) + 1);
    lua_setfield(L, -2, "facet");
  }
  if (c.element >= 0) {
    lua_pushinteger(L, c.element + 1);
    lua_setfield(L, -2, "element");
  }
  const auto name = contact_models()[c.model].name;
  lua_pushlstring(L, name.data(), name.size());
  lua_setfield(L, -2, "model");
  set_number(L, "energy", c.energy);
}

// m:cracks{[mode = "tension" | "shear", range (geometric, by crack position), from = t0, to = t1]}
int m_cracks(lua_State* L) {
  LuaModel& lm = check_model(L, 1);
  const char* fn = "model:cracks";
  int mode = 0;
  double t0 = -kInf, t1 = kInf;
  std::shared_ptr<const Range> r;
  if (!lua_isnoneornil(L, 2)) {
    check_keys(L, 2, fn, {"mode", "range", "from", "to"});
    const std::string ms = opt_string(L, 2, "mode", "");
    if (ms == "tension") mode = Crack::Tension;
    else if (ms == "shear") mode = Crack::Shear;
    else if (!ms.empty()) raise(L, std::string(fn) + ": mode must be \"tension\" or \"shear\", got \"" + ms + "\"");
    t0 = opt_number(L, 2, "from", t0);
    t1 = opt_number(L, 2, "to", t1);
    if (get_field(L, 2, "range")) {
      r = opt_range(L, -1, 1);
      if (r && !r->geometric()) raise(L, std::string(fn) + ": the range must be geometric (cracks have no groups)");
    }
  }
  const auto& cs = lm.model->cracks;
  lua_newtable(L);
  lua_Integer n = 0;
  for (std::size_t i = 0; i < cs.size(); ++i) {
    const Crack& c = cs[i];
    if ((mode && c.mode != mode) || c.time < t0 || c.time > t1 || (r && !r->contains(c.pos))) continue;
    push_crack(L, c, i);
    lua_rawseti(L, -2, ++n);
  }
  return 1;
}

int t_contact_models(lua_State* L) {
  lua_newtable(L);
  lua_Integer n = 0;
  for (const auto& e : contact_models()) {
    lua_pushlstring(L, e.name.data(), e.name.size());
    lua_rawseti(L, -2, ++n);
  }
  return 1;
}

}  // namespace

const std::vector<Method> kContactMethods = {
    {"exists", guarded<c_exists>, "contact:exists() -> boolean", "False once the contact was deleted."},
    {"element", guarded<c_element>, "contact:element(k) -> {state, fn, fs, gap, slip}",
     "Element k (1-based, annulus-major) of a flat joint: state 0 unbonded, 1 broken in tension, 2 broken "
     "in shear, 3 bonded; normal force (tension positive), shear force in the interface frame (x along fj_t1, y "
     "along n x fj_t1), gap at the centroid, slip."},
    {"bond", guarded<c_bond>, "contact:bond()", "Installs the bond of this contact (unloaded), as m:bond does."},
    {"unbond", guarded<c_unbond>, "contact:unbond()",
     "Removes the bond of this contact (a flat joint becomes slit, or gapped with fj_gap0 > 0)."},
    {"element_count", guarded<c_element_count>, "contact:element_count() -> n", "Number of elements (0 for models without)."},
};

const std::vector<Method> kModelContactMethods = {
    {"contact_model", guarded<m_contact_model>,
     "m:contact_model{model = name [, type = \"ball-ball\" | \"ball-facet\" | \"any\", gap = 0, <property> = value ...]}",
     "Sets the default model and properties for new contacts of a type (both types when omitted). "
     "A positive gap creates contacts before the pieces touch."},
    {"contact_rule", guarded<m_contact_rule>,
     "m:contact_rule{model = name [, type, groups = {g1, g2}, gap = 0, name, <property> = value ...]}",
     "Appends a rule; the first matching rule (contact type, groups of the two pieces) beats the default."},
    {"contact_rules_clear", guarded<m_contact_rules_clear>, "m:contact_rules_clear()", "Removes every rule (defaults stay)."},
    {"contact_apply", guarded<m_contact_apply>, "m:contact_apply() -> n",
     "Re-creates the existing contacts with the model and properties their rules now give (fresh state: bonds are "
     "removed too, so bond again afterwards; rules added later apply to new contacts without it)."},
    {"contacts", guarded<m_contacts>, "m:contacts{[type = ..., model = ...]} -> {contact, ...}", "Contacts, filtered."},
    {"bond", guarded<m_bond>, "m:bond{[gap = {-inf, 0}, range, type]} -> n",
     "Installs bonds at the contacts of bonded models (linearpbond) whose gap lies in the interval (and whose "
     "balls are in the range); the bond starts unloaded and the linear part switches to incremental mode at zero force. "
     "Contacts exist from their rule's creation gap, so give the rule a gap to bond near neighbours."},
    {"unbond", guarded<m_unbond>, "m:unbond{[gap = {lo, hi}, range, type]} -> n", "Removes bonds (all when no gap is given)."},
    {"scatter", guarded<m_scatter>, "m:scatter{model = name, property = p, uniform = fraction | sd = s [, range]} -> n",
     "Strength (or stiffness) scatter: redraws a property of each contact of the model around its current value, uniform "
     "within +- fraction or Gaussian with standard deviation s (redrawn while negative), from the model's seeded generator "
     "in a fixed contact order. A property the contacts read from others (a flat joint's fj_kn and fj_ks under fj_emod > "
     "0) is refused: scatter those."},
    {"cracks", guarded<m_cracks>, "m:cracks{[mode = \"tension\" | \"shear\", range, from = t0, to = t1]} -> {crack, ...}",
     "Crack records (one per bond failure): index, time, step, pos, normal, size, mode, type, ball1, ball2 or wall and facet, "
     "element (flat joints), model, energy."},
};

const std::vector<Method>& contact_module_functions() {
  static const std::vector<Method> f = {
      {"contact_models", guarded<t_contact_models>, "talus.contact_models() -> {name, ...}", "Names of the registered contact models."},
  };
  return f;
}

std::vector<std::array<const char*, 4>> contact_property_docs() { return property_docs(kContactProps); }

void push_contact(lua_State* L, int model_idx, std::uint8_t model, std::uint32_t index) {
  model_idx = lua_absindex(L, model_idx);
  LuaModel& lm = check_model(L, model_idx);
  const ContactCommon& c = lm.model->group(model).common[index];
  auto* h = new_handle<ContactHandle>(L, kContactT, model_idx);
  *h = ContactHandle{&lm, c.type, c.id1, c.piece2, model, index};
}

void open_contacts(lua_State* L) {
  static const TypeSpec<ContactHandle> spec{kContactT, "contact", &kContactMethods, &kContactProps,
                                            extra_get, extra_set, extra_names};
  register_handle_type(L, spec);
  luaL_getmetatable(L, kContactT);
  lua_pushcfunction(L, guarded<c_tostring>);
  lua_setfield(L, -2, "__tostring");
  lua_pop(L, 1);
}

}  // namespace talus::lua
