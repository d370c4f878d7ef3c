-- Samples several Lua test files build (not a test file itself: ctest runs test_*.lua).
-- Load it with dofile, from the directory of the test file:
--   local fixtures = dofile((debug.getinfo(1, "S").source:match("^@(.*)/[^/]*$") or ".") .. "/fixtures.lua")
local talus = require "talus"
local fixtures = {}

-- Radii uniform in 0.8-1.2 mm, drawn until the solid volume is reached (what
-- genesis.pack needs of a PSD: sample_volume).
fixtures.uniform_psd = {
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

-- A simple cubic lattice of nx x nx x nz balls of radius R (group "grains"),
-- parallel-bonded with no linear part: each column is a chain of bonds of stiffness
-- k = pb_kn pi R^2, so its Young's modulus is k / (2R) over the cell area (2R)^2 and, with
-- no lateral coupling, nu = 0. o: R, nx, nz, K (pb_kn), each defaulting to fixtures.LATTICE.
fixtures.LATTICE = { R = 1e-3, nx = 4, nz = 8, K = 1e14 }
function fixtures.lattice(o)
  o = o or {}
  local d = fixtures.LATTICE
  local R, nx, nz, K = o.R or d.R, o.nx or d.nx, o.nz or d.nz, o.K or d.K
  local m = talus.model{ seed = 1 }
  m:contact_model{ model = "linearpbond", type = "ball-ball", gap = 1e-9, kn = 0, ks = 0, pb_kn = K, pb_ks = K / 2,
                   pb_ten = 1e12, pb_coh = 1e12 }
  for k = 0, nz - 1 do for j = 0, nx - 1 do for i = 0, nx - 1 do
    m:ball{ pos = {2 * R * i, 2 * R * j, R + 2 * R * k}, radius = R, damp = 0.7, group = "grains" }
  end end end
  m:update_forces()
  m:bond{ gap = { -1, 1e-9 } }
  return m
end

-- A small flat-jointed sample from genesis in a vessel (the options of genesis.vessel
-- without model and modulus): joints with tensile strength fixtures.TEN and cohesion
-- 10 TEN, E = 0.1 GPa, seed 5.
-- Each vessel is packed once per test process: later calls restore the saved sample
-- (a restore is exact, so they get the same model a new packing would give).
fixtures.TEN = 1e5
local packed = setmetatable({}, { __gc = function(t) for _, f in pairs(t) do os.remove(f) end end })
local function vessel_key(vessel)
  local keys, parts = {}, {}
  for k in pairs(vessel) do keys[#keys + 1] = k end
  table.sort(keys)
  for _, k in ipairs(keys) do
    local v = vessel[k]
    parts[#parts + 1] = k .. "=" .. (type(v) == "table" and table.concat(v, ",") or tostring(v))
  end
  return table.concat(parts, ";")
end
function fixtures.flat_jointed(vessel)
  local key = vessel_key(vessel)
  if packed[key] then return talus.restore(packed[key]) end
  local m = talus.model{ seed = 5 }
  vessel.model, vessel.modulus = m, 1e8
  local v = talus.genesis.vessel(vessel)
  talus.genesis.pack{ model = m, vessel = v, psd = fixtures.uniform_psd, pressure = 1e5, emod = 1e8 }
  talus.genesis.finalise{ model = m, vessel = v, gap_ratio = 0.1, bond = { model = "flatjoint", fj_emod = 1e8,
    fj_kratio = 2, fj_nal = 3, fj_ten = fixtures.TEN, fj_coh = 10 * fixtures.TEN, fj_fric = 0.5 } }
  local file = os.tmpname()
  os.remove(file)
  packed[key] = file .. ".h5"
  m:save(packed[key])
  return m
end

return fixtures
