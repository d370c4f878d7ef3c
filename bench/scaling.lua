-- Benchmark case 4 (issue 7): case 1 at growing ball counts, to show that the cost per
-- ball stays flat and memory grows linearly. Every size is made of tiles of one settled
-- pile of `tile` balls (bench/pile.lua, its data file cached in bench/results/) side by
-- side in one wider box, each tile shifted by its box side plus twice the deepest
-- ball-wall overlap so that no two tiles' balls overlap at a seam, and every size runs
-- the same number of steps: each ball sees the same dynamics whatever the size (the
-- pile is not at rest: its contact count changes over thousands of steps). Every size
-- runs in its own process at each thread count; the table gives particle-steps per
-- second, the peak resident memory per ball and the engine's memory per ball (resident
-- memory after the run, the Lua tables used to build the model collected, minus the
-- process's memory before building it).
--   talus run bench/scaling.lua [sizes=10000,100000,1000000,2500000] [threads=1,2] [tile=10000] [steps=500]
local talus = require "talus"
local here = (debug.getinfo(1, "S").source:match("^@(.*)/[^/]*$") or ".")
local pile = dofile(here .. "/pile.lua")
local rss_kb = dofile(here .. "/memory.lua")
local peers = dofile(here .. "/peers.lua")
local p = talus.param_table{ sizes = "10000,100000,1000000,2500000", threads = "1,2", tile = 10000, steps = 500,
                             only = 0, nthreads = 1, dt = 1e-6 }

local function data_file(n)
  local path = string.format("bench/results/granular_%d.data", n)
  if not io.open(path) then pile.make_data(path, n) end
  return path
end

-- Positions, radii, velocities and spins of n balls (a whole number of tiles), and the
-- box's x and y extents.
local function layout(n)
  if n % p.tile ~= 0 then error(string.format("bench/scaling: size %d is not a multiple of the tile, %d balls", n, p.tile)) end
  local tiles = n // p.tile
  local kx = 1
  for d = 1, math.floor(math.sqrt(tiles)) do if tiles % d == 0 then kx = d end end
  local ky = tiles // kx
  local p0, r0, v0, w0 = pile.read_data(data_file(p.tile))
  local side = pile.side(p.tile)
  local deepest = 0
  for i = 1, #r0 do
    for c = 1, 2 do
      local x = p0[3 * i - 3 + c]
      deepest = math.max(deepest, r0[i] - x, x + r0[i] - side)
    end
  end
  local pitch = side + 2 * deepest
  local pos, rad, vel, spin = {}, {}, {}, {}
  for ty = 0, ky - 1 do for tx = 0, kx - 1 do
    for i = 1, #r0 do
      local k = #rad
      rad[k + 1] = r0[i]
      pos[3 * k + 1], pos[3 * k + 2], pos[3 * k + 3] = p0[3 * i - 2] + tx * pitch, p0[3 * i - 1] + ty * pitch, p0[3 * i]
      for c = 1, 3 do vel[3 * k + c], spin[3 * k + c] = v0[3 * i - 3 + c], w0[3 * i - 3 + c] end
    end
  end end
  return pos, rad, vel, spin, kx * pitch - 2 * deepest, ky * pitch - 2 * deepest
end

-- One size in this process: prints a RESULT line.
if p.only > 0 then
  local threads = p.nthreads
  local rss0 = rss_kb("VmRSS")
  local pos, rad, vel, spin, lx, ly = layout(p.only)
  local m = talus.model{ seed = 1, gravity = { 0, 0, -9.81 }, threads = threads, timestep = p.dt }
  m:wall_box{ name = "box", lo = { 0, 0, 0 }, hi = { lx, ly, 3 * pile.side(p.tile) } }
  m:contact_model{ model = "linear", kn = 1e4, ks = 1e4, fric = 0.5 }
  m:create_balls{ pos = pos, radius = rad, density = 2650, damp = 0 }
  m:set("vel", vel); m:set("spin", spin)
  pos, rad, vel, spin = nil, nil, nil, nil
  m:cycle(10)
  collectgarbage("collect")
  local n, steps = m.ball_count, p.steps
  local t0 = talus.clock()
  m:cycle(steps)
  local seconds = talus.clock() - t0
  local engine = 1024 * (rss_kb("VmRSS") - rss0) / n
  print(string.format("RESULT %d %d %d %d %.6g %.0f %.0f", threads, n, m.contact_count, steps, n * steps / seconds,
    1024 * rss_kb() / n, engine))
  return
end

local rows = {}
for size in p.sizes:gmatch("[^,]+") do
  for threads in p.threads:gmatch("[^,]+") do
    local cmd = string.format("%s run bench/scaling.lua only=%d nthreads=%d tile=%d steps=%d dt=%.17g --threads %d",
      talus.executable, math.tointeger(tonumber(size)), threads, p.tile, p.steps, p.dt, threads)
    local out = io.popen(cmd):read("a")
    local t, n, k, steps, rate, peak, engine = out:match("RESULT (%d+) (%d+) (%d+) (%d+) (%S+) (%S+) (%S+)")
    if not t then error("bench/scaling: size " .. size .. " failed:\n" .. out) end
    rows[#rows + 1] = { threads = tonumber(t), balls = tonumber(n), contacts = tonumber(k), steps = tonumber(steps),
                        rate = tonumber(rate), peak = tonumber(peak), engine = tonumber(engine) }
    print(string.format("balls %8d  threads %s  contacts %8d  steps %6d  %.3g particle-steps/s  peak %5.0f B/ball  engine %5.0f B/ball",
      n, t, k, steps, tonumber(rate), tonumber(peak), tonumber(engine)))
  end
end

-- bench/results/<date>T<hhmmss>-scaling.csv, written atomically
local date, commit, machine = peers.stamp()
local lines = { "date,commit,machine,case,threads,balls,contacts,steps,particle_steps_per_s,peak_bytes_per_ball,engine_bytes_per_ball" }
for _, r in ipairs(rows) do
  lines[#lines + 1] = string.format("%s,%s,%s,scaling,%d,%d,%d,%d,%.6g,%.0f,%.0f", date, commit, machine, r.threads, r.balls,
    r.contacts, r.steps, r.rate, r.peak, r.engine)
end
local path = peers.results_path("scaling")
require("talus.files").write_atomic(path, table.concat(lines, "\n") .. "\n", "bench")
print("wrote " .. path)
