-- Grain-scaling genesis: the packing reaches the material pressure within its tolerance,
-- the same seed gives the same sample, and bad options are errors.
local talus = require "talus"
local test = require "talus.test"

-- Radii uniform in 0.8-1.2 mm, drawn until the solid volume is reached.
local uniform_psd = {
  sample_volume = function(_, V, u)
    local out, total = {}, 0
    while total < V do
      local r = 0.8e-3 + 0.4e-3 * u()
      out[#out + 1] = r
      total = total + 4 / 3 * math.pi * r ^ 3
    end
    return out
  end,
}

local function pack(seed)
  local m = talus.model{ seed = seed }
  local v = talus.genesis.vessel{ model = m, shape = "box", lo = {0, 0, 0}, hi = {0.014, 0.014, 0.014}, modulus = 1e8 }
  local r = talus.genesis.pack{ model = m, vessel = v, psd = uniform_psd, pressure = 1e5, emod = 1e8, tolerance = 0.03 }
  return m, v, r
end

test.case("grain scaling reaches the material pressure within the tolerance", function()
  local m, v, r = pack(3)
  test.is_true(r.converged, "converged")
  test.near(r.pressure, 1e5, 0.03, "pressure in the measurement region")
  test.near(talus.genesis.pressure(m, v), r.pressure, 1e-12, "reported pressure is the measured one")
  test.is_true(r.balls > 300, "a few hundred grains (" .. r.balls .. ")")
  test.is_true(r.coordination > 4, "a connected packing (coordination " .. r.coordination .. ")")
  -- the same seed gives the same sample, bit for bit
  local m2 = pack(3)
  local a, b = m:get("pos"), m2:get("pos")
  test.equal(#a, #b)
  local same = true
  for i = 1, #a do same = same and a[i] == b[i] end
  test.is_true(same, "same seed, same sample")
end)

test.case("genesis options are checked", function()
  local m = talus.model{}
  test.raises(function() talus.genesis.vessel{ model = m, shape = "sphere", radius = 1 } end, "unknown shape 'sphere'")
  test.raises(function() talus.genesis.vessel{ model = m, shape = "cylinder", radius = 1 } end, "missing option 'height'")
  local v = talus.genesis.vessel{ model = m, shape = "box", lo = {0, 0, 0}, hi = {1, 1, 1} }
  test.raises(function() talus.genesis.pack{ model = m, vessel = v, psd = uniform_psd, presure = 1 } end, "unknown option 'presure'")
end)
