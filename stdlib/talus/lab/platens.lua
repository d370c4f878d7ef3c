-- Platens for the lab tests: the sample's extent from its balls, and two rigid plane
-- walls tangent to the farthest grains at both ends of a loading axis (thesis 4.3.1:
-- "the wall positions tangent to these balls"), moved together at a constant strain
-- rate, half the speed each. Grain-platen contacts are linear and frictionless unless
-- told otherwise, with their own contact rule (walls in group "lab.platen").
local options = require "talus.options"

local platens = {}

local AXES = { x = 1, y = 2, z = 3 }

-- An axis given as 1, 2, 3 or "x", "y", "z"; returns its index.
function platens.axis(a, fn)
  local k = AXES[a] or a
  if k ~= 1 and k ~= 2 and k ~= 3 then error(fn .. ": axis must be \"x\", \"y\" or \"z\", got " .. tostring(a), 3) end
  return k
end

-- The extent of the balls in `group` along axis a (m:extent, a pass over the engine's
-- arrays): lo and hi (ball surfaces), length, the centre (mid-way between lo and hi
-- along a, the mean of the ball centres across), the radius of the smallest a-parallel
-- cylinder about that centre holding every ball, the half-widths along the other two
-- axes (half_width[k] for axis k), and the mean ball radius.
function platens.geometry(m, group, a)
  if m:count(group) == 0 then error("lab: no balls in group '" .. tostring(group) .. "'", 3) end
  local e = m:extent(a, group)
  local c, half = e.center, e.half_width
  return { axis = a, lo = e.lo[a], hi = e.hi[a], length = e.length, center = { c[1], c[2], c[3] }, radius = e.radius,
           half_width = { half[1], half[2], half[3] }, mean_radius = e.mean_radius }
end

-- A test's platen options (t.platen: emod, kratio, fric), with emod, when not given, the
-- modulus the sample's bonds were installed with (talus.genesis.finalise records it:
-- m:meta "genesis.bond.fj_emod" or "genesis.bond.pb_emod"): a grain-platen stiffness near
-- the grains' avoids chatter.
local PLATEN_OPTIONS = { "emod", "kratio", "fric" }
function platens.options(m, t, fn)
  local o = t.platen or {}
  options.check(o, fn .. ": platen", PLATEN_OPTIONS)
  if o.emod ~= nil then return o end
  local emod = tonumber(m:meta("genesis.bond.fj_emod") or m:meta("genesis.bond.pb_emod"))
  if not emod then
    error(fn .. ": platen = {emod = E} is required (grain-platen contact modulus, Pa; a stiffness near the grains' "
          .. "avoids chatter): the sample records no bond modulus (m:meta genesis.bond.fj_emod or pb_emod)", 3)
  end
  return { emod = emod, kratio = o.kratio, fric = o.fric }
end

-- Two platens tangent to the sample at both ends of geom.axis: returns top (at hi,
-- pushing towards lo) and bottom (at lo), walls "platen.top" and "platen.bottom". opts
-- (platens.options): emod (grain-platen contact modulus), kratio (1), fric (0).
function platens.place(m, geom, opts, fn)
  local emod = opts.emod
  if type(emod) ~= "number" or not (emod > 0) then
    error(fn .. ": platen.emod must be a number > 0 (grain-platen contact modulus, Pa), got " .. tostring(emod), 3)
  end
  m:contact_rule{ name = "lab.platen", type = "ball-facet", groups = "lab.platen", model = "linear", emod = emod,
                  kratio = opts.kratio or 1, fric = opts.fric or 0 }
  local size = 4 * math.max(geom.radius, geom.length)
  local a = geom.axis
  local n = { 0, 0, 0 }
  n[a] = 1
  local o_top, o_bottom = { table.unpack(geom.center) }, { table.unpack(geom.center) }
  o_top[a], o_bottom[a] = geom.hi, geom.lo
  local top = m:wall_plane{ name = "platen.top", origin = o_top, normal = { -n[1], -n[2], -n[3] }, size = size,
                            group = "lab.platen" }
  local bottom = m:wall_plane{ name = "platen.bottom", origin = o_bottom, normal = n, size = size, group = "lab.platen" }
  return { top = top, bottom = bottom, axis = a, length = geom.length }
end

-- Axial load on the platens (compression positive): the mean of what the two feel.
function platens.load(p) return 0.5 * (p.top.force[p.axis] - p.bottom.force[p.axis]) end

-- How far the platens have closed (m), and that as a strain of the initial length.
function platens.closure(p) return p.bottom.disp[p.axis] - p.top.disp[p.axis] end
function platens.strain(p) return platens.closure(p) / p.length end

-- Moves the platens together (speed > 0) or apart (speed < 0), half the speed each.
function platens.move(p, speed)
  local v = { 0, 0, 0 }
  v[p.axis] = 0.5 * speed
  p.bottom.velocity = v
  p.top.velocity = { -v[1], -v[2], -v[3] }
end

function platens.remove(p) p.top:delete(); p.bottom:delete() end

return platens
