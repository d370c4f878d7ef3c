// The `talus` command:
//   talus run FILE.lua [name=value ...] [--threads N] [--out DIR]   run a scenario
//   talus test [PATH ...] [--threads N]                             run Lua test files
//   talus                                                           the REPL
//   talus --version
#include <omp.h>

#include <cstdio>
#include <cstring>
#include <string>
#include <vector>
#ifdef __GLIBC__  // (defined by the C++ headers above)
#include <malloc.h>
#endif

#include "runtime.hpp"

namespace {

int usage(FILE* f) {
  std::fprintf(f,
               "usage: talus run FILE.lua [name=value ...] [--threads N] [--out DIR]\n"
               "       talus test [PATH ...] [--threads N]\n"
               "       talus [--threads N]          (interactive REPL)\n"
               "       talus --version\n");
  return f == stdout ? 0 : 2;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace talus::lua;
  // Arrays over 128 KiB get their own pages and give them back when freed. glibc would
  // otherwise raise that threshold after the first large free (up to 32 MiB) and keep
  // later arrays of a restore or a rebuild in its heap, where freed space stays resident:
  // some 80 bytes a grain on the CF 3 flat-joint core (docs/performance.md).
#ifdef __GLIBC__
  mallopt(M_MMAP_THRESHOLD, 128 * 1024);
#endif
  std::vector<std::string> args(argv + 1, argv + argc);
  if (!args.empty() && (args[0] == "--version" || args[0] == "version")) {
    std::printf("talus %s\n", TALUS_VERSION);
    return 0;
  }
  if (!args.empty() && (args[0] == "--help" || args[0] == "-h")) return usage(stdout);
  std::string command = "repl";
  if (!args.empty() && (args[0] == "run" || args[0] == "test")) {
    command = args[0];
    args.erase(args.begin());
  }
  RunOptions opt;
  std::vector<std::string> rest;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--threads" || a == "--out") {
      if (i + 1 >= args.size()) {
        std::fprintf(stderr, "talus: %s needs a value\n", a.c_str());
        return 2;
      }
      const std::string v = args[++i];
      if (a == "--out") {
        opt.out_dir = v;
      } else {
        char* end = nullptr;
        const long n = std::strtol(v.c_str(), &end, 10);
        if (*end || n < 1) {
          std::fprintf(stderr, "talus: --threads needs a whole number >= 1, got '%s'\n", v.c_str());
          return 2;
        }
        omp_set_num_threads(int(n));
      }
    } else if (a.rfind("--", 0) == 0) {
      std::fprintf(stderr, "talus: unknown option '%s'\n", a.c_str());
      return usage(stderr);
    } else {
      rest.push_back(a);
    }
  }
  if (command == "test") return run_tests(rest, opt);
  if (command == "repl") {
    if (!rest.empty()) {
      std::fprintf(stderr, "talus: unexpected '%s' (to run a file: talus run FILE.lua)\n", rest[0].c_str());
      return usage(stderr);
    }
    return run_repl(opt);
  }
  if (rest.empty()) {
    std::fprintf(stderr, "talus run: no scenario file given\n");
    return usage(stderr);
  }
  opt.script = rest[0];
  for (std::size_t i = 1; i < rest.size(); ++i) {
    const auto eq = rest[i].find('=');
    if (eq == std::string::npos || eq == 0) {
      std::fprintf(stderr, "talus run: parameters are name=value, got '%s'\n", rest[i].c_str());
      return 2;
    }
    opt.params[rest[i].substr(0, eq)] = rest[i].substr(eq + 1);
  }
  lua_State* L = new_state(opt);
  const bool ok = run_file(L, opt.script, opt);
  lua_close(L);
  return ok ? 0 : 1;
}
