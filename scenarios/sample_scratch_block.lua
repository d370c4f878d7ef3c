-- The thesis's rock-scratch sample: a block whose grains are fine (CF 1) within a layer
-- under the cutting surface and coarser (CF 3) beyond, packed together by grain scaling
-- and bonded with flat joints; saved for the scratch test.
--   talus run scenarios/sample_scratch_block.lua [cf_fine=1] [cf_coarse=3] [layer=0.003]
--     [length=0.03] [width=0.01] [height=0.015] [--out DIR]
local talus = require "talus"
local p = talus.param_table{ cf_fine = 1, cf_coarse = 3, layer = 0.003, length = 0.03, width = 0.01, height = 0.015,
                             pressure = 1e5, seed = 1, emod = 15e9, kratio = 2.5, gap_ratio = 0.7, slit = 0.2 }

local m = talus.model{ seed = p.seed }
local base = talus.psd.bentheimer()
local fine, coarse = base:coarsen(p.cf_fine), base:coarsen(p.cf_coarse)
local v = talus.genesis.vessel{ model = m, shape = "box", lo = {0, 0, 0}, hi = {p.length, p.width, p.height},
                                modulus = p.emod }
local zone_volume = p.length * p.width * p.layer
local expect = fine:expected_count(zone_volume, talus.psd.bentheimer_packed_porosity)
  + coarse:expected_count(v.volume - zone_volume, talus.psd.bentheimer_packed_porosity)
print(string.format("expecting about %d grains (fine layer %.1f mm at CF %g, CF %g below)", math.floor(expect),
  1e3 * p.layer, p.cf_fine, p.cf_coarse))
local t0 = talus.clock()
local r = talus.genesis.pack{ model = m, vessel = v, psd = coarse, pressure = p.pressure, emod = p.emod,
  kratio = p.kratio, min_contacts = 3,
  zone = { psd = fine, volume = zone_volume, inside = function(x) return x[3] > p.height - p.layer end } }
print(string.format("packed %d grains to %.4g Pa in %.1f s", r.balls, r.pressure, talus.clock() - t0))
local f = talus.genesis.finalise{ model = m, vessel = v, gap_ratio = p.gap_ratio, slit = p.slit,
  bond = { model = "flatjoint", fj_emod = p.emod, fj_kratio = p.kratio, fj_nr = 1, fj_nal = 3,
           fj_ten = 2.08e6, fj_coh = 24.1e6, fj_fric = 0.1 },
  scatter = { { property = "fj_ten", uniform = 0.2 }, { property = "fj_coh", uniform = 0.2 } },
  record = { sample = "zoned scratch block", ["sample.cf_fine"] = p.cf_fine, ["sample.cf_coarse"] = p.cf_coarse,
             ["sample.layer"] = p.layer } }
print(string.format("bonded %d joints; total %.1f s", f.bonded, talus.clock() - t0))
local path = talus.out("scratch_block.h5")
m:save(path)
print("sample: " .. path)
