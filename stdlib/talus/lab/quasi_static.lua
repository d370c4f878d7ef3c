-- The quasi-static check (verification.md): rerun a test at half the loading rate from
-- the same sample; if the peak stress changes by less than 2 %, the rate is slow enough.
local options = require "talus.options"

-- Options: model (the sample, saved once to a checkpoint and restored for both runs),
-- run = function(model, rate) -> peak stress, rate, tolerance (0.02), path (checkpoint,
-- default a temporary file). Returns {peak, peak_half, change (relative to the slower
-- run), passed}.
return function(t)
  local fn = "lab.quasi_static"
  options.check(t, fn, { "model", "run", "rate", "tolerance", "path" })
  local m, run, rate = options.need(t, "model", fn), options.need(t, "run", fn), options.need(t, "rate", fn)
  if type(run) ~= "function" then error(fn .. ": run must be a function(model, rate) returning the peak stress", 2) end
  local tol = t.tolerance or 0.02
  local path = t.path or require("talus.files").temp_path(".h5")
  m:save(path)
  local restore = require("talus.core").restore
  local peak = run(restore(path), rate)
  local half = run(restore(path), 0.5 * rate)
  if not t.path then os.remove(path) end
  local change = math.abs(peak - half) / math.abs(half)
  return { peak = peak, peak_half = half, change = change, passed = change < tol, rate = rate }
end
