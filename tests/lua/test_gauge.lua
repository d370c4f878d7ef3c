-- Sensor balls and gauge grains: the nearest balls are picked, and the strains of an
-- affinely deformed sample equal the imposed strain.
local talus = require "talus"
local test = require "talus.test"

local function lattice(n, h)
  local m = talus.model{ timestep = 1e-3 }
  for k = 0, n - 1 do for j = 0, n - 1 do for i = 0, n - 1 do
    m:ball{ pos = {h * i, h * j, h * k}, radius = 0.3 * h, fix = "all" }
  end end end
  return m
end

test.case("sensors are the balls nearest to the points", function()
  local m = lattice(5, 1)
  local g = talus.gauge.sensors(m, { {0.1, 0.2, -0.1}, {3.9, 4.2, 2.6} })
  test.equal(g:ball(1).pos.z, 0)
  test.equal(tostring(g:ball(2).pos), tostring(talus.vec(4, 4, 3)))
end)

test.case("gauge strains of an affine deformation equal the imposed strain", function()
  local m = lattice(6, 1)
  local g = talus.gauge.grid(m, {1, 1, 1}, {4, 4, 4}, {3, 3, 4})
  local pair = talus.gauge.sensors(m, { {0, 0, 0}, {5, 5, 5} })
  -- velocity field v = E x with a constant diagonal strain rate, for a time t
  local e = { 2e-3, -1e-3, -4e-3 }
  for b in m:balls() do b.vel = {e[1] * b.pos.x, e[2] * b.pos.y, e[3] * b.pos.z} end
  m:cycle(10)
  local t = m.time
  for a = 1, 3 do
    -- positions grow as x (1 + e t): the engineering strain is e t exactly
    test.near(g:grid_strain(a), e[a] * t, 1e-9, "axis " .. a)
  end
  test.near(g:volumetric_strain(), (e[1] + e[2] + e[3]) * t, 1e-9, "volumetric")
  -- along the diagonal: L/L0 = |(1 + e t) x| / |x|
  local s = math.sqrt(((1 + e[1] * t) ^ 2 + (1 + e[2] * t) ^ 2 + (1 + e[3] * t) ^ 2) / 3) - 1
  test.near(pair:axial_strain(1, 2), s, 1e-9, "diagonal extensometer")
  test.near(pair:displacement(2).z, 5 * e[3] * t, 1e-9, "displacement of a sensor")
end)

test.case("in a periodic domain a sensor that goes through a face is read from where it started", function()
  local m = talus.model{ timestep = 1e-3, domain = { lo = {0, 0, 0}, hi = {1, 1, 1}, condition = "periodic" } }
  m:ball{ pos = {0.3, 0.5, 0.5}, radius = 0.01, vel = {1, 0, 0}, fix = "all" }
  m:ball{ pos = {0.7, 0.5, 0.5}, radius = 0.01, vel = {2, 0, 0}, fix = "all" }
  local g = talus.gauge.sensors(m, { {0.3, 0.5, 0.5}, {0.7, 0.5, 0.5} })
  m:cycle(200)  -- 0.2 s: the second ball is at x = 1.1, put back at 0.1
  test.near(m:find_ball(g.ids[2]).pos.x, 0.1, 1e-9, "the ball itself came back in through x = 0")
  test.near(g:displacement(2).x, 0.4, 1e-9, "displacement: the real travel")
  test.near(g:axial_strain(1, 2), ((1.1 - 0.5) - 0.4) / 0.4, 1e-9, "strain between the sensors, through the face")
end)
