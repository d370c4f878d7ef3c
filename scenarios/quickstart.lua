-- Quickstart: settles about 10,000 balls of radii 0.8-1.2 mm into a box of facet walls
-- under gravity, then prints a summary and writes ParaView snapshots and a history CSV
-- to the output directory (--out, default out/).
--   talus run scenarios/quickstart.lua [n=20] [--out DIR] [--threads N]
local talus = require "talus"
local p = talus.param_table{ n = 20, layers = 25, steps = 40000 }

local m = talus.model{ seed = 1, gravity = {0, 0, -9.81} }
local L = 0.05  -- box side (m)
m:wall_box{ name = "box", lo = {0, 0, 0}, hi = {L, L, 2 * L} }
m:contact_model{ model = "linear", kn = 2e3, ks = 2e3, fric = 0.5, dp_nratio = 0.2 }

-- A loose lattice, jittered sideways so the balls do not simply stack in columns.
local pos, radius = {}, {}
for k = 0, p.layers - 1 do
  for j = 0, p.n - 1 do
    for i = 0, p.n - 1 do
      radius[#radius + 1] = m:random(0.8e-3, 1.2e-3)
      pos[#pos + 1] = (i + 0.5 + 0.2 * (m:random() - 0.5)) * L / p.n
      pos[#pos + 1] = (j + 0.5 + 0.2 * (m:random() - 0.5)) * L / p.n
      pos[#pos + 1] = (k + 0.5) * 2.45e-3
    end
  end
end
m:create_balls{ pos = pos, radius = radius, density = 2650, damp = 0.3 }

m:history{ name = "kinetic_energy", probe = "kinetic_energy", every = 100 }
m:history{ name = "mean_ratio", probe = "mean_ratio", every = 100 }
m:history{ name = "floor_force", probe = "wall box.zmin force z", every = 100 }

local snaps = talus.snapshots{ dir = talus.out("snapshots"), name = "quickstart" }
snaps:write(m)
local t0 = talus.clock()
local steps, r = 0, nil
for _ = 1, 20 do  -- settle in chunks, a snapshot after each
  r = m:solve{ ratio = 1e-2, max_ratio = 1.0, steps = p.steps // 20 }
  steps = steps + r.steps
  snaps:write(m)
  if r.converged then break end
end
local seconds = talus.clock() - t0

local weight = 0
for _, mass in ipairs(m:get("mass")) do weight = weight + mass * 9.81 end
print(string.format("balls %d  contacts %d  mean coordination %.2f  (%s after %d steps, mean ratio %.2g)",
  m.ball_count, m.contact_count, m.coordination, r.converged and "settled" or "not settled", steps, r.mean_ratio))
print(string.format("model time %.4f s  kinetic energy %.3g J  floor force %.4g N  weight %.4g N",
  m.time, m.kinetic_energy, -m:find_wall("box.zmin").force.z, weight))
print(string.format("time taken %.1f s on %d threads: %.3g ball-steps/s", seconds, m.threads,
  m.ball_count * steps / seconds))
m:write_histories(talus.out("history.csv"))
print("snapshots: " .. snaps.xdmf .. " (" .. snaps.count .. " frames; open it in ParaView)")
print("history:   " .. talus.out("history.csv"))
