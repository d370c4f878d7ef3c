-- The virtual lab tests run on the engine: UCS on a bonded cubic lattice (exact E and
-- nu = 0), UCS, Brazilian and direct tension on small flat-jointed samples from genesis,
-- the quasi-static check, the files every test writes, and bad options.
local talus = require "talus"
local test = require "talus.test"
local lab = talus.lab
local fixtures = dofile((debug.getinfo(1, "S").source:match("^@(.*)/[^/]*$") or ".") .. "/fixtures.lua")

-- the lattice of fixtures.lua (E = k/(2R), nu = 0)
local R, nx, K = fixtures.LATTICE.R, fixtures.LATTICE.nx, fixtures.LATTICE.K
local lattice = fixtures.lattice

test.case("UCS on a bonded cubic lattice: E = k/(2R) from sensors and sphere, nu = 0, platens in series", function()
  local m = lattice()
  local kb = K * math.pi * R ^ 2
  local E = kb / (2 * R)
  -- platen contacts: linear, kn = emod pi r^2 / r; emod chosen so kn = kb. A record
  -- every 2 steps: the lattice rings, and the sphere's strain, integrated from its strain
  -- rate between records, aliases that ringing at the default 20 (3.6 % off at this time
  -- step, 0.07 % at 2).
  local r = lab.ucs{ model = m, rate = 10, max_strain = 1e-3, platen = { emod = kb / (math.pi * R) },
                     area = (2 * R * nx) ^ 2, every = 2 }
  test.equal(r.stopped, "done", "loaded to max_strain (an elastic lattice has no peak)")
  test.near(r.modulus.gauge.tangent, E, 1e-3, "E from the sensor balls")
  test.near(r.modulus.sphere.tangent, E, 1e-2, "E from the measurement sphere's integrated strain rate")
  -- the platen strain also holds the two grain-platen springs: per column 7 bonds and 2
  -- platen springs of the same stiffness over 8 diameters, E_platen / E = (7/9)(8/7) = 8/9
  test.near(r.modulus.platen.tangent, 8 / 9 * E, 1e-2, "E from the platens (series compliance)")
  test.is_true(math.abs(r.poisson.gauge) < 1e-6 and math.abs(r.poisson.sphere) < 1e-6,
               "nu = 0 (" .. r.poisson.gauge .. ", " .. r.poisson.sphere .. ")")
  test.equal(m.wall_count, 0, "platens removed")
  -- an elastic sample has the same modulus over any part of its curve
  local low = lab.ucs{ model = lattice(), rate = 10, max_strain = 1e-3, platen = { emod = kb / (math.pi * R) },
                       area = (2 * R * nx) ^ 2, every = 2, window = { 0.1, 0.4 }, out = test.out_dir("lab") .. "/lattice" }
  test.near(low.modulus.gauge.tangent, E, 1e-3, "E over 10-40 % of the peak")
  test.near(low.modulus.gauge.tangent, r.modulus.gauge.tangent, 1e-3, "the same as around 50 %")
  test.equal(low.window[1], 0.1)
  local txt = assert(io.open(low.files.txt)):read("a")
  test.is_true(txt:find("slope over 10-40 % of the peak", 1, true) ~= nil, "the report names the window")
end)

local TEN, sample = fixtures.TEN, fixtures.flat_jointed
local L = 0.014
local function bar() return sample{ shape = "box", lo = {0, 0, 0}, hi = {L, L, 2 * L} } end

