#include "runtime.hpp"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>

#include "bindings.hpp"

namespace talus::lua {

std::string stdlib_dir() {
  if (const char* e = std::getenv("TALUS_STDLIB"); e && *e) return e;
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const auto d = exe.parent_path().parent_path() / "stdlib";
    if (std::filesystem::exists(d / "talus" / "init.lua")) return d.string();
  }
  return TALUS_SOURCE_STDLIB;
}

void push_params(lua_State* L, const RunOptions& opt) {
  lua_createtable(L, 0, int(opt.params.size()));
  for (const auto& [k, v] : opt.params) {
    if (v == "true" || v == "false") {
      lua_pushboolean(L, v == "true");
    } else {
      lua_pushlstring(L, v.data(), v.size());
      if (lua_stringtonumber(L, v.c_str()) != 0) lua_remove(L, -2);
    }
    lua_setfield(L, -2, k.c_str());
  }
}

lua_State* new_state(const RunOptions& opt) {
  lua_State* L = luaL_newstate();
  if (!L) throw std::bad_alloc();
  luaL_openlibs(L);
  // package.path: the stdlib first, then Lua's defaults
  lua_getglobal(L, "package");
  const std::string dir = stdlib_dir();
  lua_getfield(L, -1, "path");
  const std::string path = dir + "/?.lua;" + dir + "/?/init.lua;" + lua_tostring(L, -1);
  lua_pop(L, 1);
  lua_pushstring(L, path.c_str());
  lua_setfield(L, -2, "path");
  lua_getfield(L, -1, "preload");
  lua_pushcfunction(L, luaopen_talus_core);
  lua_setfield(L, -2, "talus.core");
  lua_pop(L, 1);
  // what the stdlib reads of the run: package.loaded["talus.run"]
  lua_getfield(L, -1, "loaded");
  lua_createtable(L, 0, 3);
  lua_pushstring(L, opt.out_dir.c_str());
  lua_setfield(L, -2, "out_dir");
  lua_pushstring(L, opt.script.c_str());
  lua_setfield(L, -2, "script");
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  lua_pushstring(L, ec ? "talus" : exe.c_str());
  lua_setfield(L, -2, "executable");
  push_params(L, opt);
  lua_setfield(L, -2, "params");
  lua_setfield(L, -2, "talus.run");
  lua_pop(L, 2);
  return L;
}

int pcall_traceback(lua_State* L, int nargs, int nresults) {
  const int base = lua_gettop(L) - nargs;
  lua_pushcfunction(L, [](lua_State* S) -> int {
    const char* msg = lua_tostring(S, 1);
    if (!msg) msg = luaL_tolstring(S, 1, nullptr);
    // An error from a callback already carries the callback's traceback.
    if (std::strstr(msg, "\nstack traceback:")) {
      lua_pushstring(S, msg);
      return 1;
    }
    luaL_traceback(S, S, msg, 1);
    return 1;
  });
  lua_insert(L, base);
  const int rc = lua_pcall(L, nargs, nresults, base);
  lua_remove(L, base);
  return rc;
}

bool run_file(lua_State* L, const std::string& path, const RunOptions& opt) {
  if (luaL_loadfile(L, path.c_str()) != LUA_OK) {
    std::fprintf(stderr, "talus: %s\n", lua_tostring(L, -1));
    lua_pop(L, 1);
    return false;
  }
  push_params(L, opt);
  if (pcall_traceback(L, 1, 0) != LUA_OK) {
    std::fprintf(stderr, "talus: %s\n", lua_tostring(L, -1));
    lua_pop(L, 1);
    return false;
  }
  return true;
}

}  // namespace talus::lua
