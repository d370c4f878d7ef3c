-- Cost of an empty Lua callback run every step, on a 100,000-ball model (issue: under 5 %
-- of the cycle time). A cubic lattice of balls just touching, with contacts created at
-- a small gap so every ball has its six contacts and nothing moves: each step costs the
-- same. The same model is cycled in alternating chunks with and without
-- `m:every(1, function() end)`, keeping the fastest chunk of each, so load from other
-- processes hurts both alike.
--   talus run bench/callback_cost.lua [n=47] [steps=100] [repeats=5] [--threads N]
local talus = require "talus"
local p = talus.param_table{ n = 47, steps = 100, repeats = 5, verbose = false }

local m = talus.model{ seed = 1 }
local R = 1e-3
m:contact_model{ model = "linear", kn = 1e6, ks = 1e6, fric = 0.5, gap = 0.01 * R }
local pos = {}
for k = 0, p.n - 1 do
  for j = 0, p.n - 1 do
    for i = 0, p.n - 1 do
      pos[#pos + 1] = i * 2 * R
      pos[#pos + 1] = j * 2 * R
      pos[#pos + 1] = k * 2 * R
    end
  end
end
m:create_balls{ pos = pos, radius = R, damp = 0.7 }
m:cycle(10)  -- detection and contacts in place before timing

local function chunk(with_callback)
  local h = with_callback and m:every(1, function() end)
  local t0 = talus.clock()
  m:cycle(p.steps)
  local t = talus.clock() - t0
  if h then m:remove_callback(h) end
  return t
end

local best = { [false] = math.huge, [true] = math.huge }
for _ = 1, p.repeats do
  for _, cb in ipairs{ false, true } do
    local t = chunk(cb)
    if talus.params.verbose then print(cb, t) end
    best[cb] = math.min(best[cb], t)
  end
end
local balls = m.ball_count
print(string.format("balls %d  contacts %d  steps per chunk %d  threads %d", balls, m.contact_count, p.steps, m.threads))
print(string.format("without callback  %.4f s  %.3g ball-steps/s", best[false], balls * p.steps / best[false]))
print(string.format("with empty callback every step  %.4f s  %.3g ball-steps/s", best[true], balls * p.steps / best[true]))
print(string.format("difference: %.2f %% of the cycle time (run-to-run noise is about 2 %%)",
  100 * (best[true] - best[false]) / best[false]))

-- The cost of one call, measured where it is not lost in noise: a one-ball model.
local tiny = talus.model{}
tiny:ball{ pos = {0, 0, 0}, radius = 1 }
local function tiny_run(cb)
  local h = cb and tiny:every(1, function() end)
  local t0 = talus.clock()
  tiny:cycle(200000)
  if h then tiny:remove_callback(h) end
  return (talus.clock() - t0) / 200000
end
local bare, called = math.huge, math.huge
for _ = 1, 3 do
  bare = math.min(bare, tiny_run(false))
  called = math.min(called, tiny_run(true))
end
local per_call = called - bare
print(string.format("one empty callback: %.3f us; per step of the %d-ball model: %.4f %% of its %.2f ms",
  1e6 * per_call, balls, 100 * per_call / (best[false] / p.steps), 1e3 * best[false] / p.steps))
