-- The UCS test of thesis 4.3.1 on a stored Bentheimer core (scenarios/sample_core.lua),
-- with the result set beside the lab values (thesis Table 4-2) and the thesis's own
-- FNL3D-A numbers at the same coarsening factor (Table 4-6).
--   talus run scenarios/sample_core.lua cf=6 --out out/cf6
--   talus run scenarios/ucs.lua sample=out/cf6/core_cf6.h5 [rate=1.0] [save=tested.h5] --out out/cf6
-- (save: checkpoint the broken sample at the end, for looking at its cracks later)
local talus = require "talus"
local p = talus.param_table{ sample = "out/core_cf6.h5", rate = 1.0, every = 50, save = "" }

local f = io.open(p.sample)
if not f then error("no sample at " .. p.sample .. ": build one first with scenarios/sample_core.lua", 0) end
f:close()
local m = talus.restore(p.sample)
local cf = tonumber(m:meta("sample.cf"))
print(string.format("sample %s: %d grains, CF %s", p.sample, m:count("grains"), tostring(cf)))
local t0 = talus.clock()
-- (the platens take the modulus the sample's bonds were installed with: lab.ucs's default)
local r = talus.lab.ucs{ model = m, rate = p.rate, every = p.every,
                         out = talus.out(string.format("ucs_cf%s", tostring(cf))),
                         label = string.format("UCS, Bentheimer core, CF %s, rate %g/s", tostring(cf), p.rate) }
local wall = talus.clock() - t0
local lab, th = talus.bentheimer.lab, talus.bentheimer.fnl3d_a_results[cf] or {}
local function row(name, got, lab_v, th_v)
  print(string.format("  %-22s %10.4g %10.4g %+8.1f %%  %10s", name, got, lab_v, 100 * (got - lab_v) / lab_v,
    th_v and string.format("%.4g", th_v) or "-"))
end
print(string.format("UCS test: %s after %d steps, %.0f s wall clock (%.3g ball-steps/s)", r.stopped, r.steps, wall,
  m:count("grains") * r.steps / wall))
print(string.format("  %-22s %10s %10s %10s  %10s", "", "Talus", "lab", "vs lab", "thesis CF"))
row("UCS (MPa)", r.ucs * 1e-6, lab.ucs * 1e-6, th.ucs and th.ucs * 1e-6)
row("E, tangent (GPa)", r.E * 1e-9, lab.E * 1e-9, th.E and th.E * 1e-9)
row("Poisson's ratio", r.nu or 0 / 0, lab.nu, th.nu)
print(string.format("  E from sensors %.4g GPa, from platens %.4g GPa; cracks %d (tension %d, shear %d)",
  r.modulus.gauge.tangent * 1e-9, r.modulus.platen.tangent * 1e-9, r.cracks.total, r.cracks.tension, r.cracks.shear))
print("files: " .. r.files.csv .. ", " .. tostring(r.files.png) .. ", " .. r.files.txt)
if p.save ~= "" then
  m:save(p.save)
  print("tested sample saved to " .. p.save)
end
