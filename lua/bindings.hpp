#pragma once
// What the binding files share: the Lua-side model box, the handle types, and the
// declaration tables from which property access, help() and the reference docs come.
#include <lua.hpp>

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "core/model.hpp"
#include "core/range.hpp"

namespace talus::lua {

// Metatable names (registry keys). Messages show them without the "talus." prefix.
inline constexpr const char* kModelT = "talus.model";
inline constexpr const char* kBallT = "talus.ball";
inline constexpr const char* kWallT = "talus.wall";
inline constexpr const char* kContactT = "talus.contact";
inline constexpr const char* kRangeT = "talus.range";
inline constexpr const char* kSnapshotsT = "talus.snapshots";

// A model as Lua holds it: the engine model and the Lua callbacks attached to it.
struct LuaModel {
  std::unique_ptr<Model> model;
  lua_State* L = nullptr;  // the Lua thread now cycling: callbacks run on it
  std::vector<int> refs;   // registry references owned by this model (callbacks)
  int event_ref[4] = {LUA_NOREF, LUA_NOREF, LUA_NOREF, LUA_NOREF};  // created, deleted, slip_changed, bond_break
  bool progress = true;    // progress line on a terminal
};

struct BallHandle {
  LuaModel* lm;
  BallId id;
};
struct WallHandle {
  LuaModel* lm;
  WallId id;
};
struct ContactHandle {
  LuaModel* lm;
  ContactType type;
  BallId id1;
  std::uint64_t piece2;
  std::uint8_t model;    // where it was last seen
  std::uint32_t index;
};
struct RangeBox {
  std::shared_ptr<const Range> range;
};

LuaModel& check_model(lua_State* L, int idx);
// Slot of the ball behind a handle (error if deleted).
std::uint32_t ball_slot(lua_State* L, const BallHandle& h);
Wall& handle_wall(lua_State* L, const WallHandle& h);
// Pushes handles; `model_idx` is the stack index of the model userdata (kept alive).
void push_ball(lua_State* L, int model_idx, BallId id);
void push_wall(lua_State* L, int model_idx, WallId id);
void push_contact(lua_State* L, int model_idx, std::uint8_t model, std::uint32_t index);
// Pushes the model userdata that owns the handle at idx.
void push_owner(lua_State* L, int idx);

// A range argument: a range object, a group name, or nil (everything). Lua predicates in
// it are called with ball handles of the model at `model_idx`.
std::shared_ptr<const Range> opt_range(lua_State* L, int idx, int model_idx);
// Slots of the balls in a range, ascending.
std::vector<std::uint32_t> range_slots(lua_State* L, const Model& m, const Range* r,
                                       int model_idx);

// Calls the function on top of the stack (below its nargs arguments) with a traceback;
// on error pops it and throws talus::Error with the message and traceback.
void call_protected(lua_State* L, int nargs, int nresults, const char* where);

// ---- declarations: one entry per Lua function and per property.
struct Method {
  const char* name;
  lua_CFunction fn;
  const char* signature;
  const char* doc;
};
template <class H>
struct Property {
  const char* name;
  const char* unit;
  const char* doc;
  void (*get)(lua_State* L, H& h);
  void (*set)(lua_State* L, H& h, int idx);  // nullptr: read-only
};
// Registration functions of each binding file, called by luaopen_talus_core.
void open_model(lua_State* L);
void open_balls(lua_State* L);
void open_walls(lua_State* L);
void open_contacts(lua_State* L);
void open_ranges(lua_State* L);
void open_output(lua_State* L);

// Method tables, for help() and docs. The model's methods come from several files.
extern const std::vector<Method> kModelModuleFunctions;
extern const std::vector<Method> kBallMethods, kWallMethods, kContactMethods, kRangeMethods,
    kSnapshotsMethods;
extern const std::vector<Method> kModelBallMethods, kModelWallMethods, kModelContactMethods,
    kModelOutputMethods, kModelMeasureMethods, kModelClumpMethods;
const std::vector<Method>& model_methods();
const std::vector<Method>& contact_module_functions();
const std::vector<Method>& output_module_functions();
std::vector<std::array<const char*, 4>> model_property_docs();
std::vector<std::array<const char*, 4>> ball_property_docs();
std::vector<std::array<const char*, 4>> wall_property_docs();
std::vector<std::array<const char*, 4>> contact_property_docs();

}  // namespace talus::lua

extern "C" int luaopen_talus_core(lua_State* L);
