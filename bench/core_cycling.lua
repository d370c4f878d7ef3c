-- Case 3 on a stored sample (the CF 3 core of scenarios/sample_core.lua, or any
-- checkpoint): restores it and cycles it as it is (no platens), reporting particle-steps
-- per second and memory per grain after the restore and at the peak. The whole UCS test
-- is scenarios/ucs.lua on the same file. Also prints where the engine's bytes go (m:memory()).
--   talus run bench/core_cycling.lua sample=out/core_cf3.h5 [steps=300] --threads 2
local talus = require "talus"
local here = debug.getinfo(1, "S").source:match("^@(.*)/[^/]*$") or "."
local rss_kb = dofile(here .. "/memory.lua")
local p = talus.param_table{ sample = "out/core_cf3.h5", steps = 300 }
if p.steps < 1 then error("steps must be at least 1", 0) end

local m = talus.restore(p.sample)
local n = m:count("grains")
if n == 0 then error(p.sample .. " has no balls in the group 'grains'", 0) end
local after_restore = rss_kb("VmRSS")
m:cycle(1)  -- (the first step maps the restored contacts to fresh pair lists)
local t0 = talus.clock()
m:cycle(p.steps)
local wall = talus.clock() - t0
print(string.format("%s: %d grains, %d contacts; %d steps on %d threads in %.1f s: %.3g particle-steps/s; " ..
                    "memory %.0f B per grain after the restore, %.0f B at the peak",
                    p.sample, n, m.contact_count, p.steps, m.threads, wall, n * p.steps / wall,
                    after_restore * 1024 / n, rss_kb() * 1024 / n))
-- where the engine's bytes go (m:memory(): what its arrays hold), per grain, parts of 1 B or more
local parts, names = m:memory(), {}
for k, v in pairs(parts) do if k ~= "total" and v >= 0.5 * n then names[#names + 1] = k end end
table.sort(names, function(a, b) return parts[a] > parts[b] end)
local line = {}
for _, k in ipairs(names) do line[#line + 1] = string.format("%s %.0f", k, parts[k] / n) end
print(string.format("engine storage %.0f B per grain: %s", parts.total / n, table.concat(line, ", ")))
