-- Calibration (thesis 4.3.3, figure 4-17): find the micro-properties whose virtual lab
-- tests reproduce target macro-properties. The user supplies evaluate(params) -> macros
-- (it builds or restores a sample, runs the tests and returns {ucs = ..., E = ..., ...});
-- the module brings the macro-properties to the targets (least squares on the weighted
-- log(macro / target), or Nelder-Mead on the weighted squared relative misfits), in stages (the
-- thesis's ordered tuning: first the elastic properties, then the strengths, each stage
-- moving only its own parameters), with the secant least-squares method of
-- talus.optimize (a few trials per parameter; its sensitivities carry from one stage to
-- the next) or its bounded Nelder-Mead, and caches every trial in a file, written
-- atomically after each one, so a stopped calibration run again replays the cached
-- trials without running them and goes on where it stopped. Sensitivity sweeps and the
-- linear extrapolation of macro-properties to CF 1 (thesis Table 4-7) are here too.
local optimize = require "talus.optimize"
local options = require "talus.options"
local files = require "talus.files"
local line_fit = require("talus.lab.analysis").line_fit

local calibrate = {}

local function key_of(names, p)
  local parts = {}
  for i, n in ipairs(names) do parts[i] = string.format("%s=%.17g", n, p[n]) end
  return table.concat(parts, ",")
end

