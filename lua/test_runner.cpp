// `talus test PATH...`: runs Lua test files (a directory means every test_*.lua below it),
// each in a fresh Lua state, and prints one line per test and `N passed, N failed`.
// The test API itself (test.case, test.near, ...) is stdlib/talus/test.lua.
#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "runtime.hpp"

namespace talus::lua {

namespace {

std::vector<std::string> expand(const std::vector<std::string>& paths) {
  std::vector<std::string> files;
  for (const auto& p : paths) {
    if (std::filesystem::is_directory(p)) {
      std::vector<std::string> found;
      for (const auto& e : std::filesystem::recursive_directory_iterator(p)) {
        const auto name = e.path().filename().string();
        if (e.is_regular_file() && name.rfind("test_", 0) == 0 && e.path().extension() == ".lua")
          found.push_back(e.path().string());
      }
      std::sort(found.begin(), found.end());
      files.insert(files.end(), found.begin(), found.end());
    } else {
      files.push_back(p);
    }
  }
  return files;
}

}  // namespace

int run_tests(const std::vector<std::string>& paths, const RunOptions& opt) {
  const auto files = expand(paths.empty() ? std::vector<std::string>{"tests"} : paths);
  long passed = 0, failed = 0;
  for (const auto& f : files) {
    RunOptions o = opt;
    o.script = f;
    lua_State* L = new_state(o);
    lua_getglobal(L, "require");
    lua_pushstring(L, "talus.test");
    if (pcall_traceback(L, 1, 1) != LUA_OK) {
      std::fprintf(stderr, "talus test: %s\n", lua_tostring(L, -1));
      lua_close(L);
      return 2;
    }
    lua_getfield(L, -1, "run_file");
    lua_pushstring(L, f.c_str());
    if (pcall_traceback(L, 1, 2) != LUA_OK) {
      std::printf("FAIL  %s\n      %s\n", f.c_str(), lua_tostring(L, -1));
      ++failed;
    } else {
      passed += lua_tointeger(L, -2);
      failed += lua_tointeger(L, -1);
    }
    lua_close(L);
  }
  std::printf("%ld passed, %ld failed\n", passed, failed);
  return failed == 0 && passed + failed > 0 ? 0 : 1;
}

}  // namespace talus::lua
