-- Calibration of a flat-jointed Bentheimer sample towards the lab values (thesis Table
-- 4-2), from the thesis's FNL3D-A micro-properties (Table A-2), in the thesis's order
-- (figure 4-17): the joint modulus against E first, then tensile strength and cohesion
-- against T and UCS, then the modulus again. The grains are packed once (saved as
-- packed_cf<CF>_seed<S>.h5 in the output directory, and reused by a later run with the
-- same seed); every trial restores that packing, bonds it with its micro-properties and
-- runs a UCS and a direct tension test on it; trials are cached in
-- calibration_cf<CF>_gap<G>.txt (gap_ratio=G, 0.7: joints within G times the smallest
-- grain radius; with scatter=S, strengths within +-S as in the thesis's samples C and D,
-- calibration_cf<CF>_gap<G>_scatter<S>.txt; FNL3D-A's are uniform), so the run can be
-- stopped and started again at any time; the trial under way goes on from its last
-- checkpoint (saved every checkpoint_every=600 seconds). Each stage is a secant least-squares search
-- (talus.optimize.least_squares) that ends when its targets are met to rtol (2 %: the
-- coarse resolution's own scatter; about 1 % at CF 3) or after max_evals trials. The
-- coarse pre-calibration is cf=6; the refinement on the real resolution is cf=3 started
-- from the coarse result (start=emod,ten,coh as printed by the coarse run). At the end the
-- packing bonded with the best micro-properties is saved as calibrated_cf<CF>.h5 for the
-- other scenarios.
--   talus run scenarios/calibrate_fnl3d.lua cf=6 --out out/calibration
--   talus run scenarios/calibrate_fnl3d.lua cf=3 rtol=0.01 start=1.5e10,2.1e6,2.4e7 --out out/calibration
local talus = require "talus"
local p = talus.param_table{ cf = 6, rate = 1.0, seed = 1, start = "", rtol = 0.02, max_evals = 12, scatter = 0.0,
                              gap_ratio = 0.7, checkpoint_every = 600 }
local a = talus.bentheimer.fnl3d_a
local start = { a.fj_emod, a.fj_ten, a.fj_coh }
if p.start ~= "" then
  local i = 0
  for x in p.start:gmatch("[^,]+") do i = i + 1; start[i] = tonumber(x) end
end
local lab = talus.bentheimer.lab

-- the packing every trial starts from (the vessel's geometry comes from genesis.vessel
-- on an empty model; its walls from the restored one)
local packed = talus.out(string.format("packed_cf%g_seed%d.h5", p.cf, p.seed))
local VESSEL = { shape = "cylinder", radius = 0.01905, height = 0.0762 }
local vessel
local saved = io.open(packed)
if saved then
  saved:close()
  print("packing: " .. packed .. " (reused)")
  local opts = { model = talus.model{} }
  for k, v in pairs(VESSEL) do opts[k] = v end
  vessel = talus.genesis.vessel(opts)
else
  local m = talus.model{ seed = p.seed }
  local _
  _, vessel = talus.bentheimer.pack{ model = m, cf = p.cf, vessel = VESSEL, log = true }
  m:save(packed)
end

-- the packing, restored and bonded with micro-properties x
local function bonded(x, record)
  local m = talus.restore(packed)
  talus.bentheimer.bond{ model = m, vessel = talus.genesis.vessel_in(m, vessel), cf = p.cf, scatter = p.scatter,
                         gap_ratio = p.gap_ratio,
                         bond = { fj_emod = x.fj_emod, fj_ten = x.fj_ten, fj_coh = x.fj_coh }, record = record }
  return m
end

-- A trial's two tests are resumable (talus.lab.checkpoint: a CF 3 UCS test runs for
-- hours): each saves its progress every checkpoint_every seconds under a name of the
-- trial's micro-properties, and a finished test's numbers are kept in a small file beside
-- it, so a run stopped in the middle of a trial goes on inside that trial.
local kept = talus.lab.kept
local function trial_file(x, what)
  return talus.out(string.format("trial_cf%g_%.10g_%.10g_%.10g_%s", p.cf, x.fj_emod, x.fj_ten, x.fj_coh, what))
end

local function evaluate(x)
  local t0 = talus.clock()
  local m = bonded(x)
  local path = talus.out(string.format("calibration_trial_cf%g.h5", p.cf))
  m:save(path)
  local u = kept(trial_file(x, "ucs.result"), function()
    local r = talus.lab.ucs{ model = m, rate = p.rate, every = 50, platen = { emod = x.fj_emod },
                             checkpoint = trial_file(x, "ucs"), checkpoint_every = p.checkpoint_every }
    return { ucs = r.ucs, E = r.E, nu = r.nu or 0 }
  end)
  local d = kept(trial_file(x, "tension.result"), function()
    local r = talus.lab.direct_tension{ model = talus.restore(path), rate = p.rate, every = 50,
                                        checkpoint = trial_file(x, "tension"), checkpoint_every = p.checkpoint_every }
    return { strength = r.strength }
  end)
  os.remove(path)
  os.remove(trial_file(x, "ucs.result"))
  os.remove(trial_file(x, "tension.result"))
  print(string.format("  fj_emod %.4g, fj_ten %.4g, fj_coh %.4g -> UCS %.4g MPa, E %.4g GPa, T %.4g MPa (%.0f s)",
    x.fj_emod, x.fj_ten, x.fj_coh, u.ucs * 1e-6, u.E * 1e-9, d.strength * 1e-6, talus.clock() - t0))
  return { ucs = u.ucs, E = u.E, T = d.strength, nu = u.nu }
end

local r = talus.calibrate.run{
  params = { { name = "fj_emod", lo = 5e9, hi = 60e9, start = start[1] },
             { name = "fj_ten", lo = 0.5e6, hi = 10e6, start = start[2] },
             { name = "fj_coh", lo = 5e6, hi = 150e6, start = start[3] } },
  targets = { E = lab.E, ucs = lab.ucs, T = lab.T },
  -- E at 50 % of the peak falls as the strengths rise (more of the loading curve lies
  -- past the first cracks), so the modulus is tuned again once the strengths are set
  -- (CF 14: E 15.0 GPa after the first stage, 11.4 GPa after the second).
  stages = { { params = { "fj_emod" }, targets = { "E" } },
             { params = { "fj_ten", "fj_coh" }, targets = { "T", "ucs" } },
             { params = { "fj_emod" }, targets = { "E" } } },
  evaluate = evaluate, cache = talus.out(string.format("calibration_cf%g_gap%g%s.txt", p.cf,
    p.gap_ratio, p.scatter > 0 and string.format("_scatter%g", p.scatter) or "")), rtol = p.rtol,
  max_evals = p.max_evals, log = true }
print(string.format("CF %g: fj_emod %.4g, fj_ten %.4g, fj_coh %.4g (start=%.4g,%.4g,%.4g for the next run)", p.cf,
  r.params.fj_emod, r.params.fj_ten, r.params.fj_coh, r.params.fj_emod, r.params.fj_ten, r.params.fj_coh))
for _, k in ipairs{ "ucs", "E", "T" } do
  print(string.format("  %-4s %.4g against lab %.4g (%+.1f %%)", k, r.macros[k], lab[k], 100 * (r.macros[k] - lab[k]) / lab[k]))
end
for i, st in ipairs(r.stages) do
  print(string.format("  stage %d (%s against %s): %d trials, %s", i, table.concat(st.params, ", "),
    table.concat(st.targets, ", "), st.evals, st.converged and "converged" or "not converged (max_evals or stalled)"))
end
print(string.format("%d trials run now, %d from the cache; misfit %.3g", r.runs, r.cached, r.misfit))

-- the calibrated sample: the packing bonded with the best micro-properties, for the other
-- scenarios (envelope.lua sample=..., ucs.lua sample=...)
local m = bonded(r.params, { sample = "Bentheimer core, calibrated" })
local calibrated = talus.out(string.format("calibrated_cf%g.h5", p.cf))
m:save(calibrated)
print("calibrated sample: " .. calibrated)
