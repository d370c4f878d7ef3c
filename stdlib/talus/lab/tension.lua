-- The direct tension test of thesis 4.3.1 (figure 4-12): thin layers of grains at both
-- ends of the sample (the grips) are pulled apart at a constant strain rate; the stress
-- is read in a measurement sphere at the centre, and its peak is the tensile strength.
-- The grips' velocities are fixed (all three components: glued grips). Tension positive.
local platens = require "talus.lab.platens"
local loading = require "talus.lab.loading"
local report = require "talus.lab.report"
local options = require "talus.options"
local checkpoint = require "talus.lab.checkpoint"
local range = require("talus.core").range

local tension = {}

local COLUMNS = { "time", "strain", "stress", "cracks" }

-- Options: model, group ("grains"), rate (grip separation per second as a fraction of
-- the length, 0.1), grip (thickness of each grip layer, 1.5 mean grain diameters),
-- sphere_radius (0.8 of the smaller of the radius and a quarter of the length, clear of
-- the grips), stop (0.7), every (20), ramp, max_steps, out (path prefix), label,
-- checkpoint and checkpoint_every (a resumable test: talus.lab.checkpoint). The sample's
-- axis is z.
function tension.run(t)
  local fn = "lab.direct_tension"
  options.check(t, fn, checkpoint.with_options{ "model", "group", "rate", "grip", "sphere_radius", "stop", "every",
                                                 "ramp", "max_steps", "out", "label", "progress", "min_cracks" })
  local m = options.need(t, "model", fn)
  local group = t.group or "grains"
  local rate = loading.check(t, fn)
  local ck = checkpoint.open(t, fn, m)
  local g = platens.geometry(m, group, 3)
  local grip = t.grip or 3 * g.mean_radius
  if not (type(grip) == "number" and grip > 0 and 2 * grip < g.length) then
    error(fn .. ": grip must be a positive thickness, less than half the sample's length", 2)
  end
  local big = 10 * (g.radius + g.length)
  local c0 = g.center
  local in_sample = range.group(group)
  local top = range.box{ lo = { c0[1] - big, c0[2] - big, g.hi - grip }, hi = { c0[1] + big, c0[2] + big, g.hi + big } }
  local bottom = range.box{ lo = { c0[1] - big, c0[2] - big, g.lo - big }, hi = { c0[1] + big, c0[2] + big, g.lo + grip } }
  m:group("lab.grip.top", in_sample * top)
  m:group("lab.grip.bottom", in_sample * bottom)
  m:set("vel", { 0, 0, 0 }, "lab.grip.top"); m:set("vel", { 0, 0, 0 }, "lab.grip.bottom")
  m:fix("vel", "lab.grip.top"); m:fix("vel", "lab.grip.bottom")
  local sphere = { sphere = { center = c0, radius = t.sphere_radius or 0.8 * math.min(g.radius, 0.25 * g.length) } }
  local L0 = g.length - 2 * grip
  -- the grips move rigidly: one ball of each gives their separation (no copy of the grip
  -- layers' positions per record)
  local top_id, bottom_id = m:ids("lab.grip.top")[1], m:ids("lab.grip.bottom")[1]
  if not (top_id and bottom_id) then error(fn .. ": a grip layer holds no grains (grip " .. grip .. " m)", 2) end
  local top_ball, bottom_ball = m:find_ball(top_id), m:find_ball(bottom_id)
  local function separation() return top_ball.pos[3] - bottom_ball.pos[3] end
  local z0 = separation()
  local cracks0 = m.crack_count
  local c = {}
  for _, k in ipairs(COLUMNS) do c[k] = {} end
  local function record()
    local i = #c.time + 1
    local s = m:measure(sphere).stress[3][3]
    c.time[i], c.strain[i], c.stress[i], c.cracks[i] = m.time, (separation() - z0) / L0, s, m.crack_count - cracks0
    return s
  end
  local function speed(f)
    local v = 0.5 * f * rate * L0
    m:set("vel", { 0, 0, v }, "lab.grip.top"); m:set("vel", { 0, 0, -v }, "lab.grip.bottom")
  end
  local run = loading.run{ model = m, test = t, geometry = g, speed = speed, record = record, fn = fn,
                           checkpoint = ck, progress = function() return { c = c } end,
                           resume = function(s) c = s.c end }
  m:free("vel", "lab.grip.top"); m:free("vel", "lab.grip.bottom")
  local r = { strength = run.peak, stopped = run.stopped, steps = run.steps, grip = grip, curve = c,
              cracks = run.cracks }
  if t.out then r.files = tension.write(t.out, r, t.label or "Direct tension test") end
  return r
end

-- Writes prefix.csv, prefix.png (sphere stress against grip strain) and prefix.txt.
function tension.write(prefix, r, label)
  return report.test_files(prefix, r, { label = label, columns = COLUMNS,
    series = { { x = "strain", y = "stress", title = "axial stress, measurement sphere", scale_x = 100, scale_y = 1e-6 } },
    xlabel = "strain between the grips (%), tension positive", ylabel = "axial stress (MPa)",
    rows = { { "tensile strength", string.format("%.4g MPa", r.strength * 1e-6) },
             { "grips", string.format("%.4g m thick", r.grip) } } })
end

return tension
