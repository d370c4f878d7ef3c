-- Cost of an empty Lua callback run every step, on a 100,000-ball model (issue: under 5 %
-- of the cycle time). A cubic lattice of touching, slightly overlapping balls (about six
-- contacts each) is cycled with and without `m:every(1, function() end)`, alternating
-- runs and keeping the fastest of each, so load from other processes hurts both alike.
--   talus run bench/callback_cost.lua [n=47] [steps=200] [repeats=3] [--threads N]
local talus = require "talus"
local p = talus.param_table{ n = 47, steps = 200, repeats = 3 }

local function lattice()
  local m = talus.model{ seed = 1 }
  m:contact_model{ model = "linear", kn = 1e6, ks = 1e6, fric = 0.5 }
  local R, pos = 1e-3, {}
  for k = 0, p.n - 1 do
    for j = 0, p.n - 1 do
      for i = 0, p.n - 1 do
        pos[#pos + 1] = i * 1.98 * R
        pos[#pos + 1] = j * 1.98 * R
        pos[#pos + 1] = k * 1.98 * R
      end
    end
  end
  m:create_balls{ pos = pos, radius = R, damp = 0.7 }
  m:cycle(10)  -- detection and contacts in place before timing
  return m
end

local function time_run(with_callback)
  local m = lattice()
  if with_callback then m:every(1, function() end) end
  local t0 = talus.clock()
  m:cycle(p.steps)
  return talus.clock() - t0, m
end

local best = { [false] = math.huge, [true] = math.huge }
local m
for _ = 1, p.repeats do
  for _, cb in ipairs{ false, true } do
    local t
    t, m = time_run(cb)
    best[cb] = math.min(best[cb], t)
  end
end
local balls = m.ball_count
print(string.format("balls %d  contacts %d  steps %d  threads %d", balls, m.contact_count, p.steps, m.threads))
print(string.format("without callback  %.4f s  %.3g ball-steps/s", best[false], balls * p.steps / best[false]))
print(string.format("with empty callback every step  %.4f s  %.3g ball-steps/s", best[true], balls * p.steps / best[true]))
print(string.format("callback cost: %.2f %% of the cycle time (%.2f us per call)",
  100 * (best[true] - best[false]) / best[false], 1e6 * (best[true] - best[false]) / p.steps))
