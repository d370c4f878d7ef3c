-- The thesis's thick-walled-cylinder sample: a hollow cylinder packed by grain scaling
-- between an outer and an inner (outward-facing) wall and bonded with parallel bonds.
--   talus run scenarios/sample_hollow_cylinder.lua [cf=3] [outer=0.02] [inner=0.005]
--     [height=0.02] [--out DIR]
local talus = require "talus"
local p = talus.param_table{ cf = 3, outer = 0.02, inner = 0.005, height = 0.02, pressure = 1e5, seed = 1,
                             emod = 15e9, kratio = 2.5, gap_ratio = 0.35 }

local m = talus.model{ seed = p.seed }
local psd = talus.psd.bentheimer():coarsen(p.cf)
local v = talus.genesis.vessel{ model = m, shape = "hollow_cylinder", outer_radius = p.outer, inner_radius = p.inner,
                                height = p.height, modulus = p.emod }
print(string.format("CF %g: expecting about %d grains", p.cf,
  math.floor(psd:expected_count(v.volume, talus.psd.bentheimer_packed_porosity))))
local t0 = talus.clock()
local r = talus.genesis.pack{ model = m, vessel = v, psd = psd, pressure = p.pressure, emod = p.emod,
                              kratio = p.kratio, min_contacts = 3 }
print(string.format("packed %d grains to %.4g Pa in %.1f s", r.balls, r.pressure, talus.clock() - t0))
local f = talus.genesis.finalise{ model = m, vessel = v, gap_ratio = p.gap_ratio,
  bond = { model = "linearpbond", emod = p.emod, kratio = p.kratio, fric = 0.5, pb_emod = p.emod,
           pb_kratio = p.kratio, pb_ten = 10e6, pb_coh = 20e6, pb_fa = 30 },
  scatter = { { property = "pb_ten", uniform = 0.2 }, { property = "pb_coh", uniform = 0.2 } },
  record = { sample = "hollow cylinder", ["sample.cf"] = p.cf } }
print(string.format("bonded %d; total %.1f s", f.bonded, talus.clock() - t0))
local path = talus.out(string.format("hollow_cylinder_cf%g.h5", p.cf))
m:save(path)
print("sample: " .. path)
