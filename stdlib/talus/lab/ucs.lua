-- The unconfined compression (UCS) test of thesis 4.3.1: platens tangent to the farthest
-- grains, moved together at a constant strain rate; axial stress from the platen
-- forces; strain three ways, reported side by side: from the platens (which includes
-- the seating gap), integrated from the strain rate in a measurement sphere, and from
-- sensor balls (an axial pair and two lateral pairs); stop after the peak when the stress
-- has fallen to a fraction of it. Compression positive throughout.
local analysis = require "talus.lab.analysis"
local platens = require "talus.lab.platens"
local loading = require "talus.lab.loading"
local report = require "talus.lab.report"
local gauge = require "talus.gauge"
local options = require "talus.options"
local checkpoint = require "talus.lab.checkpoint"

local ucs = {}

local COLUMNS = { "time", "strain_platen", "strain_sphere", "strain_gauge", "lateral_sphere", "lateral_gauge",
                  "stress", "deviator", "lateral_stress", "cracks" }
ucs.COLUMNS = COLUMNS

-- The part of the loading curve that E and nu are read from: window = {from, to}, fractions
-- of the peak (default {0.4, 0.6}: the tangent at 50 %, ISRM's E_t50). Returns the options
-- of analysis.modulus and analysis.poisson, and the window. The tests call it before they
-- touch the model, so a bad window leaves the model as it was, and hand both to ucs.axial
-- (as t.fit and t.window).
function ucs.window(t, fn)
  local w = t.window
  if w == nil then return { at = 0.5, width = 0.1 }, { 0.4, 0.6 } end
  if type(w) ~= "table" or type(w[1]) ~= "number" or type(w[2]) ~= "number" or #w ~= 2 then
    error(fn .. ": window must be {from, to}, two fractions of the peak stress", 3)
  end
  if not (w[1] >= 0 and w[1] < w[2] and w[2] <= 1) then
    error(string.format("%s: window {%g, %g} needs 0 <= from < to <= 1", fn, w[1], w[2]), 3)
  end
  return { at = 0.5 * (w[1] + w[2]), width = 0.5 * (w[2] - w[1]) }, { w[1], w[2] }
end

-- Sensor balls: an axial pair at +-0.4 L from the centre, lateral pairs at +-0.8 of the
-- half-width along x and along y, in the mid-plane.
local function sensors(m, g, group)
  local c, a, bx, by = g.center, 0.4 * g.length, 0.8 * g.half_width[1], 0.8 * g.half_width[2]
  return gauge.sensors(m, {
    { c[1], c[2], c[3] + a }, { c[1], c[2], c[3] - a },
    { c[1] + bx, c[2], c[3] }, { c[1] - bx, c[2], c[3] },
    { c[1], c[2] + by, c[3] }, { c[1], c[2] - by, c[3] },
  }, group)
end

local UCS_OPTIONS = { "model", "group", "rate", "platen", "area", "stop", "max_strain", "every", "sphere_radius",
                      "out", "max_steps", "label", "ramp", "progress", "min_cracks", "window" }
ucs.OPTIONS = UCS_OPTIONS

-- The axial loading stage, shared with the confined test (t: its options, with fn, fit
-- and window from ucs.window, resumable, the test's checkpoint, and before, what the test
-- did before this stage, saved in the checkpoint with it): platens p (already placed)
-- close at t.rate; the stress is the platen load over `area`; `confining` (0 for UCS) is
-- subtracted to give the deviatoric stress that E and nu are read from. Strains start
-- from zero here.
function ucs.axial(m, t, g, p, area, confining)
  local group = t.group or "grains"
  local rate = loading.check(t, t.fn)
  local max_strain = t.max_strain or 0.05
  local sphere = { sphere = { center = g.center,
                              radius = t.sphere_radius or 0.8 * math.min(g.radius, 0.5 * g.length) } }
  local s = sensors(m, g, group)
  local cracks0, strain0 = m.crack_count, platens.strain(p)
  local speed = rate * g.length

  local c = {}
  for _, k in ipairs(COLUMNS) do c[k] = {} end
  local ea, el = 0, 0  -- sphere strains, integrated (trapezoidal rule between records)
  local last_t, last_rate = m.time, m:measure(sphere).strain_rate
  local function record()
    local x = m:measure(sphere)
    local now = x.strain_rate
    local dt = m.time - last_t
    ea = ea - 0.5 * (now[3][3] + last_rate[3][3]) * dt
    el = el - 0.25 * (now[1][1] + now[2][2] + last_rate[1][1] + last_rate[2][2]) * dt
    last_t, last_rate = m.time, now
    local stress = platens.load(p) / area
    local i = #c.time + 1
    c.time[i], c.stress[i], c.cracks[i] = m.time, stress, m.crack_count - cracks0
    c.deviator[i] = stress - confining
    c.lateral_stress[i] = -0.5 * (x.stress[1][1] + x.stress[2][2])
    c.strain_platen[i] = platens.strain(p) - strain0
    c.strain_sphere[i], c.lateral_sphere[i] = ea, el
    c.strain_gauge[i] = -s:axial_strain(1, 2)
    c.lateral_gauge[i] = -0.5 * (s:axial_strain(3, 4) + s:axial_strain(5, 6))
    return stress
  end
  local run = loading.run{ model = m, test = t, geometry = g,
                           speed = function(f) platens.move(p, f * speed) end, record = record,
                           done = function() return c.strain_platen[#c.time] >= max_strain end, fn = t.fn,
                           checkpoint = t.resumable,
                           -- the sensors, strain and crack origins too: a confined test
                           -- resumes without redoing its hydrostatic stage
                           progress = function()
                             return { c = c, ea = ea, el = el, last_t = last_t, last_rate = last_rate,
                                      sensors = s:state(), cracks0 = cracks0, strain0 = strain0, before = t.before }
                           end,
                           resume = function(v)
                             c, ea, el, last_t, last_rate = v.c, v.ea, v.el, v.last_t, v.last_rate
                             s, cracks0, strain0 = gauge.from_state(m, v.sensors), v.cracks0, v.strain0
                           end }

  local r = { peak = run.peak, stopped = run.stopped, steps = run.steps, area = area, length = g.length,
              radius = g.radius, curve = c, modulus = {}, poisson = {}, confining = confining,
              window = t.window }
  for _, src in ipairs({ "sphere", "gauge", "platen" }) do
    local e = analysis.modulus(c["strain_" .. src], c.deviator, t.fit)
    r.modulus[src] = { tangent = e.tangent, secant = e.secant, peak_strain = e.peak_strain }
  end
  r.E, r.E_secant, r.peak_strain = r.modulus.sphere.tangent, r.modulus.sphere.secant, r.modulus.sphere.peak_strain
  for _, src in ipairs({ "sphere", "gauge" }) do
    local ok, nu = pcall(analysis.poisson, c["strain_" .. src], c["lateral_" .. src], c.deviator, t.fit)
    r.poisson[src] = ok and nu or nil
  end
  r.nu = r.poisson.sphere
  r.cracks = run.cracks
  return r
end

-- Runs the test along z. Options: model, group ("grains"), rate (axial strain rate, 1/s,
-- 0.1), platen = {emod, kratio, fric} (platens.options: emod defaults to the sample's
-- recorded bond modulus), area (default pi R^2 of the sample's radius), stop
-- (0.7: after the peak, stop when the stress is below this fraction of it), max_strain
-- (platen strain, 0.05), every (steps between records, 20), sphere_radius (0.8 of the
-- smaller of the radius and half the length), window ({0.4, 0.6}: E and nu are the slopes
-- over the points between these fractions of the peak; secant E to the window's middle),
-- ramp (steps over which the platens speed up), max_steps, out (path prefix for
-- .csv/.png/.txt; nil: no files), label, checkpoint and checkpoint_every (a resumable
-- test: talus.lab.checkpoint).
function ucs.run(t)
  local fn = "lab.ucs"
  options.check(t, fn, checkpoint.with_options(UCS_OPTIONS))
  local fit, window = ucs.window(t, fn)
  local m = options.need(t, "model", fn)
  local ck = checkpoint.open(t, fn, m)
  local g = platens.geometry(m, t.group or "grains", 3)
  local p = platens.place(m, g, platens.options(m, t, fn), fn)
  local o = setmetatable({ fn = fn, fit = fit, window = window, resumable = ck }, { __index = t })
  local r = ucs.axial(m, o, g, p, t.area or math.pi * g.radius ^ 2, 0)
  platens.remove(p)
  r.ucs = r.peak
  if t.out then r.files = ucs.write(t.out, r, t.label or "UCS test") end
  return r
end

-- Writes prefix.csv (the curves), prefix.png (stress against the three axial strains and
-- the lateral strains) and prefix.txt (the report). Returns {csv, png, txt}.
function ucs.write(prefix, r, label)
  local function mpa(x) return string.format("%.4g MPa", x * 1e-6) end
  local function gpa(x) return string.format("%.4g GPa", x * 1e-9) end
  local rows = {
    { r.confining > 0 and "peak axial stress" or "UCS", mpa(r.peak) },
    { "confining stress", r.confining > 0 and string.format("%s applied, %s read in the sphere at the start",
        mpa(r.confining), mpa(r.curve.lateral_stress[1])) or "none" },
    { "sample", string.format("length %.4g m, radius %.4g m, area %.4g m^2", r.length, r.radius, r.area) },
  }
  local w = r.window
  local where = (w[1] == 0.4 and w[2] == 0.6) and "tangent at 50 %%"
    or string.format("slope over %g-%g %%%% of the peak", 100 * w[1], 100 * w[2])
  for _, src in ipairs({ "sphere", "gauge", "platen" }) do
    local e = r.modulus[src]
    rows[#rows + 1] = { "E (" .. src .. ")", string.format(where .. " %s, secant %s, peak strain %.4g %%",
      gpa(e.tangent), gpa(e.secant), 100 * e.peak_strain) }
  end
  for _, src in ipairs({ "sphere", "gauge" }) do
    rows[#rows + 1] = { "Poisson's ratio (" .. src .. ")", r.poisson[src] and string.format("%.4f", r.poisson[src]) or "n/a" }
  end
  return report.test_files(prefix, r, { label = label, columns = COLUMNS, rows = rows,
    series = {
      { x = "strain_platen", y = "stress", title = "axial, platens", scale_x = 100, scale_y = 1e-6 },
      { x = "strain_sphere", y = "stress", title = "axial, measurement sphere", scale_x = 100, scale_y = 1e-6 },
      { x = "strain_gauge", y = "stress", title = "axial, sensor balls", scale_x = 100, scale_y = 1e-6 },
      { x = "lateral_sphere", y = "stress", title = "lateral, measurement sphere", scale_x = 100, scale_y = 1e-6 },
      { x = "lateral_gauge", y = "stress", title = "lateral, sensor balls", scale_x = 100, scale_y = 1e-6 },
    }, xlabel = "strain (%), compression positive", ylabel = "axial stress (MPa)" })
end

return ucs
