#include "lua_util.hpp"

#include <cmath>

#include "core/suggest.hpp"

namespace talus::lua {

void raise(lua_State* L, const std::string& msg) {
  luaL_where(L, 1);
  lua_pushlstring(L, msg.data(), msg.size());
  lua_concat(L, 2);
  lua_error(L);
  std::terminate();  // lua_error does not return
}

std::string type_name(lua_State* L, int idx) {
  if (luaL_getmetafield(L, idx, "__name") == LUA_TSTRING) {
    std::string n = lua_tostring(L, -1);
    lua_pop(L, 1);
    if (n.rfind("talus.", 0) == 0) n = n.substr(6);
    return n;
  }
  if (lua_type(L, idx) != LUA_TNIL && luaL_getmetafield(L, idx, "__name") != LUA_TNIL)
    lua_pop(L, 1);
  return luaL_typename(L, idx);
}

void type_error(lua_State* L, std::string_view what, std::string_view expected, int idx) {
  raise(L, std::string(what) + ": expected " + std::string(expected) + ", got " +
               type_name(L, idx));
}

double check_number(lua_State* L, int idx, std::string_view what) {
  int ok = 0;
  const double v = lua_tonumberx(L, idx, &ok);
  if (!ok || lua_type(L, idx) != LUA_TNUMBER) type_error(L, what, "a number", idx);
  return v;
}

double check_finite(lua_State* L, int idx, std::string_view what) {
  const double v = check_number(L, idx, what);
  if (!std::isfinite(v))
    raise(L, std::string(what) + ": expected a finite number, got " + format_value(v));
  return v;
}

std::int64_t check_integer(lua_State* L, int idx, std::string_view what) {
  int ok = 0;
  const lua_Integer v = lua_tointegerx(L, idx, &ok);
  if (!ok || lua_type(L, idx) != LUA_TNUMBER) {
    if (lua_type(L, idx) == LUA_TNUMBER)
      raise(L, std::string(what) + ": expected a whole number, got " +
                   format_value(lua_tonumber(L, idx)));
    type_error(L, what, "a whole number", idx);
  }
  return v;
}

std::uint64_t check_count(lua_State* L, int idx, std::string_view what) {
  const std::int64_t v = check_integer(L, idx, what);
  if (v < 0) raise(L, std::string(what) + ": expected a count >= 0, got " + std::to_string(v));
  return std::uint64_t(v);
}

bool check_boolean(lua_State* L, int idx, std::string_view what) {
  if (lua_type(L, idx) != LUA_TBOOLEAN) type_error(L, what, "true or false", idx);
  return lua_toboolean(L, idx);
}

std::string check_string(lua_State* L, int idx, std::string_view what) {
  if (lua_type(L, idx) != LUA_TSTRING) type_error(L, what, "a string", idx);
  std::size_t n = 0;
  const char* s = lua_tolstring(L, idx, &n);
  return std::string(s, n);
}

bool is_vec3(lua_State* L, int idx) {
  if (lua_type(L, idx) != LUA_TTABLE || lua_rawlen(L, idx) != 3) return false;
  for (int k = 1; k <= 3; ++k) {
    const bool num = lua_rawgeti(L, idx, k) == LUA_TNUMBER;
    lua_pop(L, 1);
    if (!num) return false;
  }
  return true;
}

Vec3 check_vec3(lua_State* L, int idx, std::string_view what) {
  idx = lua_absindex(L, idx);
  if (lua_type(L, idx) != LUA_TTABLE) type_error(L, what, "a vector {x, y, z}", idx);
  Vec3 v;
  for (int k = 1; k <= 3; ++k) {
    if (lua_rawgeti(L, idx, k) != LUA_TNUMBER)
      raise(L, std::string(what) + ": expected a vector {x, y, z}, component " +
                   std::to_string(k) + " is " + luaL_typename(L, -1));
    v[k - 1] = lua_tonumber(L, -1);
    lua_pop(L, 1);
  }
  if (lua_rawlen(L, idx) != 3)
    raise(L, std::string(what) + ": expected a vector of 3 components, got " +
                 std::to_string(lua_rawlen(L, idx)));
  if (!v.allFinite())
    raise(L, std::string(what) + ": expected finite components, got " + format_value(v));
  return v;
}

void check_function(lua_State* L, int idx, std::string_view what) {
  if (lua_type(L, idx) != LUA_TFUNCTION) type_error(L, what, "a function", idx);
}

void push_vec3(lua_State* L, const Vec3& v) {
  lua_createtable(L, 3, 0);
  for (int k = 0; k < 3; ++k) {
    lua_pushnumber(L, v[k]);
    lua_rawseti(L, -2, k + 1);
  }
  luaL_setmetatable(L, "talus.vec");
}

void set_number(lua_State* L, const char* key, double v) {
  lua_pushnumber(L, v);
  lua_setfield(L, -2, key);
}

void set_integer(lua_State* L, const char* key, std::int64_t v) {
  lua_pushinteger(L, lua_Integer(v));
  lua_setfield(L, -2, key);
}

void set_vec3(lua_State* L, const char* key, const Vec3& v) {
  push_vec3(L, v);
  lua_setfield(L, -2, key);
}

void check_table(lua_State* L, int idx, std::string_view function) {
  if (lua_type(L, idx) != LUA_TTABLE)
    type_error(L, std::string(function) + ": options", "a table {key = value, ...}", idx);
}

void check_keys(lua_State* L, int idx, std::string_view function,
                const std::vector<std::string>& allowed) {
  idx = lua_absindex(L, idx);
  check_table(L, idx, function);
  lua_pushnil(L);
  while (lua_next(L, idx)) {
    lua_pop(L, 1);
    if (lua_type(L, -1) != LUA_TSTRING) continue;  // array part: checked by the caller
    const std::string key = lua_tostring(L, -1);
    bool ok = false;
    for (const auto& a : allowed) ok = ok || a == key;
    if (!ok) {
      lua_pop(L, 1);
      std::string msg;
      try {
        throw_unknown("option", key, function, allowed);
      } catch (const Error& e) {
        msg = e.what();
      }
      raise(L, msg);
    }
  }
}

void check_keys(lua_State* L, int idx, std::string_view function,
                std::initializer_list<std::string_view> allowed) {
  check_keys(L, idx, function, std::vector<std::string>(allowed.begin(), allowed.end()));
}

bool get_field(lua_State* L, int idx, const char* key) {
  if (lua_getfield(L, idx, key) == LUA_TNIL) {
    lua_pop(L, 1);
    return false;
  }
  return true;
}

double opt_number(lua_State* L, int idx, const char* key, double def) {
  if (!get_field(L, idx, key)) return def;
  const double v = check_number(L, -1, key);
  lua_pop(L, 1);
  return v;
}

double opt_finite(lua_State* L, int idx, const char* key, double def) {
  if (!get_field(L, idx, key)) return def;
  const double v = check_finite(L, -1, key);
  lua_pop(L, 1);
  return v;
}

std::int64_t opt_integer(lua_State* L, int idx, const char* key, std::int64_t def) {
  if (!get_field(L, idx, key)) return def;
  const std::int64_t v = check_integer(L, -1, key);
  lua_pop(L, 1);
  return v;
}

bool opt_boolean(lua_State* L, int idx, const char* key, bool def) {
  if (!get_field(L, idx, key)) return def;
  const bool v = check_boolean(L, -1, key);
  lua_pop(L, 1);
  return v;
}

std::string opt_string(lua_State* L, int idx, const char* key, std::string def) {
  if (!get_field(L, idx, key)) return def;
  std::string v = check_string(L, -1, key);
  lua_pop(L, 1);
  return v;
}

Vec3 opt_vec3(lua_State* L, int idx, const char* key, const Vec3& def) {
  if (!get_field(L, idx, key)) return def;
  const Vec3 v = check_vec3(L, -1, key);
  lua_pop(L, 1);
  return v;
}

double req_finite(lua_State* L, int idx, const char* key, std::string_view function) {
  if (!get_field(L, idx, key))
    raise(L, std::string(function) + ": missing option '" + key + "' (a number)");
  const double v = check_finite(L, -1, key);
  lua_pop(L, 1);
  return v;
}

Vec3 req_vec3(lua_State* L, int idx, const char* key, std::string_view function) {
  if (!get_field(L, idx, key))
    raise(L, std::string(function) + ": missing option '" + key + "' (a vector {x, y, z})");
  const Vec3 v = check_vec3(L, -1, key);
  lua_pop(L, 1);
  return v;
}

std::string req_string(lua_State* L, int idx, const char* key, std::string_view function) {
  if (!get_field(L, idx, key))
    raise(L, std::string(function) + ": missing option '" + key + "' (a string)");
  std::string v = check_string(L, -1, key);
  lua_pop(L, 1);
  return v;
}

std::vector<double> check_numbers(lua_State* L, int idx, std::string_view what) {
  idx = lua_absindex(L, idx);
  if (lua_type(L, idx) != LUA_TTABLE) type_error(L, what, "an array of numbers", idx);
  const std::size_t n = lua_rawlen(L, idx);
  std::vector<double> out(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (lua_rawgeti(L, idx, lua_Integer(i + 1)) != LUA_TNUMBER)
      raise(L, std::string(what) + ": element " + std::to_string(i + 1) + " is " +
                   luaL_typename(L, -1) + ", expected a number");
    out[i] = lua_tonumber(L, -1);
    lua_pop(L, 1);
    if (!std::isfinite(out[i]))
      raise(L, std::string(what) + ": element " + std::to_string(i + 1) + " is " +
                   format_value(out[i]) + ", expected a finite number");
  }
  return out;
}

void push_numbers(lua_State* L, const double* v, std::size_t n) {
  lua_createtable(L, int(n), 0);
  for (std::size_t i = 0; i < n; ++i) {
    lua_pushnumber(L, v[i]);
    lua_rawseti(L, -2, lua_Integer(i + 1));
  }
}

void* check_udata(lua_State* L, int idx, const char* tname, std::string_view what) {
  void* p = luaL_testudata(L, idx, tname);
  if (!p) {
    std::string t = tname;
    if (t.rfind("talus.", 0) == 0) t = t.substr(6);
    type_error(L, what, "a " + t, idx);
  }
  return p;
}

}  // namespace talus::lua
