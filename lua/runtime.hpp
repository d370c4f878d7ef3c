#pragma once
// A ready Lua state for Talus: standard libraries, `require "talus"` wired to the C
// bindings and the Lua stdlib, and the run options (output directory, parameters).
#include <lua.hpp>

#include <map>
#include <string>
#include <vector>

namespace talus::lua {

struct RunOptions {
  std::string out_dir = "out";
  std::map<std::string, std::string> params;  // name=value pairs from the command line
  std::string script;                         // the file being run ("" in the REPL)
};

// The stdlib directory: $TALUS_STDLIB, else <executable>/../stdlib, else the source tree's.
std::string stdlib_dir();
lua_State* new_state(const RunOptions& opt);
// Pushes the parameters as a table: numbers, true/false, or strings.
void push_params(lua_State* L, const RunOptions& opt);
// Runs a file as a chunk with the parameters as its argument (...). On error prints the
// message and traceback to stderr and returns false.
bool run_file(lua_State* L, const std::string& path, const RunOptions& opt);
// Calls the function below its nargs arguments with a traceback handler; returns the
// pcall status and leaves the error message (with traceback) on the stack on failure.
int pcall_traceback(lua_State* L, int nargs, int nresults);

int run_repl(const RunOptions& opt);
int run_tests(const std::vector<std::string>& paths, const RunOptions& opt);

}  // namespace talus::lua
