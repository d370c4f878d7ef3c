-- The Talus side of the benchmark harness (`make bench`): each case at 1 and 2 threads,
-- particle-steps per second and peak memory per particle, printed as a table and written
-- to bench/results/<date>T<hhmmss>-cases.csv (UTC) with the commit and machine. Case 1
-- against the peer codes is bench/granular_peers.lua, case 4 (scaling) bench/scaling.lua:
-- see bench/README.md.
--   talus run bench/run.lua [balls=50000] [steps=2000] [cases=granular,bonded,flatjoint]
local talus = require "talus"
local pile = dofile((debug.getinfo(1, "S").source:match("^@(.*)/[^/]*$") or ".") .. "/pile.lua")
local p = talus.param_table{ balls = 50000, steps = 2000, cases = "granular,bonded,flatjoint", only = "", threads = 1 }

local peak_rss_kb = dofile((debug.getinfo(1, "S").source:match("^@(.*)/[^/]*$") or ".") .. "/memory.lua")
local peers = dofile((debug.getinfo(1, "S").source:match("^@(.*)/[^/]*$") or ".") .. "/peers.lua")

-- Case 1: frictional balls (radii 0.4-0.6 mm) settled in a box, then timed under gravity.
-- Cases 2 and 3: a bonded cubic-ish block (parallel bonds, flat joints 3 x 1) under gravity
-- on a floor, timed the same way.
local builders = {}
function builders.granular(n, threads)
  local m = talus.model{ seed = 1, gravity = {0, 0, -9.81}, threads = threads }
  pile.settle(m, n)
  return m
end
local function block(n, threads, props)
  local m = talus.model{ seed = 1, gravity = {0, 0, -9.81}, threads = threads }
  local per = math.floor(n ^ (1 / 3) + 0.5)
  local R = 0.5e-3
  m:contact_model(props)
  local pos = {}
  for k = 0, per - 1 do for j = 0, per - 1 do for i = 0, per - 1 do
    pos[#pos + 1] = 2 * R * i; pos[#pos + 1] = 2 * R * j; pos[#pos + 1] = R + 2 * R * k
  end end end
  m:create_balls{ pos = pos, radius = R, damp = 0.7 }
  m:wall_plane{ name = "floor", origin = {per * R, per * R, 0}, normal = {0, 0, 1}, size = 4 * per * R }
  m:contact_rule{ type = "ball-facet", model = "linear", kn = 1e6, ks = 1e6, fric = 0.5 }
  m:update_forces()
  m:bond{ gap = {-1, 1e-9}, type = "ball-ball" }
  return m
end
function builders.bonded(n, threads)
  return block(n, threads, { model = "linearpbond", type = "ball-ball", gap = 1e-9, kn = 1e6, ks = 1e6, fric = 0.5,
                             pb_kn = 1e13, pb_ks = 1e13, pb_ten = 1e7, pb_coh = 1e7 })
end
function builders.flatjoint(n, threads)
  return block(n, threads, { model = "flatjoint", type = "ball-ball", gap = 1e-9, fj_kn = 1e13, fj_ks = 1e13,
                             fj_ten = 1e7, fj_coh = 1e7, fj_nr = 3, fj_nal = 1, fj_fric = 0.5 })
end

-- One case in this process (so that its peak memory is its own): prints one line.
if p.only ~= "" then
  local build = builders[p.only] or error("unknown case '" .. p.only .. "' (granular, bonded, flatjoint)")
  local m = build(p.balls, p.threads)
  m:cycle(10)
  local t0 = talus.clock()
  m:cycle(p.steps)
  local seconds = talus.clock() - t0
  print(string.format("RESULT %s %d %d %d %.6g %.0f", p.only, p.threads, m.ball_count, m.contact_count,
    m.ball_count * p.steps / seconds, 1024 * peak_rss_kb() / m.ball_count))
  return
end

-- Every case at 1 and 2 threads, each in its own process.
local rows = {}
for case in p.cases:gmatch("[^,]+") do
  if not builders[case] then error("unknown case '" .. case .. "' (granular, bonded, flatjoint)") end
  for _, threads in ipairs{ 1, 2 } do
    local cmd = string.format("%s run bench/run.lua only=%s threads=%d balls=%d steps=%d --threads %d",
      talus.executable, case, threads, p.balls, p.steps, threads)
    local out = io.popen(cmd):read("a")
    local c, t, b, k, rate, bytes = out:match("RESULT (%S+) (%d+) (%d+) (%d+) (%S+) (%S+)")
    if not c then error("bench: case " .. case .. " failed:\n" .. out) end
    rows[#rows + 1] = { case = c, threads = tonumber(t), balls = tonumber(b), contacts = tonumber(k),
                        rate = tonumber(rate), bytes = tonumber(bytes) }
    print(string.format("%-10s threads %d  balls %7d  contacts %8d  %.3g particle-steps/s  peak %.0f B/particle",
      c, t, b, k, tonumber(rate), tonumber(bytes)))
  end
end

-- bench/results/<date>T<hhmmss>-cases.csv, written atomically (a run never replaces an
-- earlier one's file)
local date, commit, machine = peers.stamp()
local path = peers.results_path("cases")
local lines = { "date,commit,machine,code,case,threads,balls,contacts,particle_steps_per_s,peak_bytes_per_particle" }
for _, r in ipairs(rows) do
  lines[#lines + 1] = string.format("%s,%s,%s,talus,%s,%d,%d,%d,%.6g,%.0f", date, commit, machine, r.case, r.threads,
    r.balls, r.contacts, r.rate, r.bytes)
end
require("talus.files").write_atomic(path, table.concat(lines, "\n") .. "\n", "bench")
print("results: " .. path)
