-- Rigid confinement for the confined test, for comparison with the flexible membrane
-- (thesis 4.3.1, after Wang and Tonon 2009): n plane walls tangent to the cylinder,
-- each servo-controlled along its inward normal to the confining stress times its face
-- (the polygon side, 2 R tan(pi/n), times the platens' current gap). Same interface as
-- lab/membrane.lua: build, confine, remove.
local confining_walls = {}

local GROUP = "lab.confining"

-- o: emod (grain-wall contact modulus), count (16). Walls are made here; their contact
-- rule must come before the platens' (the first matching rule wins).
function confining_walls.build(m, g, o)
  local n = o.count or 16
  m:contact_rule{ name = "lab.confining-grain", type = "ball-facet", groups = GROUP, model = "linear", emod = o.emod,
                  kratio = 1, fric = 0 }
  local c, walls = g.center, {}
  local side = 2 * g.radius * math.tan(math.pi / n)
  for i = 0, n - 1 do
    local a = 2 * math.pi * i / n
    local nx, ny = math.cos(a), math.sin(a)
    walls[i + 1] = m:wall_plane{ name = string.format("lab.confining.%d", i + 1),
      origin = { c[1] + g.radius * nx, c[2] + g.radius * ny, c[3] }, normal = { -nx, -ny, 0 },
      size = 1.5 * math.max(g.length, side), group = GROUP }
  end
  return { walls = walls, side = side, count = n }
end

-- Servo every wall to sigma * side * (the platens' current gap), the target renewed
-- every 100 steps as the sample shortens.
function confining_walls.confine(m, cw, sigma, p)
  local function target()
    local lo, hi = p.bottom.pivot.z, p.top.pivot.z
    for i, w in ipairs(cw.walls) do
      local a = 2 * math.pi * (i - 1) / cw.count
      w:servo{ force = sigma * cw.side * (hi - lo), axis = { -math.cos(a), -math.sin(a), 0 }, max_speed = cw.max_speed }
    end
  end
  cw.max_speed = cw.max_speed or math.huge
  target()
  cw.callback = m:every(100, target)
end

function confining_walls.remove(m, cw)
  if cw.callback then m:remove_callback(cw.callback) end
  for _, w in ipairs(cw.walls) do w:servo(nil); w:delete() end
end

return confining_walls
