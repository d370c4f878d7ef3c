-- Clumps from Lua: creation, mass of a two-pebble clump, rigid motion, and errors.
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
  test.raises(function() m:save(test.out_dir("clumps") .. "/clump.h5") end,
              "clumps are not saved in checkpoints yet")
end)
