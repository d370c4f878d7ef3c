-- The confined (triaxial) test of thesis 4.3.1 with a flexible membrane: the membrane
-- (lab/membrane.lua) applies the confining stress sigma3 around the cylinder while
-- servo-controlled platens bring the axial stress to sigma3 too; once the sample holds
-- that hydrostatic state, the platens close at a constant strain rate as in the UCS test
-- (lab/ucs.lua). E and nu are read from the deviatoric stress sigma1 - sigma3.
local platens = require "talus.lab.platens"
local membrane = require "talus.lab.membrane"
local confining_walls = require "talus.lab.confining_walls"
local ucs = require "talus.lab.ucs"
local checkpoint = require "talus.lab.checkpoint"
local options = require "talus.options"

local triaxial = {}

-- Options: those of lab.ucs, plus confining (sigma3, Pa, required), confinement
-- ("membrane", or "walls": rigid servo walls, lab/confining_walls.lua), membrane =
-- {radius (0.5 of the mean grain radius), emod (the platens')}, walls = {count (16), emod},
-- settle_steps (most steps for the hydrostatic stage, 20000), checkpoint and
-- checkpoint_every (a resumable test with the membrane: talus.lab.checkpoint; saved
-- during the axial stage, a resume skips the hydrostatic one). Returns what lab.ucs returns with peak (sigma1 at failure),
-- confining, deviator_peak, confining_measured (the mean lateral stress over the
-- sample's cross-section at the end of the hydrostatic stage), settled (the stage met
-- its criteria) and settle_steps.
function triaxial.run(t)
  local fn = "lab.triaxial"
  local allowed = { "confining", "membrane", "settle_steps", "confinement", "walls" }
  for _, k in ipairs(checkpoint.with_options(ucs.OPTIONS)) do allowed[#allowed + 1] = k end
  options.check(t, fn, allowed)
  local fit, window = ucs.window(t, fn)
  local m = options.need(t, "model", fn)
  -- The rigid walls' servos are code (m:every), not kept in a checkpoint; the membrane's
  -- pressure layer is.
  if t.checkpoint ~= nil and t.confinement == "walls" then
    error(fn .. ": checkpoint needs the membrane (confinement = \"membrane\"): the walls' servos are not saved", 2)
  end
  local ck = checkpoint.open(t, fn, m)
  local before = ck and ck.saved and ck.saved.test.before
  local sigma3 = options.need(t, "confining", fn)
  if not (type(sigma3) == "number" and sigma3 > 0 and sigma3 < math.huge) then
    error(fn .. ": confining must be a positive stress (Pa)", 2)
  end
  local group = t.group or "grains"
  local platen = platens.options(m, t, fn)
  local g = platens.geometry(m, group, 3)
  local area = t.area or math.pi * g.radius ^ 2
  -- the confinement first: its rules must come before the platens' (the first match wins)
  local kind = t.confinement or "membrane"
  local side, mb
  if kind == "membrane" then
    local mo = t.membrane or {}
    side = membrane
    mb = membrane.build(m, g, { radius = mo.radius or 0.5 * g.mean_radius, emod = mo.emod or platen.emod,
                                density = m:get("density", group)[1] })
  elseif kind == "walls" then
    local wo = t.walls or {}
    side = confining_walls
    mb = confining_walls.build(m, g, { emod = wo.emod or platen.emod, count = wo.count })
    mb.max_speed = 10 * (t.rate or 0.1) * g.radius
  else
    error(fn .. ": confinement must be \"membrane\" or \"walls\", got " .. tostring(kind), 2)
  end
  local p = platens.place(m, g, platen, fn)
  side.confine(m, mb, sigma3, p)

  -- hydrostatic stage: both platens servo to sigma3, until the platen stress is within
  -- 1 % of it and the lateral stress in the sample within 2 %, twice in a row
  -- (a force target: the platens are larger than the sample; at most ten times the
  -- loading speed)
  local speed_cap = 10 * (t.rate or 0.1) * g.length
  p.top:servo{ force = sigma3 * area, axis = { 0, 0, -1 }, max_speed = speed_cap }
  p.bottom:servo{ force = sigma3 * area, axis = { 0, 0, 1 }, max_speed = speed_cap }
  -- The confinement is read over the sample's cross-section (a cylinder of the sample's
  -- radius over its middle 60 %): a small sample is too heterogeneous for a sphere inside
  -- it to show 2 % (898 grains, 8 across: the sphere of 0.5 R read -13 % and -9 % in x
  -- and y, the cross-section -1.5 % to -2.9 %). The cross-section reads low by about a
  -- sixth of the grain radius over R: the membrane balls sit in the gaps between the outer
  -- grains, inside the radius R its force shares are taken on (11 grains across: -1.3 %).
  local c = g.center
  local section = { cylinder = { base = { c[1], c[2], g.lo + 0.2 * g.length }, top = { c[1], c[2], g.hi - 0.2 * g.length },
                                 radius = g.radius } }
  local settle, steps, good, lateral = t.settle_steps or 20000, 0, 0, 0
  if before then steps, good, lateral = before.steps, before.good, before.lateral end
  while not before and steps < settle and good < 2 do
    m:cycle(500)
    steps = steps + 500
    local s = m:measure(section).stress
    lateral = -0.5 * (s[1][1] + s[2][2])
    local axial = platens.load(p) / area
    if t.progress then
      print(string.format("  hydrostatic stage, step %d: axial %.4g Pa, lateral in the sample %.4g Pa", steps, axial,
        lateral))
    end
    if math.abs(axial - sigma3) < 0.01 * sigma3 and math.abs(lateral - sigma3) < 0.02 * sigma3 then
      good = good + 1
    else
      good = 0
    end
  end
  p.top:servo(nil); p.bottom:servo(nil)

  local o = setmetatable({ fn = fn, fit = fit, window = window, resumable = ck,
                           before = { steps = steps, good = good, lateral = lateral } }, { __index = t })
  local r = ucs.axial(m, o, g, p, area, sigma3)
  platens.remove(p)
  side.remove(m, mb)
  r.deviator_peak = r.peak - sigma3
  r.confining_measured, r.settle_steps, r.settled = lateral, steps, good >= 2
  r.membrane_balls = kind == "membrane" and mb.count or nil
  r.confinement = kind
  if t.out then r.files = ucs.write(t.out, r, t.label or string.format("Confined test, %.3g MPa", sigma3 * 1e-6)) end
  return r
end

return triaxial
