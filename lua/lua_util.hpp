#pragma once
// Small helpers shared by the bindings: argument checks that raise Lua errors naming the
// argument and the allowed range, table-key validation with "did you mean", vectors as
// Lua tables, and the guard that turns engine exceptions into Lua errors at the script
// line that caused them.
//
// Lua is linked as C++ (Debian's liblua5.4-c++), so lua_error unwinds with a C++
// exception and destructors of locals in binding functions run.
#include <lua.hpp>

#include <exception>
#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

#include "core/error.hpp"
#include "core/vec.hpp"

namespace talus::lua {

// Raises a Lua error whose message starts with the script position (file:line:).
[[noreturn]] void raise(lua_State* L, const std::string& msg);

// Wraps a binding so that a talus::Error (or any std::exception) becomes a Lua error.
template <lua_CFunction F>
int guarded(lua_State* L) {
  std::string msg;
  try {
    return F(L);
  } catch (const std::exception& e) {
    msg = e.what();
  }
  raise(L, msg);
}

// ---- arguments. `what` names the argument in messages ("radius", "argument 2").
double check_number(lua_State* L, int idx, std::string_view what);
double check_finite(lua_State* L, int idx, std::string_view what);
std::int64_t check_integer(lua_State* L, int idx, std::string_view what);
std::uint64_t check_count(lua_State* L, int idx, std::string_view what);  // integer >= 0
bool check_boolean(lua_State* L, int idx, std::string_view what);
std::string check_string(lua_State* L, int idx, std::string_view what);
// A vector: a table {x, y, z} (any table with numeric 1..3).
Vec3 check_vec3(lua_State* L, int idx, std::string_view what);
bool is_vec3(lua_State* L, int idx);
void check_function(lua_State* L, int idx, std::string_view what);
void push_vec3(lua_State* L, const Vec3& v);
// Set a field of the table on top of the stack.
void set_number(lua_State* L, const char* key, double v);
void set_integer(lua_State* L, const char* key, std::int64_t v);
void set_vec3(lua_State* L, const char* key, const Vec3& v);
// A type name for messages: "number", "string", "table", "ball", ...
std::string type_name(lua_State* L, int idx);
[[noreturn]] void type_error(lua_State* L, std::string_view what, std::string_view expected,
                             int idx);

// ---- option tables
// Raises an error for any string key of the table at idx that is not in `allowed`,
// naming the key, the function and the close matches.
void check_keys(lua_State* L, int idx, std::string_view function,
                std::initializer_list<std::string_view> allowed);
void check_keys(lua_State* L, int idx, std::string_view function,
                const std::vector<std::string>& allowed);
void check_table(lua_State* L, int idx, std::string_view function);
// Pushes field `key` of the table at idx; returns false (and pushes nothing) if nil.
bool get_field(lua_State* L, int idx, const char* key);
double opt_number(lua_State* L, int idx, const char* key, double def);
double opt_finite(lua_State* L, int idx, const char* key, double def);
std::int64_t opt_integer(lua_State* L, int idx, const char* key, std::int64_t def);
bool opt_boolean(lua_State* L, int idx, const char* key, bool def);
std::string opt_string(lua_State* L, int idx, const char* key, std::string def);
Vec3 opt_vec3(lua_State* L, int idx, const char* key, const Vec3& def);
double req_finite(lua_State* L, int idx, const char* key, std::string_view function);
Vec3 req_vec3(lua_State* L, int idx, const char* key, std::string_view function);
std::string req_string(lua_State* L, int idx, const char* key, std::string_view function);
// A flat array of numbers (a Lua sequence), read without a Lua call per element.
std::vector<double> check_numbers(lua_State* L, int idx, std::string_view what);
void push_numbers(lua_State* L, const double* v, std::size_t n);

// ---- userdata with a kept-alive owner
// Allocates a userdata of type T with metatable `tname` and stores the value at
// `owner_idx` (the model) as its user value, so the owner lives as long as the handle.
template <class T>
T* new_handle(lua_State* L, const char* tname, int owner_idx) {
  owner_idx = lua_absindex(L, owner_idx);
  void* p = lua_newuserdatauv(L, sizeof(T), 1);
  luaL_setmetatable(L, tname);
  lua_pushvalue(L, owner_idx);
  lua_setiuservalue(L, -2, 1);
  return static_cast<T*>(p);
}
// The userdata of type `tname` at idx, or an error naming the argument.
void* check_udata(lua_State* L, int idx, const char* tname, std::string_view what);

}  // namespace talus::lua
