-- Histories: built-in probes sampled at the multiples of `every` against closed-form
-- motion, Lua-function histories, CSV output read back, and histories in checkpoints.
local talus = require "talus"
local test = require "talus.test"

local out_dir = test.out_dir

local function read_lines(path)
  local f = assert(io.open(path, "r"))
  local text = f:read("a")
  f:close()
  test.equal(text:sub(-1), "\n", "file ends with a newline")
  local lines = {}
  for line in text:gmatch("([^\n]*)\n") do lines[#lines + 1] = line end
  return lines
end

local function cells(line)
  local out = {}
  for c in (line .. ","):gmatch("([^,]*),") do out[#out + 1] = c end
  return out
end

local g, dt, z0 = 9.81, 1e-4, 1.0

local function falling_model()
  local m = talus.model{gravity = {0, 0, -g}, timestep = dt}
  local b = m:ball{pos = {0.1, 0.2, z0}, radius = 0.01, vel = {0.3, 0, 0}}
  return m, b
end

test.case("built-in probes: a falling ball sampled at the multiples of every", function()
  local m, b = falling_model()
  local plate = m:wall_plane{name = "plate", origin = {5, 0, 0}, normal = {1, 0, 0}, size = 0.1}
  plate.velocity = {0.3, 0, -0.4}
  m:history{name = "z", probe = "ball " .. b.id .. " pos z", every = 7}
  m:history{name = "vz", probe = "ball " .. b.id .. " vel z", every = 7}
  m:history{name = "x", probe = "ball " .. b.id .. " pos x", every = 25}
  m:history{name = "t", probe = "time"}
  m:history{name = "n", probe = "step", every = 10}
  m:history{name = "ke", probe = "kinetic_energy", every = 50}
  m:history{name = "plate_x", probe = "wall plate pos x", every = 20}
  m:history{name = "plate_vz", probe = "wall " .. plate.id .. " vel z", every = 20}
  m:cycle(500)
  local names = m:histories()
  test.equal(table.concat(names, " "), "z vz x t n ke plate_x plate_vz", "history names in order")

  local z, vz = m:history_data("z"), m:history_data("vz")
  test.equal(#z.step, 500 // 7, "samples of z")
  test.equal(#z.time, #z.step)
  test.equal(#z.value, #z.step)
  for i, n in ipairs(z.step) do
    test.equal(n, 7 * i, "sample step")
    test.equal(vz.step[i], n, "vz sampled at the same steps")
    local t = z.time[i]
    test.near(t, n * dt, 1e-12, "sample time")
    -- Velocity half a step ahead: z_n = z0 - g dt^2 n(n+1)/2, v_n = -g n dt; within
    -- g dt t / 2 of the exact free fall z0 - g t^2/2.
    test.near(z.value[i], z0 - g * dt * dt * n * (n + 1) / 2, 1e-12, "z at step " .. n)
    test.near(z0 - z.value[i], 0.5 * g * t * t, dt / t * 1.000001, "free fall at step " .. n)
    test.near(vz.value[i], -g * t, 1e-9, "vz at step " .. n)
  end
  test.equal(z.step[#z.step], 497, "last sample of z")

  local x = m:history_data("x")
  test.equal(#x.step, 20, "samples of x")
  for i, v in ipairs(x.value) do test.near(v, 0.1 + 0.3 * x.time[i], 1e-12, "x = x0 + vx t") end
  local t = m:history_data("t")
  test.equal(#t.step, 500)
  for i = 1, 500 do
    test.equal(t.step[i], i)
    test.equal(t.value[i], t.time[i], "time probe = sample time")
  end
  test.equal(t.time[500], m.time, "last sample is the model time")
  local n = m:history_data("n")
  for i, v in ipairs(n.value) do test.equal(v, n.step[i], "step probe") end
  local ke = m:history_data("ke")
  for i, s in ipairs(ke.step) do
    local vzs = g * s * dt
    test.near(ke.value[i], 0.5 * b.mass * (vzs * vzs + 0.09), 1e-9, "kinetic energy at step " .. s)
  end
  local px, pv = m:history_data("plate_x"), m:history_data("plate_vz")
  test.equal(#px.step, 25)
  for i, s in ipairs(px.step) do
    test.equal(s, 20 * i)
    test.near(px.value[i], 5 + 0.3 * px.time[i], 1e-12, "wall pivot x")
    test.equal(pv.value[i], -0.4, "wall velocity z")
  end
end)

test.case("a Lua-function history samples what the function returns", function()
  local m, b = falling_model()
  local calls = 0
  m:history{name = "drop", every = 4, fn = function(x)
    calls = calls + 1
    test.equal(x.step % 4, 0, "called at a multiple of every")
    return z0 - b.pos.z
  end}
  m:history{name = "mass_times_step", fn = function(x) return x.step * b.mass end, every = 3}
  m:cycle(40)
  test.equal(calls, 10, "calls")
  local d = m:history_data("drop")
  for i, s in ipairs(d.step) do
    test.equal(s, 4 * i)
    test.near(d.value[i], g * dt * dt * s * (s + 1) / 2, 1e-8, "drop at step " .. s)  -- z0 - z cancels digits
  end
  local ms = m:history_data("mass_times_step")
  test.equal(#ms.step, 13)
  for i, s in ipairs(ms.step) do test.equal(ms.value[i], s * b.mass) end
  -- A function that returns no number stops the cycle with the history's name.
  m:history{name = "bad", fn = function() return "tall" end}
  local msg = test.raises(function() m:cycle(1) end, "history 'bad'")
  test.is_true(msg:find("must return a number", 1, true) ~= nil, msg)
  m:remove_history("bad")
  m:cycle(1)
  test.equal(#m:history_data("mass_times_step").step, 14, "sampling goes on after removal")
end)

test.case("write_histories: CSV header, rows, blank cells and exact numbers", function()
  local dir = out_dir("histories")
  local m, b = falling_model()
  m.timestep = 1e-3
  m:history{name = "a", probe = "ball " .. b.id .. " pos z", every = 2}
  m:history{name = "b", probe = "ball " .. b.id .. " vel z", every = 3}
  m:history{name = "c", fn = function(x) return 0.1 * x.step + 1 / 3 end, every = 4}
  m:cycle(12)
  local path = dir .. "/h.csv"
  m:write_histories(path)
  local rows = read_lines(path)
  test.equal(rows[1], "step,time,a,b,c", "header")
  local steps = {2, 3, 4, 6, 8, 9, 10, 12}
  test.equal(#rows, 1 + #steps, "rows")
  local data = {a = m:history_data("a"), b = m:history_data("b"), c = m:history_data("c")}
  local every = {a = 2, b = 3, c = 4}
  for r, s in ipairs(steps) do
    local row = cells(rows[r + 1])
    test.equal(#row, 5, "cells in row " .. r)
    test.equal(tonumber(row[1]), s, "step column")
    test.near(tonumber(row[2]), s * 1e-3, 1e-12, "time column")
    for k, name in ipairs{"a", "b", "c"} do
      local cell = row[2 + k]
      if s % every[name] ~= 0 then
        test.equal(cell, "", name .. " has no sample at step " .. s)
      else
        -- 17 significant digits: the very same double comes back.
        test.equal(tonumber(cell), data[name].value[s // every[name]], name .. " at step " .. s)
      end
    end
  end
  test.equal(tonumber(cells(rows[4])[5]), 0.1 * 4 + 1 / 3, "c at step 4")
  test.near(tonumber(cells(rows[3])[4]), -g * 3e-3, 1e-12, "b at step 3 = -g t")
  test.near(tonumber(cells(rows[2])[3]), z0 - g * 1e-6 * 3, 1e-12, "a at step 2 = z0 - g dt^2 n(n+1)/2")
  -- A selection, in the order given.
  local path2 = dir .. "/cb.csv"
  m:write_histories(path2, {"c", "b"})
  local rows2 = read_lines(path2)
  test.equal(rows2[1], "step,time,c,b", "header of the selection")
  test.equal(#rows2, 7, "steps 3, 4, 6, 8, 9, 12")
  test.equal(rows2[2], "3," .. cells(rows[3])[2] .. ",," .. cells(rows[3])[4], "row of step 3")
  -- An unknown name writes nothing.
  test.raises(function() m:write_histories(dir .. "/x.csv", {"bb"}) end, "did you mean 'b'")
  test.equal(io.open(dir .. "/x.csv", "r"), nil, "no file for a failed write")
  os.remove(path)
  os.remove(path2)
end)

test.case("histories survive m:save and talus.restore", function()
  local dir = out_dir("histories")
  local path = dir .. "/run.h5"
  local m, b = falling_model()
  m:history{name = "z", probe = "ball " .. b.id .. " pos z", every = 5}
  m:history{name = "ke", probe = "kinetic_energy", every = 3}
  local function height(x) return x:find_ball(b.id).pos.z end
  m:history{name = "fz", fn = height, every = 2}
  m:cycle(60)
  m:save(path)
  m:cycle(40)
  local r = talus.restore(path)
  test.equal(table.concat(r:histories(), " "), "z ke fz", "names restored")
  for _, name in ipairs{"z", "ke", "fz"} do
    local a, c = m:history_data(name), r:history_data(name)
    local n = #c.step
    test.is_true(n > 0, name .. " has samples")
    for i = 1, n do
      test.equal(c.step[i], a.step[i], name .. " step")
      test.equal(c.time[i], a.time[i], name .. " time")
      test.equal(c.value[i], a.value[i], name .. " value, bit for bit")
    end
    test.equal(n, ({z = 60 // 5, ke = 60 // 3, fz = 60 // 2})[name], name .. ": samples due by step 60")
  end
  -- The function history comes back without its function: re-attached, it goes on.
  r:history{name = "fz", fn = height, every = 2}
  r:cycle(40)
  for _, name in ipairs{"z", "ke", "fz"} do
    local a, c = m:history_data(name), r:history_data(name)
    test.equal(#c.step, #a.step, name .. " samples after continuing")
    for i = 1, #a.step do
      test.equal(c.step[i], a.step[i], name .. " step")
      test.equal(c.value[i], a.value[i], name .. " value, bit for bit")
    end
  end
  test.near(r:history_data("z").value[20], z0 - g * dt * dt * 100 * 101 / 2, 1e-12, "z at step 100")
  os.remove(path)
end)
