#pragma once
// The metatable machinery of handle types (ball, wall, contact, model): `obj.name` finds a
// method, then a declared property, then the type's extra fields (a contact's model
// properties); `obj.name = v` sets a writable property. Anything else is an error that
// names the key and the close matches.
#include <string>
#include <string_view>
#include <vector>

#include "bindings.hpp"
#include "core/suggest.hpp"
#include "lua_util.hpp"

namespace talus::lua {

template <class H>
struct TypeSpec {
  const char* tname;
  const char* what;  // "ball", "wall", ...
  const std::vector<Method>* methods;
  const std::vector<Property<H>>* props;
  // Extra fields: push and return true if `key` is one; set returns true if it handled it.
  bool (*extra_get)(lua_State* L, H& h, const std::string& key) = nullptr;
  bool (*extra_set)(lua_State* L, H& h, const std::string& key, int idx) = nullptr;
  std::vector<std::string> (*extra_names)(lua_State* L, H& h) = nullptr;
};

template <class H>
std::vector<std::string> all_names(lua_State* L, const TypeSpec<H>& s, H& h) {
  std::vector<std::string> names;
  for (const auto& m : *s.methods) names.emplace_back(m.name);
  for (const auto& p : *s.props) names.emplace_back(p.name);
  if (s.extra_names)
    for (auto& n : s.extra_names(L, h)) names.push_back(std::move(n));
  return names;
}

template <class H>
[[noreturn]] void unknown_key(lua_State* L, const TypeSpec<H>& s, H& h, const std::string& key) {
  std::string msg;
  try {
    throw_unknown("property or method", key, s.what, all_names(L, s, h));
  } catch (const Error& e) {
    msg = e.what();
  }
  raise(L, msg);
}

template <class H>
int handle_index(lua_State* L) {
  const auto& s = *static_cast<const TypeSpec<H>*>(lua_touserdata(L, lua_upvalueindex(1)));
  H& h = *static_cast<H*>(check_udata(L, 1, s.tname, s.what));
  if (lua_type(L, 2) != LUA_TSTRING) {
    raise(L, std::string(s.what) + ": index with a name, got " + type_name(L, 2));
  }
  lua_pushvalue(L, 2);
  if (lua_rawget(L, lua_upvalueindex(2)) != LUA_TNIL) return 1;  // a method
  lua_pop(L, 1);
  lua_pushvalue(L, 2);
  if (lua_rawget(L, lua_upvalueindex(3)) == LUA_TNUMBER) {  // a property
    const auto k = std::size_t(lua_tointeger(L, -1));
    lua_pop(L, 1);
    (*s.props)[k].get(L, h);
    return 1;
  }
  lua_pop(L, 1);
  const std::string key = lua_tostring(L, 2);
  if (s.extra_get && s.extra_get(L, h, key)) return 1;
  unknown_key(L, s, h, key);
}

template <class H>
int handle_newindex(lua_State* L) {
  const auto& s = *static_cast<const TypeSpec<H>*>(lua_touserdata(L, lua_upvalueindex(1)));
  H& h = *static_cast<H*>(check_udata(L, 1, s.tname, s.what));
  if (lua_type(L, 2) != LUA_TSTRING)
    raise(L, std::string(s.what) + ": index with a name, got " + type_name(L, 2));
  const std::string key = lua_tostring(L, 2);
  lua_pushvalue(L, 2);
  if (lua_rawget(L, lua_upvalueindex(3)) == LUA_TNUMBER) {
    const auto& p = (*s.props)[std::size_t(lua_tointeger(L, -1))];
    lua_pop(L, 1);
    if (!p.set) raise(L, std::string(s.what) + ": property '" + key + "' is read-only");
    p.set(L, h, 3);
    return 0;
  }
  lua_pop(L, 1);
  if (s.extra_set && s.extra_set(L, h, key, 3)) return 0;
  for (const auto& m : *s.methods)
    if (key == m.name) raise(L, std::string(s.what) + ": '" + key + "' is a method, not a property");
  unknown_key(L, s, h, key);
}

// Creates the metatable `s.tname` (with __name) and fills __index and __newindex.
// `s` must outlive the Lua state (a static).
template <class H>
void register_handle_type(lua_State* L, const TypeSpec<H>& s) {
  luaL_newmetatable(L, s.tname);
  const int mt = lua_gettop(L);
  lua_pushlightuserdata(L, const_cast<TypeSpec<H>*>(&s));
  lua_newtable(L);  // methods
  for (const auto& m : *s.methods) {
    lua_pushcfunction(L, m.fn);
    lua_setfield(L, -2, m.name);
  }
  lua_newtable(L);  // property name -> index
  for (std::size_t k = 0; k < s.props->size(); ++k) {
    // obj.name finds a method first: a property named like a method could never be read.
    for (const auto& m : *s.methods)
      if (std::string_view(m.name) == (*s.props)[k].name)
        luaL_error(L, "talus: %s property '%s' has the name of a method", s.what, m.name);
    lua_pushinteger(L, lua_Integer(k));
    lua_setfield(L, -2, (*s.props)[k].name);
  }
  lua_pushvalue(L, -3);
  lua_pushvalue(L, -3);
  lua_pushvalue(L, -3);
  lua_pushcclosure(L, guarded<handle_newindex<H>>, 3);
  lua_setfield(L, mt, "__newindex");
  lua_pushcclosure(L, guarded<handle_index<H>>, 3);
  lua_setfield(L, mt, "__index");
  lua_settop(L, mt - 1);
}

template <class H>
std::vector<std::array<const char*, 4>> property_docs(const std::vector<Property<H>>& props) {
  std::vector<std::array<const char*, 4>> out;
  for (const auto& p : props) out.push_back({p.name, p.unit, p.set ? "read/write" : "read-only", p.doc});
  return out;
}

}  // namespace talus::lua
