-- require "talus": the engine bindings (talus.core, C++) plus the parts best written in
-- Lua: vectors, the run's parameters and output directory, help() and printing.
local core = require "talus.core"
local sorted_keys = require "talus.keys"
local run = package.loaded["talus.run"] or { out_dir = "out", params = {}, script = "" }

local talus = {}
for k, v in pairs(core) do talus[k] = v end

-- ---------------------------------------------------------------- vectors
-- Engine vectors are tables {x, y, z} with this metatable: v.x, v.y, v.z, arithmetic,
-- v:norm(), v:dot(w), v:cross(w), v:unit(). Any table {x, y, z} is accepted as input.
local vec = core.vec_metatable
local vec_methods = {}
local function new_vec(x, y, z) return setmetatable({ x, y, z }, vec) end
local function comp(a, i) return type(a) == "number" and a or a[i] end
vec.__index = function(v, k)
  if k == "x" then return rawget(v, 1) elseif k == "y" then return rawget(v, 2)
  elseif k == "z" then return rawget(v, 3) end
  return vec_methods[k]
end
local axis = { x = 1, y = 2, z = 3 }
vec.__newindex = function(v, k, value)
  if axis[k] then rawset(v, axis[k], value) else error("vec: only x, y and z (or 1, 2, 3) can be set, not '" .. tostring(k) .. "'", 2) end
end
vec.__add = function(a, b) return new_vec(a[1] + b[1], a[2] + b[2], a[3] + b[3]) end
vec.__sub = function(a, b) return new_vec(a[1] - b[1], a[2] - b[2], a[3] - b[3]) end
vec.__mul = function(a, b) return new_vec(comp(a, 1) * comp(b, 1), comp(a, 2) * comp(b, 2), comp(a, 3) * comp(b, 3)) end
vec.__div = function(a, s) return new_vec(a[1] / s, a[2] / s, a[3] / s) end
vec.__unm = function(a) return new_vec(-a[1], -a[2], -a[3]) end
vec.__eq = function(a, b) return a[1] == b[1] and a[2] == b[2] and a[3] == b[3] end
vec.__tostring = function(v) return string.format("{%.6g, %.6g, %.6g}", v[1], v[2], v[3]) end
vec.__name = "vec"
function vec_methods.norm(v) return math.sqrt(v[1] * v[1] + v[2] * v[2] + v[3] * v[3]) end
function vec_methods.dot(v, w) return v[1] * w[1] + v[2] * w[2] + v[3] * w[3] end
function vec_methods.cross(v, w)
  return new_vec(v[2] * w[3] - v[3] * w[2], v[3] * w[1] - v[1] * w[3], v[1] * w[2] - v[2] * w[1])
end
function vec_methods.unit(v) return v / vec_methods.norm(v) end
function talus.vec(x, y, z)
  if type(x) == "table" then return new_vec(x[1], x[2], x[3]) end
  return new_vec(x or 0, y or 0, z or 0)
end

-- ---------------------------------------------------------------- the run
talus.params = run.params      -- name=value pairs of `talus run FILE name=value ...`
talus.script = run.script
talus.out_dir = run.out_dir    -- --out DIR (default "out")
talus.executable = run.executable or "talus"  -- path of the running talus command

-- Path of a file in the output directory, which is created if missing.
function talus.out(name)
  local dir = talus.out_dir
  os.execute(string.format("mkdir -p '%s'", dir:gsub("'", "'\\''")))
  if name == nil then return dir end
  return dir .. "/" .. name
end

