-- A numerical Bentheimer core (the thesis's UCS sample, 1.5 in x 3 in) by grain scaling
-- from the built-in Bentheimer curve at a coarsening factor, bonded with flat joints and
-- saved as a checkpoint that the lab tests start from.
--   talus run scenarios/sample_core.lua [cf=3] [pressure=1e5] [--out DIR] [--threads N]
-- cf=3 gives about 200,000 grains (the thesis's calibrated sample); cf=8 about 11,000 for
-- a quick look.
local talus = require "talus"
local p = talus.param_table{ cf = 3, pressure = 1e5, seed = 1, emod = 15e9, kratio = 2.5, gap_ratio = 0.35,
                             slit = 0.2, scatter = 0.2 }

local m = talus.model{ seed = p.seed }
local psd = talus.psd.bentheimer():coarsen(p.cf)
local R, H = 0.01905, 0.0762
local v = talus.genesis.vessel{ model = m, shape = "cylinder", radius = R, height = H, modulus = p.emod }
print(string.format("CF %g: expecting about %d grains", p.cf,
  math.floor(psd:expected_count(v.volume, talus.psd.bentheimer_porosity) + 0.5)))
local t0 = talus.clock()
local r = talus.genesis.pack{ model = m, vessel = v, psd = psd, pressure = p.pressure, emod = p.emod, kratio = p.kratio,
                              min_contacts = 3 }
local t1 = talus.clock()
print(string.format("packed %d grains to %.4g Pa (%s, %d scalings) in %.1f s; porosity %.3f, coordination %.2f",
  r.balls, r.pressure, r.converged and "converged" or "NOT converged", r.iterations, t1 - t0, r.porosity, r.coordination))
-- flat joints of the thesis's final sample: 1 x 3 elements, 20 % slit, +-20 % strength scatter
local f = talus.genesis.finalise{ model = m, vessel = v, gap_ratio = p.gap_ratio, slit = p.slit,
  bond = { model = "flatjoint", fj_emod = p.emod, fj_kratio = p.kratio, fj_nr = 1, fj_nal = 3,
           fj_ten = 2.08e6, fj_coh = 24.1e6, fj_fa = 0, fj_fric = 0.1 },
  scatter = { { property = "fj_ten", uniform = p.scatter }, { property = "fj_coh", uniform = p.scatter } },
  record = { ["sample"] = "Bentheimer core", ["sample.cf"] = p.cf, ["sample.pressure"] = p.pressure } }
print(string.format("bonded %d joints (%d slit) in %.1f s; total %.1f s", f.bonded, f.slit, talus.clock() - t1,
  talus.clock() - t0))
local path = talus.out(string.format("core_cf%g.h5", p.cf))
m:save(path)
print("sample: " .. path)