-- The cache: one line per trial, "<params>\t<macros>", each a list of name=value.
local function load_cache(path)
  local cache, order = {}, {}
  local f = path and io.open(path)
  if not f then return cache, order end
  for line in f:lines() do
    local k, v = line:match("^(.-)\t(.*)$")
    if k then
      local macros = {}
      for name, x in v:gmatch("([%w_%.]+)=([^,]+)") do macros[name] = tonumber(x) end
      if not cache[k] then order[#order + 1] = k end
      cache[k] = macros
    end
  end
  f:close()
  return cache, order
end

local function save_cache(path, cache, order)
  local lines = {}
  for _, k in ipairs(order) do
    local names = {}
    for n in pairs(cache[k]) do names[#names + 1] = n end
    table.sort(names)
    local parts = {}
    for i, n in ipairs(names) do parts[i] = string.format("%s=%.17g", n, cache[k][n]) end
    lines[#lines + 1] = k .. "\t" .. table.concat(parts, ",")
  end
  files.write_atomic(path, table.concat(lines, "\n") .. "\n", "calibrate")
end

-- Options: params = {{name = n, lo = a, hi = b, start = x0}, ...}, targets = {macro =
-- value, ...}, weights = {macro = w} (1), evaluate = function(params) -> macros, stages =
-- {{params = {names}, targets = {names}}, ...} (default one stage with everything),
-- cache (file path; nil: no cache), method ("least_squares", fitting log(macro / target),
-- needing 0 < lo and positive targets and macros, or "nelder_mead"), rtol (least
-- squares: a stage ends when each of its targets has |log(macro / target)| below this,
-- 0.01), max_evals (per stage, 100), xtol (least squares: the
-- smallest step in log x, 1e-6; Nelder-Mead: of each bound's width, 1e-4), ftol
-- (Nelder-Mead, 1e-10), log (print each new trial). Returns {params, macros, misfit,
-- runs (new evaluations), cached (trials read from the cache), stages}.
function calibrate.run(t)
  local fn = "talus.calibrate"
  options.check(t, fn, { "params", "targets", "weights", "evaluate", "stages", "cache", "method", "rtol", "max_evals",
                         "xtol", "ftol", "log" })
  local method = t.method or "least_squares"
  if method ~= "least_squares" and method ~= "nelder_mead" then
    error(fn .. ": method must be 'least_squares' or 'nelder_mead', not '" .. tostring(method) .. "'", 2)
  end
  local params, targets = options.need(t, "params", fn), options.need(t, "targets", fn)
  local evaluate = options.need(t, "evaluate", fn)
  if type(evaluate) ~= "function" then error(fn .. ": evaluate must be a function(params) -> macros", 2) end
  local weights = t.weights or {}
  for k, w in pairs(weights) do
    if type(w) ~= "number" or not (w >= 0) or w == math.huge then
      error(string.format("%s: weight of '%s' must be a finite number >= 0", fn, tostring(k)), 2)
    end
  end
  local names, spec, current = {}, {}, {}
  for i, p in ipairs(params) do
    if type(p.name) ~= "string" or type(p.lo) ~= "number" or type(p.hi) ~= "number" or not (p.lo < p.hi) then
      error(string.format("%s: params[%d] needs name, lo < hi", fn, i), 2)
    end
    local x0 = p.start or 0.5 * (p.lo + p.hi)
    if x0 < p.lo or x0 > p.hi then error(string.format("%s: start of '%s' is outside [lo, hi]", fn, p.name), 2) end
    if method == "least_squares" and p.lo <= 0 then
      error(string.format("%s: params[%d] ('%s'): least_squares works in log x and needs lo > 0 (or method = "
        .. "'nelder_mead')", fn, i, p.name), 2)
    end
    names[i], spec[p.name], current[p.name] = p.name, p, x0
  end
  table.sort(names)
  for k, v in pairs(targets) do
    if type(v) ~= "number" or v == 0 then error(fn .. ": target '" .. k .. "' must be a non-zero number", 2) end
    if method == "least_squares" and not (v > 0) then
      error(fn .. ": target '" .. k .. "': least_squares fits log(macro / target) and needs targets > 0 (or method = "
        .. "'nelder_mead')", 2)
    end
  end
  local all_targets = {}
  for k in pairs(targets) do all_targets[#all_targets + 1] = k end
  table.sort(all_targets)
  local stages = t.stages or { { params = names, targets = all_targets } }
  local cache, order = load_cache(t.cache)
  local runs, cached = 0, 0

  local function macros_at(p)
    local k = key_of(names, p)
    if cache[k] then cached = cached + 1; return cache[k] end
    local m = evaluate(p)
    if type(m) ~= "table" then error(fn .. ": evaluate must return a table of macro-properties", 0) end
    runs = runs + 1
    cache[k] = m
    order[#order + 1] = k
    if t.cache then save_cache(t.cache, cache, order) end
    if t.log then print(string.format("  trial %d: %s", #order, k)) end
    return m
  end
  -- the weighted sum of squared relative misfits of macros m in the targets `which`
  local function misfit(m, which)
    local s = 0
    for _, name in ipairs(which) do
      local v = m[name]
      if type(v) ~= "number" or v ~= v then error(fn .. ": evaluate returned no number for '" .. name .. "'", 0) end
      s = s + (weights[name] or 1) * ((v - targets[name]) / targets[name]) ^ 2
    end
    return s
  end

  -- d residual / d log param, by target and parameter name: what one stage learnt of
  -- the sensitivities starts the next stage that has the same pair
  local slope = {}
  local report = {}
  for si, st in ipairs(stages) do
    local lo, hi, x0 = {}, {}, {}
    for i, n in ipairs(st.params) do
      if not spec[n] then error(string.format("%s: stage %d names an unknown parameter '%s'", fn, si, n), 2) end
      lo[i], hi[i], x0[i] = spec[n].lo, spec[n].hi, current[n]
    end
    for _, k in ipairs(st.targets) do
      if not targets[k] then error(string.format("%s: stage %d names an unknown target '%s'", fn, si, k), 2) end
    end
    local function at(x)
      local p = {}
      for k, v in pairs(current) do p[k] = v end
      for i, n in ipairs(st.params) do p[n] = x[i] end
      return macros_at(p)
    end
    local r
    if method == "least_squares" then
      -- log(m / target): a macro-property that goes as a power of the parameters is then
      -- linear in their logarithms, so a secant step lands on it; near the target it is
      -- the relative misfit
      local function residuals(x)
        local m, out = at(x), {}
        for i, k in ipairs(st.targets) do
          local v = m[k]
          if type(v) ~= "number" or not (v > 0) then
            error(string.format("%s: evaluate returned %s for '%s'; least_squares needs macro-properties > 0 (or "
              .. "method = 'nelder_mead')", fn, tostring(v), k), 0)
          end
          out[i] = math.sqrt(weights[k] or 1) * math.log(v / targets[k])
        end
        return out
      end
      local J0 = {}
      for i, k in ipairs(st.targets) do
        J0[i] = {}
        for j, n in ipairs(st.params) do J0[i][j] = slope[k .. "/" .. n] end
      end
      r = optimize.least_squares(residuals, x0, lo, hi, { rtol = t.rtol or 0.01, xtol = t.xtol or 1e-6,
                                                          max_evals = t.max_evals or 100, jacobian = J0 })
      for i, k in ipairs(st.targets) do
        for j, n in ipairs(st.params) do
          if r.jacobian[i][j] ~= nil then slope[k .. "/" .. n] = r.jacobian[i][j] end
        end
      end
    else
      r = optimize.nelder_mead(function(x) return misfit(at(x), st.targets) end, x0, lo, hi,
                               { xtol = t.xtol or 1e-4, ftol = t.ftol or 1e-10, max_evals = t.max_evals or 100 })
    end
    for i, n in ipairs(st.params) do current[n] = r.x[i] end
    report[si] = { params = st.params, targets = st.targets, misfit = misfit(cache[key_of(names, current)], st.targets),
                   evals = r.evals, converged = r.converged }
  end
  local best = macros_at(current)
  return { params = current, macros = best, misfit = misfit(best, all_targets), runs = runs, cached = cached,
           stages = report }
end

-- A sensitivity sweep: run(value) -> macros for each value; returns {{value, macros}, ...}.
function calibrate.sweep(values, run)
  local rows = {}
  for i, v in ipairs(values) do rows[i] = { v, run(v) } end
  return rows
end

-- Linear extrapolation of each macro-property of a sweep over the coarsening factor to
-- `at` (1: the real grain size), as thesis Table 4-7 does from Table 4-6. Returns
-- {macro = {value, slope, r2}}.
function calibrate.extrapolate(rows, at)
  at = at or 1
  if #rows < 2 then error("calibrate.extrapolate: needs at least two rows {cf, macros}", 2) end
  local out = {}
  for name in pairs(rows[1][2]) do
    local xs, ys = {}, {}
    for i, r in ipairs(rows) do xs[i], ys[i] = r[1], r[2][name] end
    local a, b, r2 = line_fit(xs, ys)
    out[name] = { value = a + b * at, slope = b, r2 = r2 }
  end
  return out
end

return calibrate
