-- The flexible membrane of thesis 4.3.1 (figure 4-13): a layer of balls smaller than the
-- grains around a cylindrical sample, each pushed towards the axis with the confining
-- stress times its share of the lateral area, the direction updated every step, the
-- balls held along the axis. Membrane balls do not touch each other (a ring of touching
-- balls would carry the pressure in hoop compression instead of passing it to the
-- sample) nor the platens; with the grains they have linear, frictionless contacts. A
-- ball beyond the platens' current gap loses its share, so the shortening sample is
-- confined over its current height only.
local membrane = {}

local GROUP = "lab.membrane"
membrane.GROUP = GROUP

-- Builds the membrane around the sample geometry g (platens.geometry along z) with
-- balls of radius r, contact modulus emod with the grains, density scaled so the small
-- balls do not shorten the time step (density * (r_grain / r)^2). Returns the membrane.
function membrane.build(m, g, o)
  local r, c = o.radius, g.center
  local Rc = g.radius + r                 -- radius of the ball centres: touching the outer grains
  local n = math.max(8, math.floor(math.pi * Rc / r))  -- balls per ring, 2r apart
  local rows = math.max(1, math.floor(g.length / (2 * r)))
  local dz = g.length / rows
  local pos = {}
  for k = 0, rows - 1 do
    local z = g.lo + (k + 0.5) * dz
    local shift = (k % 2) * 0.5          -- alternate rings offset by half a spacing
    for i = 0, n - 1 do
      local a = 2 * math.pi * (i + shift) / n
      pos[#pos + 1] = c[1] + Rc * math.cos(a); pos[#pos + 1] = c[2] + Rc * math.sin(a); pos[#pos + 1] = z
    end
  end
  m:contact_rule{ name = "lab.membrane-membrane", type = "ball-ball", groups = { GROUP, GROUP }, model = "linear",
                  kn = 0, ks = 0 }
  m:contact_rule{ name = "lab.membrane-platen", type = "ball-facet", groups = { GROUP, "lab.platen" },
                  model = "linear", kn = 0, ks = 0 }
  m:contact_rule{ name = "lab.membrane-grain", type = "ball-ball", groups = GROUP, model = "linear", emod = o.emod,
                  kratio = 1, fric = 0 }
  m:create_balls{ pos = pos, radius = r, density = o.density * (g.mean_radius / r) ^ 2, damp = 0.7, group = GROUP }
  m:fix("vz", GROUP)
  return { count = #pos // 3, per_ring = n, rows = rows, arc = 2 * math.pi * g.radius / n, height = dz,
           center = c }
end

-- Applies the confining stress `sigma` every step through the engine's pressure layer
-- (m:pressure_layer): each ball gets sigma * arc * (the part of its row's height between
-- the platens p.bottom and p.top), towards the axis.
function membrane.confine(m, mb, sigma, p)
  mb.layer = m:pressure_layer{ group = GROUP, stress = sigma, arc = mb.arc, height = mb.height,
                               point = { mb.center[1], mb.center[2], 0 }, axis = { 0, 0, 1 },
                               lo_wall = p.bottom, hi_wall = p.top }
end

function membrane.remove(m, mb)
  if mb.layer then m:remove_pressure_layer(mb.layer) end
  m:delete_balls(GROUP)
end

return membrane