test.case("UCS on a flat-jointed sample: a peak, E and nu agree between sphere and sensors, files", function()
  local m = bar()
  local prefix = test.out_dir("lab") .. "/ucs"
  local r = lab.ucs{ model = m, rate = 5, platen = { emod = 1e8 }, area = L * L, out = prefix, label = "test UCS" }
  test.equal(r.stopped, "post-peak")
  local c = r.curve
  test.is_true(c.stress[#c.stress] < 0.7 * r.ucs, "stopped below 70 % of the peak")
  test.is_true(r.ucs > TEN and r.ucs < 30 * TEN, "UCS " .. r.ucs .. " between the bond's tensile and 30x it")
  test.near(r.modulus.gauge.tangent, r.E, 0.15, "E from sensors and sphere")
  -- (in a sample of 800 grains the two Poisson's ratios differ by sampling alone: over
  -- seeds 1-6 of this fixture, packed with fire_dt 1 and 2, by -0.11 to +0.02)
  test.is_true(r.nu > 0.1 and r.nu < 0.45 and math.abs(r.poisson.gauge - r.nu) < 0.12,
               string.format("nu %.3f (sphere), %.3f (sensors)", r.nu, r.poisson.gauge))
  test.is_true(r.cracks.total > 0 and r.cracks.tension + r.cracks.shear == r.cracks.total, "cracks by mode")
  -- the CSV holds every record
  local f = assert(io.open(r.files.csv))
  local header, rows = f:read("l"), 0
  for _ in f:lines() do rows = rows + 1 end
  f:close()
  test.equal(header, "time,strain_platen,strain_sphere,strain_gauge,lateral_sphere,lateral_gauge,stress,deviator,"
    .. "lateral_stress,cracks")
  test.equal(rows, #c.stress)
  local txt = assert(io.open(r.files.txt)):read("a")
  test.is_true(txt:find(string.format("%.4g MPa", r.ucs * 1e-6), 1, true) ~= nil, "report states the UCS")
  if r.files.png then
    local png = assert(io.open(r.files.png, "rb")):read(8)
    test.equal(png, "\137PNG\r\n\26\n", "a PNG plot")
  end
end)

-- A test stopped half way (here by a callback raising an error, as a killed run would
-- stop) and run again with the same checkpoint path ends as if it had never stopped
-- (saving after every record, one per 100 steps, to keep the test short).
local function resumed(run, curve_keys, name)
  local path = test.out_dir("lab") .. "/" .. name .. "_checkpoint"
  os.remove(path .. ".h5")
  local whole = run(bar(), nil)
  local m = bar()
  m:every(1000, function(mm) if mm.step >= 1000 * math.floor(whole.steps / 2000) then error("stopped here") end end)
  local ok, err = pcall(run, m, path)
  test.is_true(not ok and tostring(err):find("stopped here", 1, true) ~= nil, "the first run stopped half way")
  test.is_true(io.open(path .. ".h5") ~= nil, "and left its checkpoint")
  local again = run(bar(), path)
  test.equal(again.steps, whole.steps)
  for _, k in ipairs(curve_keys) do
    test.equal(#again.curve[k], #whole.curve[k], k .. " records")
    for i = 1, #whole.curve[k] do test.equal(again.curve[k][i], whole.curve[k][i], k .. "[" .. i .. "]") end
  end
  test.is_true(io.open(path .. ".h5") == nil, "the finished test removed its checkpoint")
  return whole, again
end

test.case("a UCS test stopped half way resumes from its checkpoint and ends bit-identically", function()
  local whole, again = resumed(function(m, path)
    return lab.ucs{ model = m, rate = 5, platen = { emod = 1e8 }, area = L * L, every = 100,
                    checkpoint = path, checkpoint_every = 0 }
  end, require("talus.lab.ucs").COLUMNS, "ucs")
  test.equal(again.ucs, whole.ucs)
  test.equal(again.E, whole.E)
  test.equal(again.cracks.total, whole.cracks.total)
  test.is_true(whole.cracks.total > 0, "cracks before and after the stop")
end)

test.case("a direct tension test resumes from its checkpoint; a checkpoint of another sample is refused", function()
  local whole, again = resumed(function(m, path)
    return lab.direct_tension{ model = m, rate = 2, every = 100, checkpoint = path, checkpoint_every = 0 }
  end, { "time", "strain", "stress", "cracks" }, "tension")
  test.equal(again.strength, whole.strength)
  -- a checkpoint left by a test on the bar, offered to a test on the lattice
  local path = test.out_dir("lab") .. "/other_checkpoint"
  local m = bar()
  local start = m.step  -- (the sample's own steps: stopped 200 steps into the test, after its first save)
  m:every(10, function(mm) if mm.step >= start + 200 then error("stopped here") end end)
  pcall(lab.direct_tension, { model = m, rate = 2, checkpoint = path, checkpoint_every = 0 })
  test.is_true(io.open(path .. ".h5") ~= nil, "the test on the bar left its checkpoint")
  local other = lattice()
  local n = other.ball_count
  test.raises(function() lab.ucs{ model = other, rate = 10, platen = { emod = 1e8 }, checkpoint = path } end,
              "belongs to another test or sample")
  test.equal(other.ball_count, n, "the model is left as it was")
  os.remove(path .. ".h5")
  test.raises(function() lab.ucs{ model = other, platen = { emod = 1e8 }, checkpoint = 5 } end,
              "checkpoint must be a file path")
  test.raises(function() lab.ucs{ model = other, platen = { emod = 1e8 }, checkpoint = path, checkpoint_every = -1 } end,
              "checkpoint_every must be a number")
end)

test.case("Brazilian test: sigma_t = 2P/(pi D t) of the peak load, from the disc's own size", function()
  local m = sample{ shape = "cylinder", radius = 0.01, height = 0.005 }
  local r = lab.brazilian{ model = m, rate = 5, platen = { emod = 1e8 } }
  test.equal(r.stopped, "post-peak")
  local P = 0
  for _, x in ipairs(r.curve.load) do P = math.max(P, x) end
  test.near(r.peak_load, P, 1e-15, "peak load")
  test.near(r.strength, 2 * P / (math.pi * r.diameter * r.thickness), 1e-14)
  test.near(r.diameter, 0.02, 0.02, "diameter from the grains")
  test.near(r.thickness, 0.005, 0.05, "thickness from the grains")
  test.is_true(r.strength > 0.2 * TEN and r.strength < 3 * TEN, "strength " .. r.strength .. " near the bonds'")
end)

test.case("direct tension: the grips pull, tensile cracks, and the quasi-static check passes", function()
  local m = bar()
  local q = lab.quasi_static{ model = m, rate = 2, run = function(s, rate)
    local r = lab.direct_tension{ model = s, rate = rate }
    test.equal(r.stopped, "post-peak")
    test.is_true(r.cracks.tension > 5 * r.cracks.shear, "tension cracks dominate")
    return r.strength
  end }
  test.is_true(q.peak > 0.2 * TEN and q.peak < 1.5 * TEN, "strength " .. q.peak .. " below the bonds'")
  test.is_true(q.passed, string.format("halving the rate changed the peak by %.2f %%", 100 * q.change))
end)

test.case("without platen = {emod}, the platens take the modulus the sample's bonds were installed with", function()
  local kb = K * math.pi * R ^ 2
  local function run(m, platen)
    return lab.ucs{ model = m, rate = 10, max_strain = 2e-4, platen = platen, every = 50 }
  end
  local given = run(lattice(), { emod = kb / (math.pi * R) })
  local m = lattice()
  m:meta("genesis.bond.pb_emod", kb / (math.pi * R))  -- as talus.genesis.finalise records it
  local recorded = run(m)
  test.equal(recorded.steps, given.steps)
  test.equal(recorded.curve.stress[#recorded.curve.stress], given.curve.stress[#given.curve.stress])
  test.is_true(given.curve.stress[#given.curve.stress] > 0, "the sample was loaded")
end)

test.case("lab test options are checked", function()
  local m = lattice()
  test.raises(function() lab.ucs{ model = m, rtae = 1, platen = { emod = 1e9 } } end, "did you mean rate")
  test.raises(function() lab.ucs{ model = m } end, "platen = {emod = E} is required")
  test.raises(function() lab.ucs{ model = m, platen = { emood = 1e9 } } end, "did you mean emod")
  test.raises(function() lab.ucs{ model = m, platen = { emod = 1e9 }, stop = 1.5 } end, "0 < stop < 1")
  test.raises(function() lab.brazilian{ model = m, platen = { emod = 1e9 }, axis = "z" } end, "disc's plane")
  test.raises(function() lab.direct_tension{ model = m, grip = 1 } end, "less than half")
  test.raises(function() lab.ucs{ model = m, group = "none", platen = { emod = 1e9 } } end, "no balls in group")
  test.raises(function() lab.ucs{ model = m, platen = { emod = 1e9 }, window = { 0.6, 0.4 } } end,
              "needs 0 <= from < to <= 1")
  test.raises(function() lab.ucs{ model = m, platen = { emod = 1e9 }, window = 0.5 } end, "window must be {from, to}")
end)
