-- Measurement regions (m:measure): porosity with exact overlap volumes, strain rate of
-- an affine velocity field, average stress against the load on a lattice, coordination.
local talus = require "talus"
local test = require "talus.test"
local pi = math.pi

local function ball_volume(r) return 4 / 3 * pi * r ^ 3 end
-- Two-cap formula for the overlap of spheres (r at distance d from a sphere of radius R).
local function caps(r, R, d)
  local x = (d * d - r * r + R * R) / (2 * d)  -- the intersection plane, from R's centre
  local h1, h2 = R - x, r - (d - x)
  return pi * h1 * h1 * (3 * R - h1) / 3 + pi * h2 * h2 * (3 * r - h2) / 3
end

test.case("porosity of a few balls, two overlapping and one cut by the sphere, is exact", function()
  local m = talus.model{}
  m:contact_model{ model = "linear", kn = 1 }
  m:ball{ pos = {0, 0, 0}, radius = 0.2 }
  m:ball{ pos = {0.3, 0, 0}, radius = 0.2 }       -- overlaps the first by a lens
  m:ball{ pos = {0, 1, 0}, radius = 0.3 }         -- centre on the region's surface
  m:ball{ pos = {0, -0.55, 0.1}, radius = 0.15 }  -- inside, alone
  m:ball{ pos = {3, 0, 0}, radius = 0.5 }         -- outside
  m:update_forces()
  local x = m:measure{ sphere = { center = {0, 0, 0}, radius = 1 } }
  -- the lens of two equal balls r at distance d: 2 caps of height r - d/2
  local h = 0.2 - 0.15
  local lens = 2 * pi * h * h * (3 * 0.2 - h) / 3
  local solid = 2 * ball_volume(0.2) - lens + caps(0.3, 1, 1) + ball_volume(0.15)
  test.near(x.porosity, 1 - solid / ball_volume(1), 1e-12, "porosity")
  test.equal(x.balls, 4, "balls with their centre inside (the cut one counts: its centre is on the surface)")
end)

test.case("strain rate of an affine velocity field is its symmetric gradient, exactly", function()
  local m = talus.model{}
  local G = { {1e-3, 2e-3, 0}, {-4e-3, 5e-4, 1e-3}, {3e-3, 0, -2e-3} }
  for i = 0, 4 do for j = 0, 4 do for k = 0, 4 do
    local p = { 0.1 * i + 0.01 * j, 0.1 * j, 0.1 * k + 0.02 * i }
    local v = {}
    for a = 1, 3 do v[a] = G[a][1] * p[1] + G[a][2] * p[2] + G[a][3] * p[3] + 0.5 end
    m:ball{ pos = p, radius = 0.01, vel = v }
  end end end
  local x = m:measure{ box = { lo = {-1, -1, -1}, hi = {1, 1, 1} } }
  for a = 1, 3 do for b = 1, 3 do
    local want = 0.5 * (G[a][b] + G[b][a])
    test.is_true(math.abs(x.strain_rate[a][b] - want) < 1e-12, string.format("strain rate [%d][%d]", a, b))
  end end
  test.equal(x.porosity, nil, "porosity only for spheres")
end)

test.case("average stress of a uniaxially strained bonded lattice equals the load over the area", function()
  local R, n, rate = 0.01, 4, 1e-3
  local m = talus.model{ timestep = 1e-6 }
  m:contact_model{ model = "linearpbond", type = "ball-ball", gap = 1e-9, pb_kn = 1e10, pb_ks = 1e10,
                   pb_ten = 1e20, pb_coh = 1e20 }
  for k = 0, n - 1 do for j = 0, n - 1 do for i = 0, n - 1 do
    m:ball{ pos = {2 * R * i, 2 * R * j, 2 * R * k}, radius = R, fix = "all" }
  end end end
  m:update_forces()
  m:bond{ gap = {-1, 1e-9} }
  for b in m:balls() do b.vel = {0, 0, -rate * b.pos.z} end
  m:cycle(500)
  local top = 0
  for b in m:balls(talus.range.halfspace{ point = {0, 0, 2 * R * (n - 1) - R}, normal = {0, 0, 1} }) do
    top = top + b.force.z
  end
  -- a box around every ball centre's cell, from the bottom centres to the top centres
  local x = m:measure{ box = { lo = {-R, -R, 0}, hi = {(2 * n - 1) * R, (2 * n - 1) * R, 2 * R * (n - 1)} } }
  -- equal up to the strain itself (5e-7): the branch vectors are the current ones
  test.near(x.stress[3][3], -top / (2 * n * R) ^ 2, 1e-6, "sigma_zz (tension positive)")
  test.is_true(math.abs(x.stress[1][1]) < 1e-9 * math.abs(x.stress[3][3]), "no lateral stress")
  test.is_true(top > 0, "compressed")
  -- only the vertical bonds carry force: 2 per ball inside, 1 for the top and bottom layers
  local all = m:measure{ box = { lo = {-R, -R, -R}, hi = {2 * n * R, 2 * n * R, 2 * n * R} } }
  test.near(all.coordination, (2 * (n - 2) + 2) / n, 1e-12, "coordination number")
end)
