// Output from Lua: checkpoints (m:save, talus.restore), ParaView snapshots
// (talus.snapshots), and histories (m:history, m:history_data, m:write_histories).
#include "bindings.hpp"
#include "handle_type.hpp"
#include "io/checkpoint.hpp"
#include "io/snapshot.hpp"
#include "lua_util.hpp"
#include "measure/history.hpp"

#include <cstdio>
#include <cstdlib>
#include <string>

namespace talus::lua {

void push_model(lua_State* L, std::unique_ptr<Model> m);

namespace {

int m_save(lua_State* L) {
  LuaModel& lm = check_model(L, 1);
  save_checkpoint(*lm.model, check_string(L, 2, "model:save: path"));
  return 0;
}

// A float as the shortest text that reads back as the same double (Lua's own
// conversion keeps 14 digits: a platen modulus taken from a sample's metadata would then
// differ from the one the sample was calibrated with, and a test's peak with it).
std::string exact_text(double x) {
  char buf[32];
  for (int digits = 15; digits <= 17; ++digits) {
    std::snprintf(buf, sizeof buf, "%.*g", digits, x);
    if (std::strtod(buf, nullptr) == x) break;
  }
  return buf;
}

// m:meta(key) -> string or nil; m:meta(key, value) sets it (value: string, number or
// boolean, kept as text; a float to all the digits it needs); m:meta() -> {key = value, ...}.
int m_meta(lua_State* L) {
  LuaModel& lm = check_model(L, 1);
  auto& md = lm.model->metadata;
  if (lua_isnoneornil(L, 2)) {
    lua_createtable(L, 0, int(md.size()));
    for (const auto& [k, v] : md) {
      lua_pushlstring(L, v.data(), v.size());
      lua_setfield(L, -2, k.c_str());
    }
    return 1;
  }
  const std::string key = check_string(L, 2, "model:meta: key");
  if (lua_gettop(L) >= 3) {
    if (lua_isnil(L, 3)) {
      md.erase(key);
    } else {
      const int t = lua_type(L, 3);
      if (t != LUA_TSTRING && t != LUA_TNUMBER && t != LUA_TBOOLEAN)
        type_error(L, "model:meta: value", "a string, number or boolean", 3);
      if (t == LUA_TNUMBER && !lua_isinteger(L, 3)) {
        md[key] = exact_text(lua_tonumber(L, 3));
      } else {
        md[key] = luaL_tolstring(L, 3, nullptr);
        lua_pop(L, 1);
      }
    }
    return 0;
  }
  auto it = md.find(key);
  if (it == md.end()) lua_pushnil(L);
  else lua_pushlstring(L, it->second.data(), it->second.size());
  return 1;
}

int t_restore(lua_State* L) {
  const std::string path = check_string(L, 1, "talus.restore: path");
  auto m = std::make_unique<Model>();
  restore_checkpoint(*m, path);
  push_model(L, std::move(m));
  return 1;
}

// talus.checkpoint_meta(path) -> {key = value, ...}: a checkpoint's metadata, read
// without restoring the model.
int t_checkpoint_meta(lua_State* L) {
  const auto md = checkpoint_metadata(check_string(L, 1, "talus.checkpoint_meta: path"));
  lua_createtable(L, 0, int(md.size()));
  for (const auto& [k, v] : md) {
    lua_pushlstring(L, v.data(), v.size());
    lua_setfield(L, -2, k.c_str());
  }
  return 1;
}

// m:restore(path): this model takes the checkpoint's whole state in place, so that the
// handles a script holds to it, its balls and its walls (by id) stay valid: a resumed lab
// test carries on with the platens it placed. Everything is read and checked before the
// model changes. The thread count and the contact event callbacks carry over; hooks,
// wall controllers and Lua-function history samplers are dropped, as by talus.restore.
int m_restore(lua_State* L) {
  LuaModel& lm = check_model(L, 1);
  const std::string path = check_string(L, 2, "model:restore: path");
  auto m = std::make_unique<Model>();
  restore_checkpoint(*m, path);
  m->set_threads(lm.model->threads());
  m->on_contact_events = std::move(lm.model->on_contact_events);
  lm.model = std::move(m);
  return 0;
}

// m:history{name = "z", probe = "ball 1 pos z", every = 10}
// m:history{name = "e", fn = function(m) return ... end, every = 10}
int m_history(lua_State* L) {
  LuaModel& lm = check_model(L, 1);
  const char* fn = "model:history";
  check_keys(L, 2, fn, {"name", "probe", "fn", "every"});
  const std::string name = req_string(L, 2, "name", fn);
  const std::int64_t every = opt_integer(L, 2, "every", 1);
  if (every < 1) raise(L, std::string(fn) + ": every must be >= 1, got " + std::to_string(every));
  const bool has_probe = get_field(L, 2, "probe");
  if (has_probe) lua_pop(L, 1);
  const bool has_fn = get_field(L, 2, "fn");
  if (has_fn == has_probe) raise(L, std::string(fn) + ": give exactly one of 'probe' (a built-in probe) or 'fn' (a function)");
  if (has_probe) {
    lm.model->histories.add(*lm.model, name, req_string(L, 2, "probe", fn), std::uint64_t(every));
    return 0;
  }
  check_function(L, -1, "fn");
  const int fref = luaL_ref(L, LUA_REGISTRYINDEX);
  lua_pushvalue(L, 1);
  const int mref = luaL_ref(L, LUA_REGISTRYINDEX);
  lm.refs.push_back(fref);
  lm.refs.push_back(mref);
  LuaModel* p = &lm;
  const std::string hname = name;
  lm.model->histories.add_custom(
      name,
      [p, fref, mref, hname](const Model&) {
        lua_State* S = p->L;
        lua_rawgeti(S, LUA_REGISTRYINDEX, fref);
        lua_rawgeti(S, LUA_REGISTRYINDEX, mref);
        call_protected(S, 1, 1, "history function");
        int ok = 0;
        const double v = lua_tonumberx(S, -1, &ok);
        lua_pop(S, 1);
        if (!ok) throw Error("history '" + hname + "': the function must return a number");
        return v;
      },
      std::uint64_t(every));
  return 0;
}

// m:history_data(name) -> {step = {...}, time = {...}, value = {...}}
int m_history_data(lua_State* L) {
  LuaModel& lm = check_model(L, 1);
  const History& h = lm.model->histories.get(check_string(L, 2, "model:history_data: name"));
  lua_createtable(L, 0, 3);
  lua_createtable(L, int(h.steps.size()), 0);
  for (std::size_t k = 0; k < h.steps.size(); ++k) {
    lua_pushinteger(L, lua_Integer(h.steps[k]));
    lua_rawseti(L, -2, lua_Integer(k + 1));
  }
  lua_setfield(L, -2, "step");
  push_numbers(L, h.times.data(), h.times.size());
  lua_setfield(L, -2, "time");
  push_numbers(L, h.values.data(), h.values.size());
  lua_setfield(L, -2, "value");
  return 1;
}

int m_histories(lua_State* L) {
  LuaModel& lm = check_model(L, 1);
  const auto& all = lm.model->histories.all();
  lua_createtable(L, int(all.size()), 0);
  for (std::size_t k = 0; k < all.size(); ++k) {
    lua_pushstring(L, all[k].name.c_str());
    lua_rawseti(L, -2, lua_Integer(k + 1));
  }
  return 1;
}

int m_write_histories(lua_State* L) {
  LuaModel& lm = check_model(L, 1);
  const std::string path = check_string(L, 2, "model:write_histories: path");
  std::vector<std::string> names;
  if (!lua_isnoneornil(L, 3)) {
    if (lua_type(L, 3) != LUA_TTABLE) type_error(L, "model:write_histories: names", "a list of names", 3);
    for (lua_Integer k = 1; k <= lua_Integer(lua_rawlen(L, 3)); ++k) {
      lua_rawgeti(L, 3, k);
      names.push_back(check_string(L, -1, "names"));
      lm.model->histories.get(names.back());
      lua_pop(L, 1);
    }
  }
  lm.model->histories.write_csv(path, names);
  return 0;
}

int m_remove_history(lua_State* L) {
  LuaModel& lm = check_model(L, 1);
  const std::string name = check_string(L, 2, "model:remove_history: name");
  lm.model->histories.get(name);
  lm.model->histories.remove(name);
  return 0;
}

// ---------------------------------------------------------------- snapshots

SnapshotWriter& snap(lua_State* L) {
  auto** p = static_cast<SnapshotWriter**>(check_udata(L, 1, kSnapshotsT, "snapshots"));
  if (!*p) raise(L, "snapshots: used after it was closed");
  return **p;
}

int t_snapshots(lua_State* L) {
  check_keys(L, 1, "talus.snapshots", {"dir", "name"});
  const std::string dir = req_string(L, 1, "dir", "talus.snapshots");
  const std::string name = opt_string(L, 1, "name", "snapshot");
  if (name.empty() || name.find('/') != std::string::npos)
    raise(L, "talus.snapshots: name must be a plain file name, got '" + name + "'");
  auto** p = static_cast<SnapshotWriter**>(lua_newuserdatauv(L, sizeof(SnapshotWriter*), 0));
  *p = nullptr;
  luaL_setmetatable(L, kSnapshotsT);
  *p = new SnapshotWriter(dir, name);
  return 1;
}

int s_write(lua_State* L) {
  SnapshotWriter& w = snap(L);
  w.write(*check_model(L, 2).model);
  lua_pushstring(L, w.h5_path(w.count() - 1).c_str());
  return 1;
}

int s_index(lua_State* L) {
  SnapshotWriter& w = snap(L);
  const std::string k = check_string(L, 2, "snapshots: key");
  if (k == "write") return lua_pushcfunction(L, guarded<s_write>), 1;
  if (k == "count") return lua_pushinteger(L, lua_Integer(w.count())), 1;
  if (k == "xdmf") return lua_pushstring(L, w.xdmf_path().c_str()), 1;
  throw_unknown("property or method", k, "snapshots", {"write", "count", "xdmf"});
}

int s_gc(lua_State* L) {
  auto** p = static_cast<SnapshotWriter**>(luaL_testudata(L, 1, kSnapshotsT));
  if (p && *p) delete *p, *p = nullptr;
  return 0;
}

}  // namespace

const std::vector<Method> kSnapshotsMethods = {
    {"write", guarded<s_write>, "snaps:write(m) -> path", "Writes one snapshot of the model and updates the .xdmf index."},
};

const std::vector<Method> kModelOutputMethods = {
    {"save", guarded<m_save>, "m:save(path)",
     "Writes a checkpoint (HDF5, atomically); talus.restore continues bit-identically. Callbacks, "
     "controllers and Lua-function histories are code, not data: attach them again after restoring."},
    {"restore", guarded<m_restore>, "m:restore(path)",
     "Replaces this model's state by a checkpoint's, in place: handles to the model, its balls and walls stay "
     "valid. The thread count and m:on callbacks carry over; hooks, wall controllers and Lua-function histories "
     "are dropped (attach them again)."},
    {"meta", guarded<m_meta>, "m:meta([key [, value]])",
     "Named text kept with the model and in checkpoints (the parameters a sample was made with): m:meta(key) "
     "reads, m:meta(key, value) sets (a number as text, a float with every digit it needs to read back exactly; "
     "nil removes), m:meta() returns them all."},
    {"history", guarded<m_history>,
     "m:history{name = n, probe = \"...\" | fn = function(m) return x end [, every = 1]}",
     "Records a time series after every `every` steps. Probes: time, step, dt, kinetic_energy, strain_energy, "
     "body_work, boundary_work, local_damping, slip, dashpot, bond_break, mean_ratio, max_ratio, contacts, balls, "
     "cracks, cracks_tension, cracks_shear, "
     "\"ball <id> pos|vel|spin|force|disp x|y|z|mag\", \"wall <id or name> pos|vel|force|moment|disp x|y|z|mag\"."},
    {"history_data", guarded<m_history_data>, "m:history_data(name) -> {step = {...}, time = {...}, value = {...}}",
     "The samples of a history."},
    {"histories", guarded<m_histories>, "m:histories() -> {name, ...}", "Names of the histories."},
    {"write_histories", guarded<m_write_histories>, "m:write_histories(path [, {name, ...}])",
     "Writes histories to a CSV file (step, time, one column per history), atomically."},
    {"remove_history", guarded<m_remove_history>, "m:remove_history(name)", "Stops and forgets a history."},
};

const std::vector<Method>& output_module_functions() {
  static const std::vector<Method> f = {
      {"restore", guarded<t_restore>, "talus.restore(path) -> model", "Restores a model saved with m:save."},
      {"checkpoint_meta", guarded<t_checkpoint_meta>, "talus.checkpoint_meta(path) -> {key = value, ...}",
       "The metadata (m:meta) of a checkpoint file, read without restoring the model."},
      {"snapshots", guarded<t_snapshots>, "talus.snapshots{dir = path [, name = \"snapshot\"]} -> snaps",
       "A ParaView snapshot series: each snaps:write(m) adds dir/name_NNNNN.h5 and rewrites dir/name.xdmf "
       "(open the .xdmf in ParaView). snaps.count and snaps.xdmf read back."},
  };
  return f;
}

void open_output(lua_State* L) {
  luaL_newmetatable(L, kSnapshotsT);
  lua_pushcfunction(L, guarded<s_index>);
  lua_setfield(L, -2, "__index");
  lua_pushcfunction(L, s_gc);
  lua_setfield(L, -2, "__gc");
  lua_pop(L, 1);
}

}  // namespace talus::lua
