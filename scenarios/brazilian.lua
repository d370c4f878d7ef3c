-- The Brazilian test on a Bentheimer disc (1.5 in diameter, 0.75 in thick), built by
-- grain scaling at a coarsening factor with the FNL3D-A flat joints, against the lab's
-- tensile strength (thesis Table 4-2).
--   talus run scenarios/brazilian.lua [cf=6] [rate=1.0] [--out DIR]
local talus = require "talus"
local p = talus.param_table{ cf = 6, rate = 1.0, seed = 1, every = 50 }

local m = talus.model{ seed = p.seed }
talus.bentheimer.sample{ model = m, cf = p.cf, vessel = { shape = "cylinder", radius = 0.01905, height = 0.01905 },
                         log = true, record = { sample = "Bentheimer disc" } }
local t0 = talus.clock()
local r = talus.lab.brazilian{ model = m, rate = p.rate, every = p.every, platen = { emod = 15e9 },
                               out = talus.out(string.format("brazilian_cf%g", p.cf)),
                               label = string.format("Brazilian test, Bentheimer disc, CF %g", p.cf) }
local lab = talus.bentheimer.lab.T
print(string.format("Brazilian test: %s after %d steps, %.0f s", r.stopped, r.steps, talus.clock() - t0))
print(string.format("  tensile strength %.3g MPa (lab %.3g MPa, %+.0f %%); peak load %.4g kN; %d cracks",
  r.strength * 1e-6, lab * 1e-6, 100 * (r.strength - lab) / lab, r.peak_load * 1e-3, r.cracks.total))
print("files: " .. r.files.csv .. ", " .. tostring(r.files.png) .. ", " .. r.files.txt)
