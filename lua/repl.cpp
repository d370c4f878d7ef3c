// The interactive REPL: line editing and history (libedit), multi-line input (a chunk
// that is incomplete waits for more lines), expressions printed, help() at hand. With
// standard input not a terminal it reads lines plainly, so it can be driven by a script.
#include <editline/readline.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <string>

#include "runtime.hpp"

namespace talus::lua {

namespace {

bool incomplete(lua_State* L, int status) {
  if (status != LUA_ERRSYNTAX) return false;
  std::size_t n = 0;
  const char* msg = lua_tolstring(L, -1, &n);
  const char* eof = "<eof>";
  return n >= std::strlen(eof) && std::strcmp(msg + n - std::strlen(eof), eof) == 0;
}

// Compiles the buffer as an expression (to print its value) or else as statements.
int compile(lua_State* L, const std::string& buf) {
  const std::string ret = "return " + buf + ";";
  if (luaL_loadbuffer(L, ret.data(), ret.size(), "=stdin") == LUA_OK) return LUA_OK;
  lua_pop(L, 1);
  return luaL_loadbuffer(L, buf.data(), buf.size(), "=stdin");
}

void print_results(lua_State* L, int base) {
  const int n = lua_gettop(L) - base;
  if (n == 0) return;
  lua_getglobal(L, "talus");
  lua_getfield(L, -1, "repr");
  lua_remove(L, -2);
  std::string line;
  for (int i = 1; i <= n; ++i) {
    lua_pushvalue(L, -1);
    lua_pushvalue(L, base + i);
    if (lua_pcall(L, 1, 1, 0) != LUA_OK) {
      lua_pop(L, 1);
      if (i > 1) line += '\t';
      line += luaL_tolstring(L, base + i, nullptr);
      lua_pop(L, 1);
      continue;
    }
    if (i > 1) line += '\t';
    line += lua_tostring(L, -1);
    lua_pop(L, 1);
  }
  lua_pop(L, 1);
  std::printf("%s\n", line.c_str());
  std::fflush(stdout);
}

class LineSource {
 public:
  LineSource() : tty_(isatty(0)) {
    if (tty_) {
      if (const char* h = std::getenv("HOME")) hist_ = std::string(h) + "/.talus_history";
      read_history(hist_.c_str());
    }
  }
  ~LineSource() {
    if (tty_ && !hist_.empty()) write_history(hist_.c_str());
  }
  bool tty() const { return tty_; }
  bool get(const char* prompt, std::string& out) {
    if (!tty_) return static_cast<bool>(std::getline(std::cin, out));
    char* s = readline(prompt);
    if (!s) return false;
    out = s;
    if (*s) add_history(s);
    std::free(s);
    return true;
  }

 private:
  bool tty_;
  std::string hist_;
};

}  // namespace

int run_repl(const RunOptions& opt) {
  lua_State* L = new_state(opt);
  if (luaL_dostring(L, "talus = require 'talus'; help = talus.help") != LUA_OK) {
    std::fprintf(stderr, "talus: %s\n", lua_tostring(L, -1));
    lua_close(L);
    return 1;
  }
  LineSource in;
  if (in.tty())
    std::printf("Talus %s (Lua 5.4). help() lists what there is; help(x) explains x. Ctrl-D quits.\n", TALUS_VERSION);
  std::string line;
  while (in.get("> ", line)) {
    std::string buf = line;
    int status;
    while (true) {
      status = compile(L, buf);
      if (!incomplete(L, status)) break;
      lua_pop(L, 1);
      if (!in.get(">> ", line)) {
        status = -1;
        break;
      }
      buf += "\n" + line;
    }
    if (status == -1) break;
    if (status != LUA_OK) {
      std::fprintf(stderr, "%s\n", lua_tostring(L, -1));
      lua_pop(L, 1);
      continue;
    }
    const int base = lua_gettop(L) - 1;
    if (pcall_traceback(L, 0, LUA_MULTRET) != LUA_OK) {
      std::fprintf(stderr, "%s\n", lua_tostring(L, -1));
      lua_settop(L, base);
      continue;
    }
    print_results(L, base);
    lua_settop(L, base);
  }
  if (in.tty()) std::printf("\n");
  lua_close(L);
  return 0;
}

}  // namespace talus::lua
