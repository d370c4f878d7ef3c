-- Measurement regions (m:measure): porosity with exact overlap volumes, strain rate of
-- an affine velocity field, average stress against the load on a lattice and the wall
-- stress of a hydrostatically packed sample, between walls and in a periodic cell,
-- coordination.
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

test.case("in a hydrostatically packed sample the vessel's stress is the wall stress; a central sphere reads it", function()
  -- 4,000 grains packed by grain scaling to 0.1 MPa in a frictionless box of 15 grain
  -- diameters, equilibrated to a mean force ratio of 1e-3 (6,100 steps; 1e-4 took 17,730
  -- and read the same within the tolerances below)
  local fixtures = dofile((debug.getinfo(1, "S").source:match("^@(.*)/[^/]*$") or ".") .. "/fixtures.lua")
  local L = 0.03
  local m = talus.model{ seed = 4 }
  local v = talus.genesis.vessel{ model = m, shape = "box", lo = {0, 0, 0}, hi = {L, L, L}, modulus = 1e8 }
  local r = talus.genesis.pack{ model = m, vessel = v, psd = fixtures.uniform_psd, pressure = 1e5, emod = 1e8,
                                ratio = 1e-3 }
  test.is_true(r.balls > 3500, r.balls .. " grains")
  local wall = 0
  for _, w in ipairs(v.walls) do wall = wall + math.abs(w.force.x) + math.abs(w.force.y) + math.abs(w.force.z) end
  wall = wall / (6 * L * L)
  local function pressure(x) local s = x.stress; return -(s[1][1] + s[2][2] + s[3][3]) / 3 end
  -- Every contact inside a region around the whole vessel, wall contacts included: the
  -- sum of f (x) l over them is the wall forces times the box size, exactly in static
  -- equilibrium (the unbalanced forces left at ratio 1e-3 are the difference: measured
  -- 2e-4 at seed 4, -9e-5 and 1.4e-4 at seeds 3 and 5).
  local e = 1e-3
  local all = m:measure{ box = { lo = {-e, -e, -e}, hi = {L + e, L + e, L + e} } }
  test.near(pressure(all) * all.volume / L ^ 3, wall, 1e-3, "the whole vessel's stress is the wall stress")
  -- The walls order the grains beside them into a looser layer that carries less than the
  -- wall stress, so the interior carries more: the outermost tenth of the box on each side
  -- (about 1.5 grain diameters, with the wall contacts) reads below the wall stress and
  -- the cube inside it above (measured at seeds 3, 4, 5: shell -0.2 to -6.0 %, cube +0.2
  -- to +5.8 %; at ratio 1e-4 and 22 grain diameters instead of 15 the sphere below still
  -- read +2.9 to +4.8 %).
  local function sum(lo, hi)
    local x = m:measure{ box = { lo = {lo, lo, lo}, hi = {hi, hi, hi} } }
    return pressure(x) * x.volume
  end
  local inner = sum(0.1 * L, 0.9 * L)
  local shell = (sum(-e, L + e) - inner) / (L ^ 3 - (0.8 * L) ^ 3)
  test.is_true(shell < wall, string.format("the wall layer carries less: %.4g < %.4g Pa", shell, wall))
  test.is_true(inner / (0.8 * L) ^ 3 > wall, "the interior carries more")
  -- So a central sphere of radius 0.4 L (about 1,100 grains) reads the wall stress within
  -- that excess (measured: +0.4, +2.4, +6.1 % at seeds 3, 4, 5), its components within
  -- the scatter of a frictionless packing over 1,100 grains (at seed 4: -0.2 to +5.7 %;
  -- at seed 5 up to +8.2 %).
  local sphere = m:measure{ sphere = { center = {L / 2, L / 2, L / 2}, radius = 0.4 * L } }
  test.is_true(sphere.balls > 1000, sphere.balls .. " grains in the sphere")
  test.near(pressure(sphere), wall, 0.07, "the central sphere reads the wall stress")
  for a = 1, 3 do test.near(-sphere.stress[a][a], wall, 0.09, "sigma_" .. a .. a) end
end)

test.case("in a periodic cell packed hydrostatically a measurement sphere reads the applied stress within 4 %", function()
  -- The same grains as above (seed 4, 15 grain diameters, ratio 1e-3) packed in a
  -- periodic cell: no walls, so no wall layer, and the stress the cell carries is the
  -- applied one. A sphere then reads it up to the scatter of the force network alone:
  -- measured over seeds 1 to 6, at ratios 1e-3 and 3e-4, with the time step from double
  -- and from single-precision stiffnesses (which alone moved seed 4's centre reading from
  -- -0.8 to +2.6 %), spheres of 0.45 L at the centre, the corner and off-centre: 48
  -- readings from -3.1 to +2.9 %, RMS 1.25 %; hence 4 %. (Between walls the same sphere
  -- reads +2 to +5 % too much: the test above.) The cell itself reads +2.4 to +3.9 %
  -- above the target at 1e-3 (the packing stops within its tolerance).
  local fixtures = dofile((debug.getinfo(1, "S").source:match("^@(.*)/[^/]*$") or ".") .. "/fixtures.lua")
  local L = 0.03
  local m = talus.model{ seed = 4 }
  local v = talus.genesis.vessel{ model = m, shape = "periodic", lo = {0, 0, 0}, hi = {L, L, L} }
  local r = talus.genesis.pack{ model = m, vessel = v, psd = fixtures.uniform_psd, pressure = 1e5, emod = 1e8,
                                ratio = 1e-3 }
  test.is_true(r.converged, "packed to the target pressure")
  test.is_true(r.balls > 3500, r.balls .. " grains")
  local function pressure(x) local s = x.stress; return -(s[1][1] + s[2][2] + s[3][3]) / 3 end
  local cell = m:measure(v.region)
  test.near(pressure(cell), 1e5, 0.05, "the cell's stress is the packing's")
  test.equal(cell.balls, r.balls, "the cell's box holds every grain")
  -- at the centre, and at the corner, where the sphere reaches through all six faces
  for _, c in ipairs{ {L / 2, L / 2, L / 2}, {0, 0, 0} } do
    local sphere = m:measure{ sphere = { center = c, radius = 0.45 * L } }
    test.is_true(sphere.balls > 1400, sphere.balls .. " grains in the sphere")
    test.near(pressure(sphere), pressure(cell), 0.04, "the sphere at {" .. table.concat(c, ", ") .. "} reads the applied stress")
  end
end)
