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
           center = c, callback = nil }
end

-- Applies the confining stress `sigma` every step: each ball gets sigma * arc * (the
-- part of its row's height inside the platens' gap), towards the axis. gap() returns
-- the current lo, hi of the platens.
function membrane.confine(m, mb, sigma, gap)
  local cx, cy, h = mb.center[1], mb.center[2], 0.5 * mb.height
  local function update()
    local lo, hi = gap()
    local pos = m:get("pos", GROUP)
    local f = {}
    for i = 1, #pos, 3 do
      local dx, dy, z = pos[i] - cx, pos[i + 1] - cy, pos[i + 2]
      local d = math.sqrt(dx * dx + dy * dy)
      local share = math.max(0, math.min(z + h, hi) - math.max(z - h, lo))
      local F = d > 0 and sigma * mb.arc * share / d or 0
      f[i], f[i + 1], f[i + 2] = -F * dx, -F * dy, 0
    end
    m:set("applied_force", f, GROUP)
  end
  update()
  mb.callback = m:every(1, update, "before")
end

function membrane.remove(m, mb)
  if mb.callback then m:remove_callback(mb.callback) end
  m:delete_balls(GROUP)
end

return membrane
