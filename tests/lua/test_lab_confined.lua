-- The confined test with the flexible membrane and with rigid servo walls, the
-- membrane's force shares, and the failure envelope, on small flat-jointed samples
-- from genesis (split from test_lab_tests.lua so the two run side by side).
local talus = require "talus"
local test = require "talus.test"
local lab = talus.lab
local fixtures = dofile((debug.getinfo(1, "S").source:match("^@(.*)/[^/]*$") or ".") .. "/fixtures.lua")

local lattice, sample = fixtures.lattice, fixtures.flat_jointed

test.case("confined test: the membrane's stress is read in the sample within 2 %, and it strengthens it", function()
  -- 11 grains across: the reading is low by about r/(6 R) (lab/triaxial.lua), -2.2 % with 8
  local m = sample{ shape = "cylinder", radius = 0.011, height = 0.03 }
  local s3 = 2e5
  local r = lab.triaxial{ model = m, confining = s3, rate = 2, platen = { emod = 1e8 }, max_strain = 0.004,
                          settle_steps = 6000 }
  test.near(r.confining_measured, s3, 0.02, "mean lateral stress over the sample's cross-section")
  test.near(r.curve.stress[1], s3, 0.05, "axial stress starts from the confinement")
  test.is_true(r.membrane_balls > 1000, "membrane of " .. r.membrane_balls .. " balls")
  test.equal(m:count("lab.membrane"), 0, "membrane removed afterwards")
  test.equal(m.wall_count, 0, "platens removed")
  test.is_true(r.E > 0 and r.deviator_peak > 0, "deviatoric loading")
end)

test.case("confined test between rigid servo walls: the confinement holds within 5 %", function()
  local m = sample{ shape = "cylinder", radius = 0.008, height = 0.03 }
  local r = lab.triaxial{ model = m, confining = 2e5, confinement = "walls", rate = 2, platen = { emod = 1e8 },
                          max_strain = 0.002, settle_steps = 3000 }
  test.equal(r.confinement, "walls")
  test.near(r.confining_measured, 2e5, 0.05, "mean lateral stress over the sample's cross-section")
  test.equal(m.wall_count, 0, "walls and platens removed")
end)

