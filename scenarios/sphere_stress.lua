-- What a measurement sphere reads in a hydrostatically packed sample, between frictionless
-- walls and in a periodic cell (docs/genesis.md, "Measuring inside a sample"): grains of
-- radius 0.8-1.2 mm packed by grain scaling to `pressure` in a cube of `size` mean grain
-- diameters, once per seed in each vessel; spheres of 0.4 L (walls) and 0.45 L
-- (periodic: at the centre and at a corner, through the faces) against the applied
-- stress (the walls' force over their area; the cell's own stress). Writes
-- sphere_stress.csv. About a minute a sample at the defaults on two threads.
--   talus run scenarios/sphere_stress.lua [seeds=1,2,3] [size=15] [pressure=1e5] --out out/sphere
local talus = require "talus"
local p = talus.param_table{ seeds = "1,2,3", size = 15, pressure = 1e5, tolerance = 0.01 }
local seeds = {}
for s in p.seeds:gmatch("[^,]+") do seeds[#seeds + 1] = math.tointeger(tonumber(s)) or error("seeds: whole numbers", 0) end
local psd = talus.psd.bins{ diameters = {1.6e-3, 2.4e-3}, fractions = {1} }
local L = p.size * 2e-3

local function pressure(s) return -(s[1][1] + s[2][2] + s[3][3]) / 3 end
local cols = { seed = {}, vessel = {}, grains = {}, applied = {}, sphere = {}, at = {}, error = {} }
local function row(seed, vessel, grains, applied, sphere, at)
  local n = #cols.seed + 1
  cols.seed[n], cols.vessel[n], cols.grains[n], cols.applied[n] = seed, vessel, grains, applied
  cols.sphere[n], cols.at[n], cols.error[n] = sphere, at, sphere / applied - 1
  print(string.format("seed %d  %-8s  %5d grains  applied %.5g Pa  sphere (%s) %.5g Pa  %+.2f %%", seed, vessel, grains,
                      applied, at, sphere, 100 * (sphere / applied - 1)))
end

for _, seed in ipairs(seeds) do
  for _, shape in ipairs{ "box", "periodic" } do
    local m = talus.model{ seed = seed }
    local v = talus.genesis.vessel{ model = m, shape = shape, lo = {0, 0, 0}, hi = {L, L, L}, modulus = 1e8 }
    local r = talus.genesis.pack{ model = m, vessel = v, psd = psd, pressure = p.pressure, emod = 1e8,
                                  ratio = 1e-4, tolerance = p.tolerance }
    if shape == "box" then
      local wall = 0
      for _, w in ipairs(v.walls) do wall = wall + math.abs(w.force.x) + math.abs(w.force.y) + math.abs(w.force.z) end
      wall = wall / (6 * L * L)
      local s = m:measure{ sphere = { center = {L / 2, L / 2, L / 2}, radius = 0.4 * L } }
      row(seed, "walls", r.balls, wall, pressure(s.stress), "centre")
    else
      local cell = pressure(m:measure(v.region).stress)
      for _, at in ipairs{ { "centre", {L / 2, L / 2, L / 2} }, { "corner", {0, 0, 0} } } do
        local s = m:measure{ sphere = { center = at[2], radius = 0.45 * L } }
        row(seed, "periodic", r.balls, cell, pressure(s.stress), at[1])
      end
    end
  end
end
local lines = { "seed,vessel,grains,applied,sphere,at,error" }
for i = 1, #cols.seed do
  lines[#lines + 1] = string.format("%d,%s,%d,%.10g,%.10g,%s,%.6g", cols.seed[i], cols.vessel[i], cols.grains[i],
                                    cols.applied[i], cols.sphere[i], cols.at[i], cols.error[i])
end
print("wrote " .. require("talus.files").write_atomic(talus.out("sphere_stress.csv"), table.concat(lines, "\n") .. "\n",
                                                      "sphere_stress"))
