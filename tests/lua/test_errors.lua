-- Bad input from scripts: each kind of mistake gives a message that says what is wrong
-- (with close matches or the allowed range) and starts with "<file>:<line>:" of the
-- script line that made it.
local talus = require "talus"
local test = require "talus.test"

-- fn must be written on one line: the error must name this file and that line.
local function fails_here(fn, ...)
  local info = debug.getinfo(fn, "S")
  local prefix = info.short_src .. ":" .. info.linedefined .. ":"
  local msg
  for _, text in ipairs{...} do msg = test.raises(fn, text) end
  test.is_true(msg:sub(1, #prefix) == prefix, "message starts with '" .. prefix .. "': " .. msg)
  test.is_true(prefix:find("test_errors.lua", 1, true) ~= nil, "the prefix names the script file: " .. prefix)
  return msg
end

local function model_with_ball()
  local m = talus.model{}
  return m, m:ball{pos = {0, 0, 0}, radius = 1}
end

test.case("typo in an option key", function()
  local m = talus.model{}
  fails_here(function() m:ball{pos = {0, 0, 0}, radius = 1, densty = 1} end, "unknown option 'densty'", "model:ball", "did you mean 'density'")
  test.equal(m.ball_count, 0, "no ball created")
  fails_here(function() talus.model{gravty = {0, 0, -9.81}} end, "unknown option 'gravty'", "did you mean 'gravity'")
end)

test.case("typo in a contact property", function()
  local m = talus.model{}
  fails_here(function() m:contact_model{model = "linear", kn = 1, fricc = 0.5} end, "unknown property 'fricc'", "did you mean 'fric'")
end)

test.case("typo in a ball property read and write", function()
  local m, b = model_with_ball()
  fails_here(function() return b.radus end, "unknown property or method 'radus'", "did you mean 'radius'")
  fails_here(function() b.radus = 2 end, "unknown property or method 'radus'", "did you mean 'radius'")
  test.equal(b.radius, 1, "radius unchanged")
  fails_here(function() return m.ball_cont end, "'ball_cont'", "did you mean 'ball_count'")
end)

test.case("wrong type", function()
  local m = talus.model{}
  fails_here(function() m:ball{pos = {0, 0, 0}, radius = "x"} end, "radius: expected a number, got string")
  fails_here(function() m:ball{pos = 3, radius = 1} end, "pos: expected a vector {x, y, z}, got number")
  local b = m:ball{pos = {0, 0, 0}, radius = 1}
  fails_here(function() b.vel = {1, "a", 0} end, "vel: expected a vector {x, y, z}, component 2 is string")
  test.equal(m.ball_count, 1, "only the good ball exists")
end)

test.case("negative radius, on creation and on assignment", function()
  local m, b = model_with_ball()
  fails_here(function() m:ball{pos = {0, 0, 0}, radius = -1} end, "invalid radius -1", "must be > 0")
  fails_here(function() b.radius = -2 end, "invalid radius -2", "must be > 0")
  test.equal(b.radius, 1, "radius unchanged")
  test.equal(m.ball_count, 1, "no ball created")
end)

test.case("NaN position", function()
  local m, b = model_with_ball()
  fails_here(function() m:ball{pos = {0 / 0, 0, 0}, radius = 1} end, "pos: expected finite components")
  fails_here(function() b.pos = {0, math.huge, 0} end, "pos: expected finite components")
  test.equal(b.pos.y, 0, "position unchanged")
end)

test.case("unknown contact model", function()
  local m = talus.model{}
  fails_here(function() m:contact_model{model = "linaer", kn = 1} end, "unknown contact model 'linaer'", "did you mean 'linear'")
  fails_here(function() m:contact_rule{model = "hertzz", groups = {"a", "b"}} end, "unknown contact model 'hertzz'", "did you mean 'hertz'")
end)

test.case("property out of its range shows the allowed range", function()
  local m = talus.model{}
  fails_here(function() m:contact_model{model = "linear", kn = 1, fric = -1} end, "invalid fric -1", "allowed range [0, inf]")
  fails_here(function() m:contact_model{model = "hertz", hz_shear = 1e9, hz_poiss = 0.7} end, "invalid hz_poiss 0.7", "allowed range [-1, 0.5]")
  local _, b = model_with_ball()
  fails_here(function() b.damp = 2 end, "invalid damp 2", "allowed range [0, 1]")
end)

test.case("writing a read-only property", function()
  local m, b = model_with_ball()
  local mass = b.mass
  fails_here(function() b.mass = 1 end, "property 'mass' is read-only")
  test.equal(b.mass, mass, "mass unchanged")
  fails_here(function() m.step = 10 end, "property 'step' is read-only")
  fails_here(function() b.delete = 1 end, "'delete' is a method, not a property")
end)

test.case("using a deleted ball's handle", function()
  local m, b = model_with_ball()
  local id = b.id
  b:delete()
  test.equal(b:exists(), false, "exists() after delete")
  fails_here(function() return b.pos end, "ball " .. id .. " was deleted")
  fails_here(function() b.vel = {1, 0, 0} end, "ball " .. id .. " was deleted")
  fails_here(function() b:fix("vel") end, "ball " .. id .. " was deleted")
  test.equal(m:find_ball(id), nil, "find_ball of a deleted ball")
end)

test.case("unknown wall name", function()
  local m = talus.model{}
  m:wall_plane{name = "floor", normal = {0, 0, 1}, size = 1}
  m:wall_box{name = "box", lo = {-1, -1, -1}, hi = {1, 1, 1}}
  fails_here(function() m:find_wall("flor") end, "unknown wall 'flor'", "did you mean 'floor'")
  fails_here(function() m:find_wall("box.zmn") end, "unknown wall 'box.zmn'", "'box.zmin'")
  test.equal(m:find_wall("floor").name, "floor", "the right name finds it")
end)

test.case("bad history probe", function()
  local m, b = model_with_ball()
  fails_here(function() m:history{name = "h", probe = "ball 1 pos w"} end, "history 'h'", "invalid probe 'ball 1 pos w'", "unknown component 'w'")
  fails_here(function() m:history{name = "k", probe = "kinetic_enrgy"} end, "did you mean 'kinetic_energy'")
  fails_here(function() m:history{name = "s", probe = "ball " .. b.id .. " spn x"} end, "did you mean 'spin'")
  fails_here(function() m:history{name = "n", probe = "ball 99 pos z"} end, "ball 99: no such ball")
  fails_here(function() m:history{name = "both", probe = "time", fn = function() return 1 end} end, "exactly one of 'probe'")
  fails_here(function() m:history{name = "e", probe = "time", every = 0} end, "every must be >= 1")
  test.equal(#m:histories(), 0, "no history was added")
end)

test.case("bad fixity word", function()
  local m, b = model_with_ball()
  fails_here(function() b:fix("vq") end, "unknown fixity component 'vq'", "did you mean 'vx', 'vy' or 'vz'")
  fails_here(function() m:fix("spinn") end, "unknown fixity component 'spinn'", "did you mean 'spin'")
  fails_here(function() m:ball{pos = {3, 0, 0}, radius = 1, fix = "vel wz wq"} end, "unknown fixity component 'wq'")
  fails_here(function() b.fixed = "all vz x" end, "unknown fixity component 'x'")
  test.equal(b.fixed, "", "the ball is still free")
  b.fixed = "vx wz"
  test.equal(b.fixed, "vx wz", "a good fixity is kept")
  test.equal(m.ball_count, 1, "no ball created")
end)

test.case("an engine error while cycling names the cycle line", function()
  local m, b = model_with_ball()
  m.timestep = 1e-3
  m:history{name = "x", probe = "ball " .. b.id .. " pos x"}
  m:cycle(2)
  b:delete()
  fails_here(function() m:cycle(1) end, "history 'x'", "ball 1")
end)

test.case("scenario parameters from the command line", function()
  local function with(params, fn)
    for k, v in pairs(params) do talus.params[k] = v end
    local ok, err = pcall(fn)
    for k in pairs(params) do talus.params[k] = nil end
    if not ok then error(err, 0) end
  end
  with({steps = 20, codes = 2}, function()
    local p = talus.param_table{steps = 10, codes = "1,2", rate = 0.5}
    test.equal(p.steps, 20, "a given number replaces its default")
    test.equal(p.codes, "2", "a number given for a text parameter is its text")
    test.equal(p.rate, 0.5, "an absent parameter keeps its default")
  end)
  with({steps = "many"}, function()
    fails_here(function() talus.param_table{steps = 10} end, "parameter 'steps': expected a number, got 'many'")
  end)
  with({stpes = 3}, function()
    fails_here(function() talus.param_table{steps = 10, codes = "1,2"} end, "unknown parameter 'stpes'", "codes, steps")
  end)
end)

test.case("bad domain condition", function()
  local m = talus.model{}
  local box = { lo = {0, 0, 0}, hi = {1, 1, 1} }
  local function with(c) return { lo = box.lo, hi = box.hi, condition = c } end
  fails_here(function() m.domain = with("perodic") end, "unknown condition 'perodic' for domain", "did you mean 'periodic'")
  fails_here(function() talus.model{ domain = with({"periodic", "periodic"}) } end, "condition as a table needs 3 entries")
  fails_here(function() m.domain = with({"periodic", "stop", "destroy"}) end, "one condition, \"destroy\" or \"stop\", not both")
  fails_here(function() m.domain = with(3) end, "condition must be a string or a table of 3, got number")
  test.equal(m.domain, nil, "no domain set")
  m.domain = with({"periodic", "periodic", "stop"})
  test.equal(m.domain.condition[3], "stop", "per-axis conditions read back")
  test.equal(m.domain.condition[1], "periodic")
  m.domain = with("periodic")
  test.equal(m.domain.condition, "periodic", "one condition for all three axes reads back as one")
end)
