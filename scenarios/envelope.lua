-- The failure envelope of a stored Bentheimer core (scenarios/sample_core.lua): UCS,
-- confined tests with the flexible membrane at the thesis's 3.4, 6.8 and 9.3 MPa, and a
-- direct tension test, all from the same sample; Mohr-Coulomb and Hoek-Brown fits and
-- UCS/T set beside the lab values (Table 4-2) and the thesis's FNL3D-A at the same CF
-- (Table 4-6). Resumable: each test saves a checkpoint every checkpoint_every seconds
-- (600) and a finished test's result is kept, so the same command run again after a
-- stop goes on where it was (a CF 3 envelope is five tests of hours each).
--   talus run scenarios/sample_core.lua cf=6 --out out/cf6
--   talus run scenarios/envelope.lua sample=out/cf6/core_cf6.h5 [rate=1.0] --out out/cf6
local talus = require "talus"
local p = talus.param_table{ sample = "out/core_cf6.h5", rate = 1.0, every = 50, levels = "3.4e6,6.8e6,9.3e6",
                              checkpoint_every = 600 }

local f = io.open(p.sample)
if not f then error("no sample at " .. p.sample .. ": build one first with scenarios/sample_core.lua", 0) end
f:close()
local levels = {}
for x in p.levels:gmatch("[^,]+") do levels[#levels + 1] = tonumber(x) end
local cf = tonumber(talus.restore(p.sample):meta("sample.cf"))
local t0 = talus.clock()
local e = talus.lab.envelope{ sample = p.sample, confining = levels, platen = { emod = 15e9 }, rate = p.rate,
                              every = p.every, tension = true, progress = 100,
                              out = talus.out(string.format("envelope_cf%s", tostring(cf))),
                              checkpoint = talus.out(string.format("envelope_cf%s_checkpoint", tostring(cf))),
                              checkpoint_every = p.checkpoint_every }
local lab, th = talus.bentheimer.lab, talus.bentheimer.fnl3d_a_results[cf] or {}
local function row(name, got, want, thesis)
  print(string.format("  %-22s %10.4g %10.4g %+8.1f %%  %10s", name, got, want, 100 * (got - want) / want,
    thesis and string.format("%.4g", thesis) or "-"))
end
print(string.format("failure envelope at CF %s in %.0f s", tostring(cf), talus.clock() - t0))
print(string.format("  %-22s %10s %10s %10s  %10s", "", "Talus", "lab", "vs lab", "thesis CF"))
row("UCS (MPa)", e.ucs * 1e-6, lab.ucs * 1e-6, th.ucs and th.ucs * 1e-6)
row("E (GPa)", e.E * 1e-9, lab.E * 1e-9, th.E and th.E * 1e-9)
row("Poisson's ratio", e.nu or 0 / 0, lab.nu, th.nu)
row("tensile (MPa)", e.tensile * 1e-6, lab.T * 1e-6, th.T and th.T * 1e-6)
row("UCS/T", e.ucs_t, lab.ucs_t, th.T and th.ucs / th.T)
row("cohesion (MPa)", e.mohr_coulomb.cohesion * 1e-6, lab.cohesion * 1e-6, th.cohesion and th.cohesion * 1e-6)
row("friction angle (deg)", e.mohr_coulomb.friction_angle, lab.friction_angle, th.friction_angle)
print(string.format("  Hoek-Brown m_i %.3g", e.hoek_brown.m_i))
for i = 2, #e.points do
  local s3 = e.points[i][1]
  local want = lab.E_confined[s3]
  print(string.format("  peak at %.3g MPa: %.4g MPa; E %.4g GPa%s", s3 * 1e-6, e.points[i][2] * 1e-6,
    e.tests[i].E * 1e-9, want and string.format(" (lab %.4g GPa)", want * 1e-9) or ""))
end
