-- A checkpoint written by one `talus run` and restored by another continues bit for bit:
-- the first process saves after N steps and goes on for M steps, the second restores
-- and cycles M steps; both print every ball's state with 17 significant digits.
local talus = require "talus"
local test = require "talus.test"

local out_dir = test.out_dir

local function write(path, text)
  local f = assert(io.open(path, "w"))
  f:write(text)
  f:close()
end

local function quote(s) return "'" .. s:gsub("'", "'\\''") .. "'" end

-- Runs `talus run script args`; returns its output (stdout and stderr) and success.
local function run(script, args)
  local p = assert(io.popen(quote(talus.executable) .. " run " .. quote(script) .. " " .. args .. " 2>&1"))
  local out = p:read("a")
  local ok, how, code = p:close()
  return out, ok and how == "exit" and code == 0
end

-- Shared by both scripts: the state of every ball, sorted by id, and model read-outs.
local dump = [[
local function dump(m, tag)
  local ids = m:ids()
  table.sort(ids)
  for _, id in ipairs(ids) do
    local b = m:find_ball(id)
    local p, v, w, f = b.pos, b.vel, b.spin, b.force
    print(string.format("%s %d %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g",
      tag, id, p.x, p.y, p.z, v.x, v.y, v.z, w.x, w.y, w.z, f.x, f.y, f.z))
  end
  print(string.format("%s model step %d time %.17g contacts %d strain %.17g slip %.17g", tag, m.step, m.time,
    m.contact_count, m.strain_energy, m.energy.slip))
end
]]

local first = dump .. [[
local talus = require "talus"
local p = ...
local m = talus.model{seed = 11, gravity = {0, 0, -9.81}, energy_tracking = true}
local L = 0.01
local box = m:wall_box{name = "box", lo = {0, 0, 0}, hi = {L, L, 2 * L}}
m:contact_model{model = "linear", type = "ball-ball", kn = 1e4, ks = 1e4, fric = 0.5, dp_nratio = 0.2}
m:contact_model{model = "rrlinear", type = "ball-facet", kn = 2e4, ks = 2e4, fric = 0.3, rr_fric = 0.1}
for i = 0, 2 do
  for j = 0, 2 do
    for k = 0, 3 do
      m:ball{pos = {(i + 0.5) * L / 3, (j + 0.5) * L / 3, (k + 0.5) * L / 3},
             radius = 1.5e-3 + 0.3e-3 * m:random(), damp = 0.05,
             vel = {m:random() - 0.5, m:random() - 0.5, m:random() - 0.5}}
    end
  end
end
box.xmax.velocity = {-0.02, 0, 0}
m:history{name = "ke", probe = "kinetic_energy", every = 10}
m:cycle(p.n)
dump(m, "saved")
m:save(p.path)
m:cycle(p.more)
dump(m, "final")
local h = m:history_data("ke")
print(string.format("final history %d %.17g", #h.value, h.value[#h.value]))
]]

local second = dump .. [[
local talus = require "talus"
local p = ...
local m = talus.restore(p.path)
dump(m, "saved")
m:cycle(p.more)
dump(m, "final")
local h = m:history_data("ke")
print(string.format("final history %d %.17g", #h.value, h.value[#h.value]))
]]

local function lines_with(out, tag)
  local t = {}
  for line in out:gmatch("[^\n]+") do
    if line:sub(1, #tag + 1) == tag .. " " then t[#t + 1] = line end
  end
  return t
end

test.case("save in one process, restore in another: bit-identical continuation", function()
  local dir = out_dir("restore")
  local s1, s2, ckpt = dir .. "/first.lua", dir .. "/second.lua", dir .. "/state.h5"
  write(s1, first)
  write(s2, second)
  os.remove(ckpt)
  local args = "path=" .. quote(ckpt) .. " n=1000 more=200"  -- (saved once the pile has settled into contact)
  local out1, ok1 = run(s1, args)
  test.is_true(ok1, "first run succeeded: " .. out1)
  local f = io.open(ckpt, "rb")
  test.is_true(f ~= nil, "the checkpoint exists")
  f:close()
  local out2, ok2 = run(s2, args)
  test.is_true(ok2, "second run succeeded: " .. out2)

  local saved1, saved2 = lines_with(out1, "saved"), lines_with(out2, "saved")
  local final1, final2 = lines_with(out1, "final"), lines_with(out2, "final")
  test.equal(#saved1, 37, "36 balls and the model line at the save")
  test.equal(#final1, 38, "36 balls, the model line and the history at the end")
  test.equal(#saved2, #saved1, "the restored model has the same balls")
  test.equal(#final2, #final1)
  for i = 1, #saved1 do test.equal(saved2[i], saved1[i], "restored state") end
  for i = 1, #final1 do test.equal(final2[i], final1[i], "state after continuing") end
  -- The continuation did something: balls moved, contacts carried force.
  test.is_true(saved1[1] ~= final1[1], "ball 1 moved after the save")
  local contacts = tonumber(saved1[#saved1]:match("contacts (%d+)"))
  test.is_true(contacts >= 5, "contacts at the save: " .. contacts)
  test.equal(tonumber(final1[#final1 - 1]:match("step (%d+)")), 1200, "steps")
  test.equal(tonumber(final1[#final1]:match("history (%d+)")), 120, "history samples")
  test.is_true(tonumber(final1[#final1 - 1]:match("slip (%S+)")) > 0, "friction slipped")
  os.remove(s1)
  os.remove(s2)
  os.remove(ckpt)
end)

test.case("a script error in `talus run` exits non-zero with file and line", function()
  local dir = out_dir("restore")
  local s = dir .. "/broken.lua"
  write(s, "local talus = require 'talus'\nlocal m = talus.model{}\nm:ball{pos = {0, 0, 0}, radius = -1}\n")
  local out, ok = run(s, "")
  test.is_true(not ok, "exit status is non-zero")
  test.is_true(out:find("broken.lua:3:", 1, true) ~= nil, "names file and line: " .. out)
  test.is_true(out:find("invalid radius -1", 1, true) ~= nil, "says what is wrong: " .. out)
  os.remove(s)
end)

test.case("metadata keeps a float to every digit it needs, through a checkpoint", function()
  -- a sample's recorded bond modulus sets a later test's platens: Lua's own %.14g would
  -- change it in the 15th digit, and a chaotic peak with it (a CF 6 UCS test: 39.92
  -- against 40.45 MPa)
  local m = talus.model{}
  m:ball{ pos = { 0, 0, 0 }, radius = 1e-3 }
  local x = 26528389547.248932
  m:meta("emod", x)
  m:meta("ratio", 0.1)
  m:meta("count", 12)
  m:meta("third", 1 / 3)
  local path = out_dir("restore_meta") .. "/meta.h5"
  m:save(path)
  local r = talus.restore(path)
  test.equal(tonumber(r:meta("emod")), x)
  test.equal(r:meta("ratio"), "0.1")  -- the shortest text that reads back exactly
  test.equal(r:meta("count"), "12")
  test.equal(tonumber(r:meta("third")), 1 / 3)
end)
