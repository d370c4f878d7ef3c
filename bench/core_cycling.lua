-- Case 3 on a stored sample (the CF 3 core of scenarios/sample_core.lua, or any
-- checkpoint): restores it and cycles it as it is (no platens), reporting particle-steps
-- per second and memory per grain after the restore and at the peak. The whole UCS test
-- is scenarios/ucs.lua on the same file. Also prints where the engine's bytes go (m:memory()).
-- With ucs=N it times the first N steps of that UCS test instead (its platens, rate and
-- measurements): the rate the test's wall clock follows (the CF 3 core, 2026-12-21: 2.59e6
-- particle-steps/s against 2.71e6 for plain cycling, two threads).
--   talus run bench/core_cycling.lua sample=out/core_cf3.h5 [steps=300] [ucs=0] --threads 2
local talus = require "talus"
local here = debug.getinfo(1, "S").source:match("^@(.*)/[^/]*$") or "."
local rss_kb = dofile(here .. "/memory.lua")
local p = talus.param_table{ sample = "out/core_cf3.h5", steps = 300, ucs = 0 }
if p.steps < 1 then error("steps must be at least 1", 0) end
-- (the test's analysis needs a few of its records, one every 50 steps)
if p.ucs ~= 0 and p.ucs < 200 then error("ucs must be 0 (plain cycling) or at least 200 steps", 0) end

local m = talus.restore(p.sample)
local n = m:count("grains")
if n == 0 then error(p.sample .. " has no balls in the group 'grains'", 0) end
local after_restore = rss_kb("VmRSS")
m:cycle(1)  -- (the first step maps the restored contacts to fresh pair lists)
local steps, what = p.steps, "steps"
local t0 = talus.clock()
if p.ucs > 0 then
  -- as scenarios/ucs.lua loads it
  steps = talus.lab.ucs{ model = m, rate = 1.0, every = 50, max_steps = p.ucs }.steps
  what = "steps of the UCS test"
else
  m:cycle(p.steps)
end
local wall = talus.clock() - t0
print(string.format("%s: %d grains, %d contacts; %d %s on %d threads in %.1f s: %.3g particle-steps/s; " ..
                    "memory %.0f B per grain after the restore, %.0f B at the peak",
                    p.sample, n, m.contact_count, steps, what, m.threads, wall, n * steps / wall,
                    after_restore * 1024 / n, rss_kb() * 1024 / n))
-- where the engine's bytes go (m:memory(): what its arrays hold), per grain, parts of 1 B or more
local parts, names = m:memory(), {}
for k, v in pairs(parts) do if k ~= "total" and v >= 0.5 * n then names[#names + 1] = k end end
table.sort(names, function(a, b) return parts[a] > parts[b] end)
local line = {}
for _, k in ipairs(names) do line[#line + 1] = string.format("%s %.0f", k, parts[k] / n) end
print(string.format("engine storage %.0f B per grain: %s", parts.total / n, table.concat(line, ", ")))
