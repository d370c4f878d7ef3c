-- Calibration: the bounded optimisers on functions with known minima, recovery of known
-- micro-properties of a cheap synthetic model and of a bonded lattice through its UCS
-- test, resuming from the trial cache after an interruption, and extrapolation to CF 1.
local talus = require "talus"
local test = require "talus.test"
local fixtures = dofile((debug.getinfo(1, "S").source:match("^@(.*)/[^/]*$") or ".") .. "/fixtures.lua")

test.case("bounded Nelder-Mead finds the Rosenbrock minimum, and a minimum outside the bounds on the bound", function()
  local rosen = function(x) return 100 * (x[2] - x[1] ^ 2) ^ 2 + (1 - x[1]) ^ 2 end
  local r = talus.optimize.nelder_mead(rosen, { -1.2, 1 }, { -2, -2 }, { 2, 2 }, { max_evals = 2000, xtol = 1e-9 })
  test.is_true(r.converged, "converged in " .. r.evals .. " evaluations")
  test.near(r.x[1], 1, 1e-6)
  test.near(r.x[2], 1, 1e-6)
  -- (x - 3)^2 on [0, 2]: the minimum is the bound x = 2
  local b = talus.optimize.nelder_mead(function(x) return (x[1] - 3) ^ 2 end, { 0.5 }, { 0 }, { 2 }, { max_evals = 500 })
  test.near(b.x[1], 2, 1e-6)
  test.raises(function() talus.optimize.nelder_mead(rosen, { 5, 0 }, { -2, -2 }, { 2, 2 }) end, "outside its bounds")
end)

test.case("secant least squares finds the Rosenbrock minimum, and a root outside the bounds on the bound", function()
  local calls = 0
  local rosen = function(x) calls = calls + 1; return { 10 * (x[2] - x[1] ^ 2), 1 - x[1] } end
  local r = talus.optimize.least_squares(rosen, { 0.5, 2 }, { 0.1, 0.1 }, { 3, 3 },
                                         { rtol = 1e-12, xtol = 1e-14, max_evals = 200 })
  test.is_true(r.converged, "converged in " .. r.evals .. " evaluations")
  test.equal(r.evals, calls)
  test.near(r.x[1], 1, 1e-10)
  test.near(r.x[2], 1, 1e-10)
  test.is_true(r.f < 1e-20, "sum of squares " .. r.f)
  -- x - 3 on [0.5, 2]: the best point is the bound, and the bound exactly
  local b = talus.optimize.least_squares(function(x) return { x[1] - 3 } end, { 0.7 }, { 0.5 }, { 2 })
  test.equal(b.x[1], 2)
  test.is_true(b.converged, "stationary on the bound")
  test.raises(function() talus.optimize.least_squares(rosen, { 1, 1 }, { 0, 0.1 }, { 2, 2 }) end, "needs 0 < lo")
  test.raises(function() talus.optimize.least_squares(rosen, { 5, 1 }, { 0.1, 0.1 }, { 2, 2 }) end, "outside its bounds")
end)

