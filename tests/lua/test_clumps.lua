-- Clumps from Lua: creation, mass of a two-pebble clump, rigid motion, replacing balls by
-- clumps, checkpoints, and errors.
local talus = require "talus"
local test = require "talus.test"

test.case("a clump of two touching pebbles: mass, free flight and rigid pebbles", function()
  local m = talus.model{ timestep = 1e-4 }
  local k = m:clump{ pebbles = { { pos = {-1, 0, 0}, radius = 1 }, { pos = {1, 0, 0}, radius = 1 } },
                     density = 1000, vel = {1, 0, 0}, spin = {0, 0, 2}, grid = 96 }
  local c = m:clump_info(k)
  test.near(c.mass, 2 * 1000 * 4 / 3 * math.pi, 5e-3, "mass")
  local e0 = c.kinetic_energy
  m:cycle(5000)
  local c2 = m:clump_info(k)
  test.near(c2.pos.x, c.pos.x + 0.5, 1e-12, "the centre of mass moves at its velocity")
  test.near(c2.kinetic_energy, e0, 1e-6, "energy of free rotation about a principal axis")
  local a, b = m:find_ball(c.pebbles[1]), m:find_ball(c.pebbles[2])
  test.near((b.pos - a.pos):norm(), 2, 1e-12, "pebbles keep their distance")
  test.near(b.spin.z, 2, 1e-12, "pebbles spin with the clump")
  test.raises(function() a:delete() end, "pebbles cannot be deleted on their own")
  test.raises(function() m:clump{ pebbles = { { pos = {0, 0, 0}, radius = -1 } } } end, "radius")
end)

test.case("balls replaced by clumps of a template: same volume and centre, saved and restored", function()
  local m = talus.model{ seed = 5, gravity = {0, 0, -9.81} }
  m:wall_plane{ name = "floor", origin = {6e-3, 4e-3, 0}, normal = {0, 0, 1}, size = 0.05 }
  m:contact_model{ type = "ball-ball", model = "linear", kn = 1e4, ks = 1e4, fric = 0.5 }
  m:contact_model{ type = "ball-facet", model = "linear", kn = 1e4, ks = 1e4, fric = 0.5 }
  for i = 1, 20 do
    m:ball{ pos = {(i % 5) * 3e-3, math.floor(i / 5) * 3e-3, 2e-3}, radius = 1e-3, density = 2000, group = "grains" }
  end
  local balls_volume = 20 * 4 / 3 * math.pi * 1e-9
  local n = m:replace_by_clumps{ template = { { pos = {0, 0, 0}, radius = 1 }, { pos = {0.8, 0, 0}, radius = 0.7 } },
                                 range = "grains" }
  test.equal(n, 20, "every grain replaced")
  local mass = 0
  for k = 1, n do mass = mass + m:clump_info(k).mass end
  test.near(mass, 2000 * balls_volume, 1e-12, "the clumps have the balls' mass")
  test.equal(m:count("grains"), 40, "the pebbles keep the balls' group")
  m:cycle(2000)
  local path = test.out_dir("clumps") .. "/clumps.h5"
  m:save(path)
  local r = talus.restore(path)
  m:cycle(500)
  r:cycle(500)
  for k = 1, n do
    local a, b = m:clump_info(k), r:clump_info(k)
    test.equal(b.pos.z, a.pos.z, "restored clump " .. k .. " continues bit-identically")
    test.equal(b.angular_momentum.x, a.angular_momentum.x, "and spins the same")
  end
  test.raises(function() m:replace_by_clumps{ template = { { pos = {0, 0, 0}, radius = 0 } } } end, "radius")
  test.raises(function() m:replace_by_clumps{ templat = {} } end, "template")
  test.equal(m:replace_by_clumps{ template = { { pos = {0, 0, 0}, radius = 1 } }, range = "grains" }, 0,
             "pebbles are not replaced again")
end)
