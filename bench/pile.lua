-- The pile of benchmark case 1, shared by bench/run.lua and bench/granular_peers.lua:
-- n frictional balls (radii uniform in 0.4-0.6 mm, density 2650) dropped from a grid into
-- a box (solid fraction 0.45 of its lower third), settled with damping. Returns the box
-- side (the box is side x side x 3 side).
local pile = {}

function pile.side(n) return (n * (4 / 3 * math.pi * 0.5e-3 ^ 3) / 0.45) ^ (1 / 3) end

function pile.settle(m, n)
  local side = pile.side(n)
  m:wall_box{ name = "box", lo = { 0, 0, 0 }, hi = { side, side, 3 * side } }
  m:contact_model{ model = "linear", kn = 1e4, ks = 1e4, fric = 0.5, dp_nratio = 0.1 }
  local per = math.floor(side / 1.25e-3)
  local pos, rad = {}, {}
  local k = 0
  while #rad < n do
    for j = 0, per - 1 do for i = 0, per - 1 do
      if #rad < n then
        pos[#pos + 1] = (i + 0.5) * side / per; pos[#pos + 1] = (j + 0.5) * side / per
        pos[#pos + 1] = (k + 0.5) * 1.25e-3
        rad[#rad + 1] = m:random(0.4e-3, 0.6e-3)
      end
    end end
    k = k + 1
  end
  m:create_balls{ pos = pos, radius = rad, density = 2650, damp = 0.3 }
  m:solve{ ratio = 1e-2, max_ratio = 1, steps = 20000 }
  return side
end

return pile
