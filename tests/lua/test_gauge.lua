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

test.case("m:nearest: ties go to the lower id, a list gives one id per point, a range restricts", function()
  local m = lattice(3, 1)
  -- (0.5, 0, 0) is as far from the ball at the origin (id 1) as from (1, 0, 0) (id 2)
  test.equal(m:nearest({0.5, 0, 0}), 1)
  test.equal(m:nearest({0.5 + 1e-12, 0, 0}), 2)
  local ids = m:nearest({ {0.5, 0, 0}, {2, 2, 2.4}, {9, 9, 9} })
  test.equal(#ids, 3)
  test.equal(ids[1], 1)
  test.equal(tostring(m:find_ball(ids[2]).pos), tostring(talus.vec(2, 2, 2)))
  test.equal(ids[3], m.ball_count)  -- the far corner (2, 2, 2) is the last ball made
  local upper = talus.range.box{ lo = {-1, -1, 1.5}, hi = {3, 3, 3} }
  test.equal(m:find_ball(m:nearest({0, 0, 0}, upper)).pos.z, 2)
  test.equal(m:nearest({0, 0, 0}, talus.range.box{ lo = {5, 5, 5}, hi = {6, 6, 6} }), nil)
  test.raises(function() m:nearest({ {0, 0, 0} }, "nobody") end, "no balls in the range")
  test.raises(function() m:nearest({ {0, 0, "x"} }) end, "point 1")
end)

test.case("m:extent: box, centre, enclosing cylinder and half-widths of a known set of balls", function()
  local m = talus.model{ timestep = 1e-3 }
  -- four balls on a ring of radius 2 about x = y = 1 in the plane z = 0, one above at z = 3
  m:ball{ pos = {3, 1, 0}, radius = 0.5 }
  m:ball{ pos = {-1, 1, 0}, radius = 0.5 }
  m:ball{ pos = {1, 3, 0}, radius = 0.25 }
  m:ball{ pos = {1, -1, 0}, radius = 0.25 }
  m:ball{ pos = {1, 1, 3}, radius = 1 }
  local function near(v, x, y, z, what)
    for k, want in ipairs({ x, y, z }) do test.near(v[k], want, 1e-14, what .. "[" .. k .. "]") end
  end
  local e = m:extent()
  test.equal(e.count, 5)
  near(e.lo, -1.5, -1.25, -0.5, "lo")
  near(e.hi, 3.5, 3.25, 4, "hi")
  test.equal(e.length, 4.5)
  -- across z the mean of the centres; along z mid-way between lo and hi
  near(e.center, 1, 1, 1.75, "center")
  test.near(e.radius, 2.5, 1e-14, "radius about the z axis through the centre")
  near(e.half_width, 2.5, 2.25, 0, "half_width")
  test.near(e.mean_radius, 0.5, 1e-15, "mean radius")
  -- along x, of the ring alone (a group name is a range)
  for id = 1, 4 do m:find_ball(id):group("ring") end
  local x = m:extent("x", "ring")
  test.equal(x.count, 4)
  test.equal(x.length, 5)
  near(x.center, 1, 1, 0, "ring center")
  test.near(x.radius, 2.25, 1e-14, "ring radius about the x axis")
  near(x.half_width, 0, 2.25, 0.5, "ring half_width")
  test.equal(m:extent(2).length, 4.5)
  test.raises(function() m:extent("w") end, "axis must be")
  test.raises(function() m:extent("z", "nobody") end, "no balls in the range")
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
