// The C part of `require "talus"` (loaded as talus.core by stdlib/talus/init.lua): every
// binding's registration, the module functions, and the declarations as data (_docs),
// from which help() and the generated reference are made.
#include <chrono>

#include "bindings.hpp"
#include "lua_util.hpp"
#include "runtime.hpp"

namespace talus::lua {


void call_protected(lua_State* L, int nargs, int nresults, const char* where) {
  if (pcall_traceback(L, nargs, nresults) != LUA_OK) {
    std::string msg = lua_tostring(L, -1) ? lua_tostring(L, -1) : "(error object is not a string)";
    lua_pop(L, 1);
    throw Error(std::string("error in ") + where + ": " + msg);
  }
}

namespace {

void set_methods(lua_State* L, const std::vector<Method>& ms) {
  for (const auto& m : ms) {
    lua_pushcfunction(L, m.fn);
    lua_setfield(L, -2, m.name);
  }
}

void push_method_docs(lua_State* L, const std::vector<Method>& ms) {
  lua_createtable(L, int(ms.size()), 0);
  for (std::size_t k = 0; k < ms.size(); ++k) {
    lua_createtable(L, 0, 3);
    lua_pushstring(L, ms[k].name);
    lua_setfield(L, -2, "name");
    lua_pushstring(L, ms[k].signature);
    lua_setfield(L, -2, "signature");
    lua_pushstring(L, ms[k].doc);
    lua_setfield(L, -2, "doc");
    lua_pushcfunction(L, ms[k].fn);  // so help(m.cycle) finds its entry
    lua_setfield(L, -2, "fn");
    lua_rawseti(L, -2, lua_Integer(k + 1));
  }
}

void push_type_doc(lua_State* L, const char* name, const char* doc, const std::vector<Method>& ms,
                   const std::vector<std::array<const char*, 4>>& props) {
  lua_createtable(L, 0, 4);
  lua_pushstring(L, name);
  lua_setfield(L, -2, "name");
  lua_pushstring(L, doc);
  lua_setfield(L, -2, "doc");
  push_method_docs(L, ms);
  lua_setfield(L, -2, "methods");
  lua_createtable(L, int(props.size()), 0);
  for (std::size_t k = 0; k < props.size(); ++k) {
    lua_createtable(L, 0, 4);
    const char* keys[4] = {"name", "unit", "access", "doc"};
    for (int j = 0; j < 4; ++j) {
      lua_pushstring(L, props[k][j]);
      lua_setfield(L, -2, keys[j]);
    }
    lua_rawseti(L, -2, lua_Integer(k + 1));
  }
  lua_setfield(L, -2, "properties");
}

void push_docs(lua_State* L, const std::vector<Method>& functions) {
  lua_createtable(L, 0, 3);
  push_method_docs(L, functions);
  lua_setfield(L, -2, "functions");
  push_method_docs(L, kRangeMethods);
  lua_setfield(L, -2, "range");
  lua_createtable(L, 6, 0);
  push_type_doc(L, "model", "A DEM model: balls, walls, contacts and the cycle that advances them.",
                model_methods(), model_property_docs());
  lua_rawseti(L, -2, 1);
  push_type_doc(L, "ball", "A handle to one ball, by id; using it after the ball was deleted is an error.",
                kBallMethods, ball_property_docs());
  lua_rawseti(L, -2, 2);
  push_type_doc(L, "wall", "A handle to one wall: a rigid set of triangular facets.", kWallMethods,
                wall_property_docs());
  lua_rawseti(L, -2, 3);
  push_type_doc(L, "contact",
                "A handle to one contact. Besides the properties below, every field of its contact model "
                "(see docs/contact-models.md) reads by name, and properties are writable.",
                kContactMethods, contact_property_docs());
  lua_rawseti(L, -2, 4);
  push_type_doc(L, "snapshots", "A ParaView snapshot series (see talus.snapshots).", kSnapshotsMethods, {});
  lua_rawseti(L, -2, 5);
  lua_setfield(L, -2, "types");
  // contact models and their fields, from the engine's declarations
  const auto& models = contact_models();
  lua_createtable(L, int(models.size()), 0);
  for (std::size_t k = 0; k < models.size(); ++k) {
    lua_createtable(L, 0, 3);
    lua_pushlstring(L, models[k].name.data(), models[k].name.size());
    lua_setfield(L, -2, "name");
    lua_pushlstring(L, models[k].doc.data(), models[k].doc.size());
    lua_setfield(L, -2, "doc");
    lua_createtable(L, int(models[k].fields.size()), 0);
    for (std::size_t j = 0; j < models[k].fields.size(); ++j) {
      const FieldInfo& f = models[k].fields[j];
      lua_createtable(L, 0, 8);
      lua_pushlstring(L, f.name.data(), f.name.size());
      lua_setfield(L, -2, "name");
      lua_pushlstring(L, f.unit.data(), f.unit.size());
      lua_setfield(L, -2, "unit");
      lua_pushlstring(L, f.doc.data(), f.doc.size());
      lua_setfield(L, -2, "doc");
      lua_pushstring(L, f.kind == FieldKind::Vector ? "vector" : f.kind == FieldKind::Int ? "integer" : "number");
      lua_setfield(L, -2, "kind");
      lua_pushboolean(L, f.property);
      lua_setfield(L, -2, "property");
      set_number(L, "default", f.def);
      set_number(L, "lo", f.lo);
      set_number(L, "hi", f.hi);
      lua_rawseti(L, -2, lua_Integer(j + 1));
    }
    lua_setfield(L, -2, "fields");
    lua_rawseti(L, -2, lua_Integer(k + 1));
  }
  lua_setfield(L, -2, "contact_models");
}

// Wall-clock seconds from a steady clock, for timing runs (os.clock counts CPU time of
// all threads, os.time whole seconds).
int t_clock(lua_State* L) {
  lua_pushnumber(L, std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count());
  return 1;
}

int t_version(lua_State* L) {
  lua_pushstring(L, TALUS_VERSION);
  return 1;
}

}  // namespace

}  // namespace talus::lua

extern "C" int luaopen_talus_core(lua_State* L) {
  using namespace talus::lua;
  luaL_newmetatable(L, "talus.vec");  // filled in by stdlib/talus/init.lua
  lua_pop(L, 1);
  open_model(L);
  open_balls(L);
  open_walls(L);
  open_contacts(L);
  open_output(L);
  std::vector<Method> functions = kModelModuleFunctions;
  for (const auto* t : {&contact_module_functions(), &output_module_functions()})
    functions.insert(functions.end(), t->begin(), t->end());
  functions.push_back({"clock", t_clock, "talus.clock() -> seconds", "Wall-clock time from a steady clock, for timing."});
  functions.push_back({"version", t_version, "talus.version() -> string", "The Talus version."});
  lua_newtable(L);
  set_methods(L, functions);
  open_ranges(L);
  luaL_getmetatable(L, "talus.vec");
  lua_setfield(L, -2, "vec_metatable");
  luaL_getmetatable(L, kRangeT);
  lua_setfield(L, -2, "range_metatable");
  push_docs(L, functions);
  lua_setfield(L, -2, "_docs");
  return 1;
}
