-- The scale effect of thesis Tables 4-6 and 4-7: the same micro-properties (FNL3D-A) at
-- several coarsening factors, each core built, tested (UCS, confined at the thesis's
-- stresses, direct tension) and fitted; then every macro-property extrapolated linearly
-- to CF 1. Writes scale_effect.csv (one row per CF, like Table 4-6) and prints the
-- extrapolation beside Table 4-7. Long: each CF 6 core takes about 12 minutes to build
-- and its tests hours; samples already built (core_cf<N>.h5 in the output directory) are
-- reused, so the study can be stopped and run again.
--   talus run scenarios/scale_effect.lua [cfs=6,5,4] [levels=3.4e6,6.8e6,9.3e6] [rate=1.0] --out out/scale
local talus = require "talus"
local p = talus.param_table{ cfs = "6,5,4", levels = "3.4e6,6.8e6,9.3e6", rate = 1.0, seed = 1 }
local function list(s) local t = {} for x in s:gmatch("[^,]+") do t[#t + 1] = tonumber(x) end return t end
local cfs, levels = list(p.cfs), list(p.levels)

local rows, csv = {}, { cf = {}, ucs = {}, E = {}, nu = {}, T = {}, ucs_t = {}, cohesion = {}, friction_angle = {} }
for i, cf in ipairs(cfs) do
  local path = talus.out(string.format("core_cf%g.h5", cf))
  if not io.open(path) then
    local m = talus.model{ seed = p.seed }
    talus.bentheimer.sample{ model = m, cf = cf, vessel = { shape = "cylinder", radius = 0.01905, height = 0.0762 },
                             log = true, record = { sample = "Bentheimer core" } }
    m:save(path)
  end
  local e = talus.lab.envelope{ sample = path, confining = levels, platen = { emod = talus.bentheimer.fnl3d_a.fj_emod },
                                rate = p.rate, every = 50, tension = true,
                                out = talus.out(string.format("envelope_cf%g", cf)) }
  local macros = { ucs = e.ucs, E = e.E, nu = e.nu or 0 / 0, T = e.tensile, ucs_t = e.ucs_t,
                   cohesion = e.mohr_coulomb.cohesion, friction_angle = e.mohr_coulomb.friction_angle }
  rows[#rows + 1] = { cf, macros }
  csv.cf[i] = cf
  for k, v in pairs(macros) do csv[k][i] = v end
  print(string.format("CF %g: UCS %.4g MPa, E %.4g GPa, nu %.3f, T %.4g MPa, UCS/T %.3g, c %.4g MPa, phi %.3g deg", cf,
    e.ucs * 1e-6, e.E * 1e-9, macros.nu, e.tensile * 1e-6, e.ucs_t, macros.cohesion * 1e-6, macros.friction_angle))
end
require("talus.lab.report").csv(talus.out("scale_effect.csv"),
  { "cf", "ucs", "E", "nu", "T", "ucs_t", "cohesion", "friction_angle" }, csv)
if #rows >= 2 then
  local x = talus.calibrate.extrapolate(rows, 1)
  -- thesis Table 4-7 (FNL3D-A-1)
  local t47 = { ucs = 45.01e6, E = 13.63e9, nu = 0.215, T = 2.2e6, ucs_t = 20.3, friction_angle = 41.5, cohesion = 9.7e6 }
  print("extrapolated to CF 1 (thesis Table 4-7 beside):")
  for _, k in ipairs{ "ucs", "E", "nu", "T", "ucs_t", "cohesion", "friction_angle" } do
    print(string.format("  %-15s %12.4g  (thesis %.4g; r2 of the line %.3f)", k, x[k].value, t47[k], x[k].r2))
  end
end
print("table: " .. talus.out("scale_effect.csv"))
