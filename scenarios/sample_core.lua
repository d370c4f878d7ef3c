-- A numerical Bentheimer core (the thesis's UCS sample, 1.5 in x 3 in) by grain scaling
-- from the built-in Bentheimer curve at a coarsening factor, bonded with the flat joints
-- of the thesis's FNL3D-A sample (Table A-2: 1 x 3 elements, all bonded, uniform strengths)
-- and saved as a checkpoint that the lab tests start from.
--   talus run scenarios/sample_core.lua [cf=3] [pressure=1e5] [slit=0] [scatter=0] [--out DIR] [--threads N]
-- scatter=0.2 redraws fj_ten and fj_coh within +-20 % (the thesis's samples C and D).
-- cf=3 gives about 258,000 grains (the thesis's Table 4-5: docs/genesis.md), cf=6 about
-- 32,300, cf=8 about 13,600 for a quick look.
local talus = require "talus"
local p = talus.param_table{ cf = 3, pressure = 1e5, seed = 1, slit = 0.0, scatter = 0.0 }

local m = talus.model{ seed = p.seed }
local t0 = talus.clock()
local pack, fin = talus.bentheimer.sample{ model = m, cf = p.cf, pressure = p.pressure, slit = p.slit,
  scatter = p.scatter, vessel = { shape = "cylinder", radius = 0.01905, height = 0.0762 }, log = true,
  record = { sample = "Bentheimer core" } }
print(string.format("total %.1f s", talus.clock() - t0))
local path = talus.out(string.format("core_cf%g.h5", p.cf))
m:save(path)
print("sample: " .. path)