test.case("a confined test stopped in its axial stage resumes without the hydrostatic stage, bit-identically", function()
  local file = test.out_dir("lab") .. "/confined_sample.h5"
  sample{ shape = "cylinder", radius = 0.008, height = 0.03 }:save(file)
  local path = test.out_dir("lab") .. "/confined_checkpoint"
  os.remove(path .. ".h5")
  local function run(m, ck)
    return lab.triaxial{ model = m, confining = 2e5, rate = 2, platen = { emod = 1e8 }, max_strain = 0.002,
                         settle_steps = 3000, every = 100, checkpoint = ck, checkpoint_every = 0 }
  end
  local whole = run(talus.restore(file), nil)
  local m = talus.restore(file)
  local stop = m.step + whole.settle_steps + 100 * (whole.steps // 200)
  m:every(100, function(mm) if mm.step >= stop then error("stopped here") end end)
  local ok, err = pcall(run, m, path)
  test.is_true(not ok and tostring(err):find("stopped here", 1, true) ~= nil, "the first run stopped half way")
  test.is_true(io.open(path .. ".h5") ~= nil, "and left its checkpoint")
  local again = run(talus.restore(file), path)
  test.equal(again.steps, whole.steps)
  test.equal(again.settle_steps, whole.settle_steps, "the hydrostatic stage's numbers come from the checkpoint")
  test.equal(again.confining_measured, whole.confining_measured)
  for _, k in ipairs(require("talus.lab.ucs").COLUMNS) do
    test.equal(#again.curve[k], #whole.curve[k], k .. " records")
    for i = 1, #whole.curve[k] do test.equal(again.curve[k][i], whole.curve[k][i], k .. "[" .. i .. "]") end
  end
  test.equal(again.E, whole.E)
  test.is_true(io.open(path .. ".h5") == nil, "the finished test removed its checkpoint")
  test.raises(function()
    lab.triaxial{ model = talus.restore(file), confining = 2e5, confinement = "walls", platen = { emod = 1e8 },
                  checkpoint = path }
  end, "checkpoint needs the membrane")
end)

test.case("failure envelope: UCS and a confined test from one stored sample, Mohr-Coulomb, Hoek-Brown, UCS/T", function()
  local m = sample{ shape = "cylinder", radius = 0.008, height = 0.03 }
  local prefix = test.out_dir("lab") .. "/envelope"
  local e = lab.envelope{ model = m, confining = { 1e5 }, platen = { emod = 1e8 }, rate = 5, settle_steps = 2000,
                          tension = true, out = prefix }
  test.equal(#e.points, 2)
  test.equal(e.points[1][1], 0)
  test.equal(e.points[1][2], e.tests[1].peak, "UCS point")
  test.equal(e.points[2][2], e.tests[2].peak, "confined point")
  test.equal(e.tests[2].stopped, "post-peak", "the confined sample failed")
  test.is_true(e.points[2][2] > e.points[1][2] + 1e5, "confinement strengthens by more than sigma3")
  local mc = lab.fit_mohr_coulomb(e.points)
  test.equal(e.mohr_coulomb.cohesion, mc.cohesion)
  test.is_true(e.mohr_coulomb.friction_angle > 20 and e.mohr_coulomb.friction_angle < 60,
               "friction angle " .. e.mohr_coulomb.friction_angle)
  test.near(e.ucs_t, e.ucs / e.tensile, 1e-15, "UCS/T")
  test.is_true(e.ucs_t > 3 and e.ucs_t < 30, "UCS/T " .. e.ucs_t .. " of a flat-jointed sample")
  local f = assert(io.open(prefix .. "_summary.csv"))
  test.equal(f:read("l"), "confining,peak,E,nu")
  f:close()
  -- resumable: a stopped envelope had kept its UCS and confined results; run again, it
  -- takes them up, runs the tension test (the cheapest; a confined test's own resume is
  -- tested above) and ends the same
  local kept = lab.kept
  local ck = test.out_dir("lab") .. "/envelope_ck"
  kept(ck .. "_ucs.result", function() return e.tests[1] end)
  kept(ck .. "_confined_100000.result", function() return e.tests[2] end)
  local again = lab.envelope{ model = m, confining = { 1e5 }, platen = { emod = 1e8 }, rate = 5, settle_steps = 2000,
                              tension = true, checkpoint = ck }
  test.equal(again.tests[1].curve.stress[7], e.tests[1].curve.stress[7], "the kept UCS curve, bit for bit")
  test.equal(again.points[2][2], e.points[2][2], "the kept confined peak")
  test.equal(again.mohr_coulomb.cohesion, e.mohr_coulomb.cohesion)
  test.equal(again.tensile, e.tensile, "the tension test run again ends at the same strength")
  test.equal(again.ucs_t, e.ucs_t)
  for _, name in ipairs{ "ucs", "confined_100000", "tension" } do
    test.is_true(io.open(ck .. "_" .. name .. ".result") == nil, name .. ": kept result removed at the end")
  end
end)

test.case("the membrane pushes each ball with the confining stress times its share of the current height", function()
  local membrane = require "talus.lab.membrane"
  local platens = require "talus.lab.platens"
  local m = lattice()
  local g = platens.geometry(m, "grains", 3)
  local mb = membrane.build(m, g, { radius = 0.5e-3, emod = 1e8, density = 2650 })
  local lo, hi = g.lo + 0.3 * g.length, g.hi  -- the platens' gap covers the upper 70 %
  local p = { bottom = m:wall_plane{ origin = { 0, 0, lo }, normal = { 0, 0, 1 }, size = 0.1 },
              top = m:wall_plane{ origin = { 0, 0, hi }, normal = { 0, 0, -1 }, size = 0.1 } }
  membrane.confine(m, mb, 1e5, p)
  local function check(what)
    local f, pos = m:get("applied_force", "lab.membrane"), m:get("pos", "lab.membrane")
    local total, radial = 0, true
    for i = 1, #f, 3 do
      local fr = math.sqrt(f[i] ^ 2 + f[i + 1] ^ 2)
      total = total + fr
      local dx, dy = pos[i] - g.center[1], pos[i + 1] - g.center[2]
      radial = radial and f[i + 2] == 0 and math.abs(f[i] * dy - f[i + 1] * dx) <= 1e-12 * fr * math.sqrt(dx * dx + dy * dy)
    end
    test.near(total, 1e5 * 2 * math.pi * g.radius * (hi - lo), 1e-12, what .. ": total radial force = sigma3 * lateral area")
    test.is_true(radial, what .. ": every force points at the axis")
  end
  check("at once")
  -- the top platen comes down 20 %: the loaded height follows it, step by step (the
  -- lattice is only the geometry here: it goes, and the membrane is held in place)
  m:delete_balls("grains")
  m:fix("vel", "lab.membrane")
  m.timestep = 1e-6
  p.top.velocity = { 0, 0, -0.2 * (hi - lo) / 100e-6 }
  m:cycle(100)
  p.top.velocity = { 0, 0, 0 }
  hi = p.top.pivot.z
  m:cycle(1)
  check("after the platen moved")
  membrane.remove(m, mb)
  test.equal(m:count("lab.membrane"), 0)
  test.raises(function() m:pressure_layer{ group = "grains", stress = 1, arc = -1, height = 1 } end, "arc")
  test.raises(function() m:pressure_layer{ group = "grains", stres = 1, arc = 1, height = 1 } end, "stres")
end)