test.case("secant least squares stays within narrow bounds and finds the best point on a bound", function()
  -- bounds closer than the forward difference: every trial inside them
  local tried = {}
  local r = talus.optimize.least_squares(function(x) tried[#tried + 1] = x[1]; return { x[1] - 1.04 } end,
    { 1.02 }, { 1 }, { 1.05 }, { rtol = 1e-9, xtol = 1e-12 })
  for _, x in ipairs(tried) do test.is_true(x >= 1 and x <= 1.05, "trial " .. x .. " inside [1, 1.05]") end
  test.near(r.x[1], 1.04, 1e-9)
  -- the first coordinate starts on its upper bound, where the descent pushes it: it stays,
  -- the second moves to the best point left, (2, 2), sum of squares ln(2)^2
  local function res(x) return { math.log(x[1] / 4), math.log(x[1] * x[2] / 4) } end
  for _, J in ipairs{ { { 1, 0 }, { 1, 1 } }, false } do
    local b = talus.optimize.least_squares(res, { 2, 1 }, { 0.5, 0.5 }, { 2, 2 }, { jacobian = J or nil })
    test.equal(b.x[1], 2)
    test.near(b.x[2], 2, 1e-9)
    test.near(b.f, math.log(2) ^ 2, 1e-9)
    test.is_true(b.converged, "stationary on the bound")
  end
end)

test.case("a stage that ends on its first trial passes on no sensitivities it never measured", function()
  -- stage 1 starts at its target (no difference taken); stage 3 has the same pair and
  -- must still find its own
  local function ev(p) return { E = p.a * p.b ^ 0.5, T = p.b } end
  local r = talus.calibrate.run{
    params = { { name = "a", lo = 0.1, hi = 10, start = 1 }, { name = "b", lo = 0.1, hi = 10, start = 1 } },
    targets = { E = 1, T = 4 }, evaluate = ev, rtol = 1e-6,
    stages = { { params = { "a" }, targets = { "E" } }, { params = { "b" }, targets = { "T" } },
               { params = { "a" }, targets = { "E" } } } }
  test.equal(r.stages[1].evals, 1)
  test.near(r.params.b, 4, 1e-6)
  test.near(r.params.a, 0.5, 1e-6)
  test.raises(function()
    talus.calibrate.run{ params = { { name = "a", lo = 0.1, hi = 10 } }, targets = { E = 1 }, weights = { E = -1 }, evaluate = ev }
  end, "weight of 'E'")
  -- logarithmic misfits: positive targets and macro-properties only
  test.raises(function()
    talus.calibrate.run{ params = { { name = "a", lo = 0.1, hi = 10 } }, targets = { E = -1 }, evaluate = ev }
  end, "needs targets > 0")
  test.raises(function()
    talus.calibrate.run{ params = { { name = "a", lo = 0.1, hi = 10 } }, targets = { E = 1 },
                         evaluate = function() return { E = 0 } end }
  end, "returned 0 for 'E'")
end)

-- A synthetic "sample": macro-properties as smooth, invertible functions of three
-- micro-properties, counting its evaluations.
local truth = { emod = 15e9, fj_ten = 2.08e6, fj_coh = 24.1e6 }
local calls = 0
local function synthetic(p)
  calls = calls + 1
  return { E = 0.95 * p.emod, ucs = 3 * p.fj_ten ^ 0.6 * p.fj_coh ^ 0.4, T = 0.9 * p.fj_ten + 0.01 * p.fj_coh }
end
local targets = synthetic(truth)
local params = { { name = "emod", lo = 5e9, hi = 30e9, start = 10e9 }, { name = "fj_ten", lo = 0.5e6, hi = 10e6, start = 1e6 },
                 { name = "fj_coh", lo = 5e6, hi = 60e6, start = 40e6 } }
-- ordered tuning: the modulus first, then both strengths against UCS and T
local stages = { { params = { "emod" }, targets = { "E" } },
                 { params = { "fj_coh", "fj_ten" }, targets = { "T", "ucs" } } }

test.case("calibration recovers the micro-properties of a synthetic model, stage by stage, with either method", function()
  local evals = {}
  for _, method in ipairs{ "least_squares", "nelder_mead" } do
    calls = 0
    local r = talus.calibrate.run{ params = params, targets = targets, evaluate = synthetic, stages = stages,
                                   method = method, max_evals = 400, xtol = 1e-10, ftol = 1e-16, rtol = 1e-12 }
    for k, v in pairs(truth) do test.near(r.params[k], v, 1e-6, method .. " " .. k) end
    test.is_true(r.misfit < 1e-12, method .. " misfit " .. r.misfit)
    test.is_true(r.stages[1].converged and r.stages[2].converged, method .. ": both stages converged")
    evals[method] = calls
  end
  -- the point of the secant method: a trial is a lab test (Nelder-Mead: 196 trials here,
  -- the secant method 11)
  test.is_true(evals.least_squares * 5 < evals.nelder_mead,
    string.format("trials: least squares %d, Nelder-Mead %d", evals.least_squares, evals.nelder_mead))
  -- to the default 1 % on each target, a few trials per parameter
  calls = 0
  local r = talus.calibrate.run{ params = params, targets = targets, evaluate = synthetic, stages = stages }
  for k, v in pairs(targets) do test.near(r.macros[k], v, 0.01, k) end
  test.is_true(calls <= 10, calls .. " trials")  -- 7 measured
  test.raises(function() talus.calibrate.run{ params = params, targets = targets, evaluate = synthetic, method = "newton" } end,
    "method must be")
  test.raises(function()
    talus.calibrate.run{ params = { { name = "a", lo = 0, hi = 1 } }, targets = { E = 1 }, evaluate = synthetic }
  end, "needs lo > 0")
end)

test.case("a calibration stopped half way resumes from its cache and ends where an unstopped one does", function()
  local dir = test.out_dir("calibrate")
  local path = dir .. "/trials.txt"
  os.remove(path)
  local opts = { params = params, targets = targets, stages = stages, max_evals = 150, rtol = 1e-10 }
  local function run(evaluate, cache)
    local o = { evaluate = evaluate, cache = cache }
    for k, v in pairs(opts) do o[k] = v end
    return talus.calibrate.run(o)
  end
  calls = 0
  local whole = run(synthetic, nil)
  local total = calls
  -- stop half way (as a killed run would), then run again on the cache
  local half = total // 2
  test.is_true(half >= 3, total .. " trials")
  calls = 0
  local ok, err = pcall(run, function(p) if calls >= half then error("stopped") end return synthetic(p) end, path)
  test.is_true(not ok and tostring(err):find("stopped") ~= nil, "the first run stopped")
  test.equal(calls, half)
  calls = 0
  local resumed = run(synthetic, path)
  test.equal(resumed.cached >= half, true, "trials read back from the cache")
  test.equal(calls, total - half, "only the trials not run before are run")
  for k in pairs(truth) do test.equal(resumed.params[k], whole.params[k], k .. " as without the stop") end
  os.remove(path)
end)

test.case("calibration of a bonded lattice's bond stiffness through its UCS test", function()
  local R = 1e-3
  local function E_of(p)
    local m = fixtures.lattice{ R = R, nx = 3, nz = 6, K = p.pb_kn }
    local r = talus.lab.ucs{ model = m, rate = 10, max_strain = 5e-4, platen = { emod = 1e11 }, area = (6 * R) ^ 2 }
    return { E = r.modulus.gauge.tangent }
  end
  local target = 3e13 * math.pi * R ^ 2 / (2 * R)  -- E = pb_kn pi R^2 / (2R)
  local r = talus.calibrate.run{ params = { { name = "pb_kn", lo = 1e13, hi = 1e14, start = 6e13 } },
                                 targets = { E = target }, evaluate = E_of, max_evals = 40 }
  -- the gauge modulus of this 3 x 3 x 6 lattice reads 1.3-1.7 % above the column formula
  -- and scatters by about 1 % between stiffnesses 0.2 % apart (measured), so the
  -- stiffness is found to 2 % and E to the 1 % asked
  test.near(r.params.pb_kn, 3e13, 2e-2, "bond stiffness")
  test.near(r.macros.E, target, 1e-2, "E")
end)

test.case("sweeps and linear extrapolation to CF 1", function()
  local rows = talus.calibrate.sweep({ 3, 4, 5, 6 }, function(cf) return { ucs = 50e6 - 3e6 * cf, nu = 0.3 - 0.02 * cf } end)
  local x = talus.calibrate.extrapolate(rows, 1)
  test.near(x.ucs.value, 47e6, 1e-12)
  test.near(x.nu.value, 0.28, 1e-12)
  test.near(x.ucs.r2, 1, 1e-12)
end)
