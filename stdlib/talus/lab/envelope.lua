-- The failure envelope of thesis 4.3 (Table 4-6): a UCS test and confined tests at
-- several confining stresses, all from the same stored sample, fitted with Mohr-Coulomb
-- (cohesion, friction angle) and Hoek-Brown (m_i); with a direct tension test, UCS/T.
local analysis = require "talus.lab.analysis"
local ucs = require "talus.lab.ucs"
local triaxial = require "talus.lab.triaxial"
local tension = require "talus.lab.tension"
local report = require "talus.lab.report"
local checkpoint = require "talus.lab.checkpoint"
local options = require "talus.options"

-- Options: model (saved once to a checkpoint) or sample (a checkpoint path), confining
-- ({sigma3, ...}, Pa), platen, rate, every, settle_steps, max_strain, membrane, progress
-- (passed to each test), tension (true: also a direct tension test), out (path prefix:
-- each test's files and prefix_summary.csv/.txt), checkpoint (a path prefix: each test is
-- resumable, its checkpoint prefix_<test>.h5, and a finished test's result is kept in
-- prefix_<test>.result until the envelope is done, so a stopped envelope goes on where it
-- was) and checkpoint_every. Returns {points = {{sigma3, sigma1},
-- ...}, ucs, E, nu, tensile, ucs_t, mohr_coulomb, hoek_brown, tests = {...}}.
return function(t)
  local fn = "lab.envelope"
  options.check(t, fn, { "model", "sample", "confining", "platen", "rate", "every", "settle_steps", "max_strain",
                         "membrane", "progress", "tension", "out", "checkpoint", "checkpoint_every" })
  local levels = options.need(t, "confining", fn)
  if type(levels) ~= "table" or #levels < 1 then error(fn .. ": confining must list at least one stress", 2) end
  local path = t.sample
  if not path then
    path = require("talus.files").temp_path(".h5")
    options.need(t, "model", fn):save(path)
  end
  local restore = require("talus.core").restore
  local function out(name) return t.out and (t.out .. "_" .. name) or nil end
  local common = { platen = t.platen, rate = t.rate, every = t.every, max_strain = t.max_strain,
                   progress = t.progress }
  local function with(extra)
    local o = {}
    for k, v in pairs(common) do o[k] = v end
    for k, v in pairs(extra) do o[k] = v end
    return o
  end
  -- Each test on its own copy of the sample, its files named after it; with a
  -- checkpoint, a result kept from an earlier run is read back without restoring the
  -- sample at all.
  local kept = {}
  local function run(name, test, o)
    local function go()
      o.model, o.out = restore(path), out(name)
      return test(o)
    end
    if not t.checkpoint then return go() end
    local prefix = t.checkpoint .. "_" .. name
    o.checkpoint, o.checkpoint_every = prefix, t.checkpoint_every
    kept[#kept + 1] = prefix .. ".result"
    return checkpoint.kept(kept[#kept], go)
  end
  local tests = { run("ucs", ucs.run, with{}) }
  local points = { { 0, tests[1].peak } }
  for _, s3 in ipairs(levels) do
    local r = run(string.format("confined_%g", s3), triaxial.run,
                  with{ confining = s3, settle_steps = t.settle_steps, membrane = t.membrane })
    tests[#tests + 1] = r
    points[#points + 1] = { s3, r.peak }
  end
  local res = { points = points, tests = tests, ucs = tests[1].peak, E = tests[1].E, nu = tests[1].nu }
  if #points >= 2 then
    res.mohr_coulomb = analysis.fit_mohr_coulomb(points)
    res.hoek_brown = analysis.fit_hoek_brown(points)
  end
  if t.tension then
    local r = run("tension", tension.run, { rate = t.rate, every = t.every, progress = t.progress })
    res.tensile, res.ucs_t = r.strength, res.ucs / r.strength
    res.tension_test = r
  end
  if not t.sample then os.remove(path) end
  for _, f in ipairs(kept) do os.remove(f) end
  if t.out then
    local cols = { confining = {}, peak = {}, E = {}, nu = {} }
    for i, r in ipairs(tests) do
      cols.confining[i], cols.peak[i], cols.E[i], cols.nu[i] = points[i][1], r.peak, r.E, r.nu or 0 / 0
    end
    report.csv(t.out .. "_summary.csv", { "confining", "peak", "E", "nu" }, cols)
    local rows = { { "UCS", string.format("%.4g MPa", res.ucs * 1e-6) },
                   { "E, nu (UCS)", string.format("%.4g GPa, %.3f", res.E * 1e-9, res.nu or 0 / 0) } }
    for i = 2, #points do
      rows[#rows + 1] = { string.format("peak at %.4g MPa", points[i][1] * 1e-6), string.format("%.4g MPa (E %.4g GPa)",
        points[i][2] * 1e-6, tests[i].E * 1e-9) }
    end
    if res.mohr_coulomb then
      rows[#rows + 1] = { "Mohr-Coulomb", string.format("c = %.4g MPa, phi = %.3g deg (r2 %.4f)",
        res.mohr_coulomb.cohesion * 1e-6, res.mohr_coulomb.friction_angle, res.mohr_coulomb.r2) }
      rows[#rows + 1] = { "Hoek-Brown", string.format("m_i = %.4g (r2 %.4f)", res.hoek_brown.m_i, res.hoek_brown.r2) }
    end
    if res.tensile then
      rows[#rows + 1] = { "tensile strength", string.format("%.4g MPa, UCS/T = %.3g", res.tensile * 1e-6, res.ucs_t) }
    end
    report.text(t.out .. "_summary.txt", "Failure envelope", rows)
  end
  return res
end