-- Parameters with defaults: local p = talus.param_table{steps = 1000} gives p.steps from the
-- command line (steps=500) or the default; unknown command-line names are errors.
function talus.param_table(defaults)
  local out = {}
  for k, v in pairs(defaults) do out[k] = v end
  for k, v in pairs(run.params) do
    if defaults[k] == nil then
      local names = {}
      for n in pairs(defaults) do names[#names + 1] = n end
      table.sort(names)
      error(string.format("unknown parameter '%s' (this scenario takes: %s)", k, table.concat(names, ", ")), 2)
    end
    -- a list parameter given one number (threads=2 where "1,2" is the default) is its text
    if type(defaults[k]) == "string" and type(v) == "number" then v = tostring(math.tointeger(v) or v) end
    if type(defaults[k]) ~= type(v) then
      error(string.format("parameter '%s': expected a %s, got '%s'", k, type(defaults[k]), tostring(v)), 2)
    end
    out[k] = v
  end
  return out
end

-- ---------------------------------------------------------------- printing
local function repr(v, depth, seen)
  depth = depth or 0
  if type(v) == "string" then return string.format("%q", v) end
  if type(v) ~= "table" or getmetatable(v) then return tostring(v) end
  seen = seen or {}
  if seen[v] then return "{...}" end
  seen[v] = true
  if depth > 2 then return "{...}" end
  local parts, n = {}, #v
  for i = 1, math.min(n, 10) do parts[#parts + 1] = repr(v[i], depth + 1, seen) end
  if n > 10 then parts[#parts + 1] = string.format("... (%d items)", n) end
  for _, k in ipairs(sorted_keys(v)) do
    local key = type(k) == "string" and k:match("^[%a_][%w_]*$") and k or "[" .. repr(k, depth + 1, seen) .. "]"
    parts[#parts + 1] = key .. " = " .. repr(v[k], depth + 1, seen)
  end
  return "{" .. table.concat(parts, ", ") .. "}"
end
talus.repr = repr

-- ---------------------------------------------------------------- help
local docs = core._docs
local function find_type(name)
  for _, t in ipairs(docs.types) do if t.name == name then return t end end
end
local function find_model(name)
  for _, m in ipairs(docs.contact_models) do if m.name == name then return m end end
end
local function fmt_range(f)
  if not f.property then return "state, read-only" end
  local lo = f.lo == -math.huge and "-inf" or string.format("%g", f.lo)
  local hi = f.hi == math.huge and "inf" or string.format("%g", f.hi)
  return string.format("default %g, range [%s, %s]", f.default, lo, hi)
end

local function type_help(t)
  local lines = { t.name .. ": " .. t.doc }
  if #t.properties > 0 then lines[#lines + 1] = "properties:" end
  for _, p in ipairs(t.properties) do
    lines[#lines + 1] = string.format("  %-16s [%s, %s] %s", p.name, p.unit, p.access, p.doc)
  end
  if #t.methods > 0 then lines[#lines + 1] = "methods:" end
  for _, m in ipairs(t.methods) do lines[#lines + 1] = "  " .. m.signature end
  return table.concat(lines, "\n")
end

local function model_help(m)
  local lines = { "contact model " .. m.name .. ": " .. m.doc }
  for _, f in ipairs(m.fields) do
    lines[#lines + 1] = string.format("  %-14s [%s] %s (%s)", f.name, f.unit, f.doc, fmt_range(f))
  end
  return table.concat(lines, "\n")
end

local function function_doc(fn)
  for _, f in ipairs(docs.functions) do if f.fn == fn then return f end end
  for _, f in ipairs(docs.range) do if f.fn == fn then return f end end
  for _, t in ipairs(docs.types) do
    for _, m in ipairs(t.methods) do if m.fn == fn then return m end end
  end
end

-- help() lists everything; help(x) explains an object (model, ball, wall, contact), a
-- function, a contact model name ("linear"), a property ("ball.radius", "linear.kn") or
-- a method ("model.cycle").
function talus.help_text(x)
  if x == nil then
    local lines = { "Talus " .. core.version() .. ". Functions of the talus module:" }
    for _, f in ipairs(docs.functions) do lines[#lines + 1] = "  " .. f.signature end
    lines[#lines + 1] = "Ranges (talus.range.*):"
    for _, f in ipairs(docs.range) do lines[#lines + 1] = "  " .. f.signature end
    local names = {}
    for _, t in ipairs(docs.types) do names[#names + 1] = t.name end
    lines[#lines + 1] = "Objects: " .. table.concat(names, ", ") .. "  (help(\"ball\") and so on)"
    names = {}
    for _, m in ipairs(docs.contact_models) do names[#names + 1] = m.name end
    lines[#lines + 1] = "Contact models: " .. table.concat(names, ", ") .. "  (help(\"linear\") and so on)"
    return table.concat(lines, "\n")
  end
  local mt = getmetatable(x)
  if type(x) == "userdata" and mt and type(mt.__name) == "string" then
    local t = find_type((mt.__name:gsub("^talus%.", "")))
    if t then
      local text = type_help(t)
      if t.name == "contact" then text = text .. "\n" .. model_help(find_model(x.model)) end
      return text
    end
  end
  if type(x) == "function" then
    local f = function_doc(x)
    if f then return f.signature .. "\n  " .. f.doc end
    return "a function (no Talus documentation; methods are documented under their object, e.g. help(\"model.cycle\"))"
  end
  if type(x) == "string" then
    local t = find_type(x)
    if t then return type_help(t) end
    local m = find_model(x)
    if m then return model_help(m) end
    local obj, key = x:match("^([%w_]+)%.([%w_]+)$")
    if obj then
      local ty = find_type(obj)
      if ty then
        for _, p in ipairs(ty.properties) do
          if p.name == key then return string.format("%s.%s [%s, %s]: %s", obj, key, p.unit, p.access, p.doc) end
        end
        for _, me in ipairs(ty.methods) do
          if me.name == key then return me.signature .. "\n  " .. me.doc end
        end
      end
      local cm = find_model(obj)
      if cm then
        for _, f in ipairs(cm.fields) do
          if f.name == key then return string.format("%s.%s [%s]: %s (%s)", obj, key, f.unit, f.doc, fmt_range(f)) end
        end
      end
      for _, f in ipairs(docs.functions) do
        if obj == "talus" and f.name == key then return f.signature .. "\n  " .. f.doc end
      end
    end
    return "no help for '" .. x .. "'; help() lists what there is"
  end
  if getmetatable(x) == core.range_metatable then return "a range (" .. x.kind .. "); see help() for the range functions" end
  if getmetatable(x) == vec then return "a vector {x, y, z}: v.x, v.y, v.z, + - * /, v:norm(), v:dot(w), v:cross(w), v:unit()" end
  return "a " .. type(x) .. ": " .. repr(x)
end

function talus.help(x) print(talus.help_text(x)) end

talus.bentheimer = require "talus.bentheimer"
talus.calibrate = require "talus.calibrate"
talus.gauge = require "talus.gauge"
talus.genesis = require "talus.genesis"
talus.lab = require "talus.lab"
talus.optimize = require "talus.optimize"
talus.psd = require "talus.psd"

return talus
