-- Servo walls: the adaptive force servo reaches its target on a small packing and holds
-- it within 1 %; a stress target is the force over the wall's area.
local talus = require "talus"
local test = require "talus.test"

local function column_model()
  local R = 1e-3
  local m = talus.model{ seed = 1 }
  m:contact_model{ model = "linear", kn = 1e5, ks = 1e5, fric = 0.5 }
  for k = 0, 2 do for j = 0, 3 do for i = 0, 3 do
    m:ball{ pos = {2 * R * i, 2 * R * j, R + 2 * R * k}, radius = R, damp = 0.7 }
  end end end
  m:wall_plane{ name = "floor", origin = {3 * R, 3 * R, 0}, normal = {0, 0, 1}, size = 0.02 }
  local top = m:wall_plane{ name = "top", origin = {3 * R, 3 * R, 6 * R + 1e-4}, normal = {0, 0, -1}, size = 0.02 }
  return m, top
end

test.case("the adaptive servo reaches and holds its target force within 1 %", function()
  local m, top = column_model()
  local F = 2.0
  top:servo{ force = F, axis = {0, 0, -1}, max_speed = 0.05 }
  m:cycle(4000)
  local worst = 0
  for _ = 1, 200 do
    m:cycle(1)
    worst = math.max(worst, math.abs(top.force.z - F) / F)  -- the balls push the wall up
  end
  test.is_true(worst < 0.01, "largest error over 200 steps " .. worst)
  test.is_true(top.stiffness > 0, "the wall's contact stiffness is known")
end)

test.case("a stress target is force over area; bad servo options are errors", function()
  local m, top = column_model()
  local s = 5e3
  top:servo{ stress = s, axis = {0, 0, -1}, max_speed = 0.05 }
  m:cycle(4000)
  test.near(top.force.z, s * top.area, 0.01, "load = stress * area")
  test.raises(function() top:servo{ force = 1, stress = 1 } end, "exactly one of 'force'")
  test.raises(function() top:servo{ force = 1, alpha = 2 } end, "alpha")
end)
