-- The Brazilian (indirect tension) test: a disc squeezed across a diameter between two
-- platens; the tensile strength is sigma_t = 2 P / (pi D t) at the peak load P
-- (verification.md, "Lab-test formulas"; ISRM 1978).
local analysis = require "talus.lab.analysis"
local platens = require "talus.lab.platens"
local loading = require "talus.lab.loading"
local report = require "talus.lab.report"
local options = require "talus.options"
local checkpoint = require "talus.lab.checkpoint"

local brazilian = {}

local COLUMNS = { "time", "closure", "load", "stress", "cracks" }

-- Options: model, group ("grains"), axis (loading direction, "x"), disc_axis ("z"), rate
-- (platen closure per second as a fraction of the diameter, 0.1), platen = {emod, ...}
-- (platens.options),
-- diameter and thickness (default: the sample's extent along axis and disc_axis), stop
-- (0.7), every (20), ramp, max_steps, out (path prefix), label, checkpoint and
-- checkpoint_every (a resumable test: talus.lab.checkpoint).
function brazilian.run(t)
  local fn = "lab.brazilian"
  options.check(t, fn, checkpoint.with_options{ "model", "group", "axis", "disc_axis", "rate", "platen", "diameter",
                                                 "thickness", "stop", "every", "ramp", "max_steps", "out", "label",
                                                 "progress", "min_cracks" })
  local m = options.need(t, "model", fn)
  local group = t.group or "grains"
  local a, d = platens.axis(t.axis or "x", fn), platens.axis(t.disc_axis or "z", fn)
  if a == d then error(fn .. ": the loading axis must lie in the disc's plane (axis ~= disc_axis)", 2) end
  local rate = loading.check(t, fn)
  local ck = checkpoint.open(t, fn, m)
  local g = platens.geometry(m, group, a)
  local D, thick = t.diameter or g.length, t.thickness or 2 * g.half_width[d]
  local p = platens.place(m, g, platens.options(m, t, fn), fn)
  local cracks0 = m.crack_count
  local c = {}
  for _, k in ipairs(COLUMNS) do c[k] = {} end
  local function record()
    local i = #c.time + 1
    local P = math.max(0, platens.load(p))
    c.time[i], c.closure[i], c.load[i], c.cracks[i] = m.time, platens.closure(p), P, m.crack_count - cracks0
    c.stress[i] = analysis.brazilian_strength(P, D, thick)
    return P
  end
  local run = loading.run{ model = m, test = t, geometry = g,
                           speed = function(f) platens.move(p, f * rate * D) end, record = record, fn = fn,
                           checkpoint = ck, progress = function() return { c = c } end,
                           resume = function(s) c = s.c end }
  platens.remove(p)
  local r = { strength = analysis.brazilian_strength(math.max(0, run.peak), D, thick), peak_load = run.peak,
              diameter = D, thickness = thick, stopped = run.stopped, steps = run.steps, curve = c,
              cracks = run.cracks }
  if t.out then r.files = brazilian.write(t.out, r, t.label or "Brazilian test") end
  return r
end

-- Writes prefix.csv, prefix.png (load against platen closure) and prefix.txt.
function brazilian.write(prefix, r, label)
  return report.test_files(prefix, r, { label = label, columns = COLUMNS,
    series = { { x = "closure", y = "load", title = "platen load", scale_x = 1e3, scale_y = 1e-3 } },
    xlabel = "platen closure (mm)", ylabel = "load (kN)",
    rows = { { "tensile strength", string.format("%.4g MPa (2P/(pi D t))", r.strength * 1e-6) },
             { "peak load", string.format("%.4g N", r.peak_load) },
             { "disc", string.format("diameter %.4g m, thickness %.4g m", r.diameter, r.thickness) } } })
end

return brazilian
