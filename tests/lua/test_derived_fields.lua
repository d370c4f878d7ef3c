-- Contact fields that are computed when read rather than stored: a parallel bond's edge
-- stresses (from its forces and its disc), a flat joint's interface radius (from the
-- grains' radii) and the dashpot force (kept only while the model has dashpots). Each
-- is checked against the hand formula, across a checkpoint, and for what it costs.
local talus = require "talus"
local test = require "talus.test"

-- Two balls of radius R side by side along x, touching.
local function pair(model_props, R, dt)
  local m = talus.model{ timestep = dt }
  m:contact_model(model_props)
  local a = m:ball{ pos = {0, 0, 0}, radius = R }
  local b = m:ball{ pos = {2 * R, 0, 0}, radius = R }
  return m, a, b
end

test.case("a parallel bond's edge stresses follow from its forces: pulled apart, sigma = pb_kn v t", function()
  local R, dt, v, K = 1e-3, 1e-7, 0.01, 1e13
  local m, a, b = pair({ model = "linearpbond", type = "ball-ball", gap = 1e-9, kn = 0, ks = 0, pb_kn = K,
                         pb_ks = K / 2, pb_ten = 5e6, pb_coh = 1e12 }, R, dt)
  m:update_forces()
  test.equal(m:bond{ gap = { -1, 1e-9 } }, 1, "one bond")
  m:fix("all", talus.range.sphere{ center = {0, 0, 0}, radius = 0.5 * R })
  m:fix("all", talus.range.sphere{ center = {2 * R, 0, 0}, radius = 0.5 * R })
  b.vel = {v, 0, 0}
  local n = 40
  m:cycle(n)
  local c = m:contacts()[1]
  -- the bond has stretched by v dt for each of the n force computations
  test.near(c.pb_sigma, K * v * n * dt, 1e-9, "axial: sigma = pb_kn times the stretch")
  test.equal(c.pb_sigma, -c.pb_fn / (math.pi * R ^ 2), "the same bits as -pb_fn / A (no bending)")
  test.equal(c.pb_tau, 0, "no shear, no twist")
  test.raises(function() c.pb_sigma = 1 end, "'pb_sigma' is computed from the contact's state and cannot be set")
  c:unbond()
  test.equal(c.pb_sigma, 0, "no bond in place: 0")
end)

test.case("a bent bond: sigma adds pb_mb Rbar / I, and the value survives a checkpoint bit for bit", function()
  local R, dt, K = 1e-3, 1e-7, 1e13
  local m, a, b = pair({ model = "linearpbond", type = "ball-ball", gap = 1e-9, kn = 0, ks = 0, pb_kn = K,
                         pb_ks = K / 2, pb_ten = 1e12, pb_coh = 1e12, pb_rmul = 0.8 }, R, dt)
  m:update_forces()
  m:bond{ gap = { -1, 1e-9 } }
  m:fix("all", talus.range.sphere{ center = {0, 0, 0}, radius = 0.5 * R })
  b.spin = {0, 3, 0}
  b.vel = {0, 0.002, 0}
  m:cycle(10)
  local c = m:contacts()[1]
  local Rb = 0.8 * R
  local A, I, J = math.pi * Rb ^ 2, math.pi * Rb ^ 4 / 4, math.pi * Rb ^ 4 / 2
  test.is_true(c.pb_mb:norm() > 0 and c.pb_fs:norm() > 0, "bent and sheared")
  test.near(c.pb_sigma, -c.pb_fn / A + c.pb_mb:norm() * Rb / I, 1e-12, "sigma = -Fn/A + |Mb| R/I")
  test.near(c.pb_tau, c.pb_fs:norm() / A + math.abs(c.pb_mt) * Rb / J, 1e-12, "tau = |Fs|/A + |Mt| R/J")
  local path = test.out_dir("derived_fields") .. "/bent.h5"
  m:save(path)
  local rc = talus.restore(path):contacts()[1]
  test.equal(rc.pb_sigma, c.pb_sigma, "sigma restored bit for bit")
  test.equal(rc.pb_tau, c.pb_tau, "tau restored bit for bit")
end)

test.case("a flat joint's interface radius is fj_rmul times the smaller grain, read from the radii", function()
  local m = talus.model{ timestep = 1e-7 }
  m:contact_model{ model = "flatjoint", type = "ball-ball", gap = 1e-9, fj_kn = 1e12, fj_ks = 1e12, fj_rmul = 0.9,
                   fj_nal = 3, fj_ten = 1e6, fj_coh = 1e6 }
  local a = m:ball{ pos = {0, 0, 0}, radius = 1e-3 }
  m:ball{ pos = {1.8e-3, 0, 0}, radius = 0.8e-3 }
  m:update_forces()
  m:bond{ gap = { -1, 1e-9 } }
  m:cycle(1)
  local c = m:contacts()[1]
  test.equal(c.fj_radius, 0.9 * 0.8e-3, "0.9 times the smaller radius")
  a.radius = 0.7e-3
  test.equal(c.fj_radius, 0.9 * 0.7e-3, "follows the grains' radii")
end)

test.case("the dashpot force: -2 beta sqrt(mc kn) vn, kept only while the model has dashpots", function()
  local R, dt, kn, beta, v = 1e-3, 1e-7, 1e5, 0.3, 0.1
  local m, a, b = pair({ model = "linear", type = "ball-ball", kn = kn, ks = kn, fric = 0.5 }, R, dt)
  b.pos = {2 * R - 1e-6, 0, 0}
  b.vel = {-v, 0, 0}
  m:cycle(1)
  local c = m:contacts()[1]
  local results = m:memory()["contacts.linear.results"]
  test.equal(results, 8 * m.contact_count, "no dashpots: the results are a stiffness pair (two floats)")
  test.equal(c.fd.x, 0, "no dashpots: 0")
  -- the same contact with a normal dashpot: a set of its own, and 24 B a contact
  c.dp_nratio = beta
  m:cycle(1)
  -- a step moves the balls, then computes the forces from their new velocities (no
  -- spin: the velocities of the centres)
  local vn = b.vel.x - a.vel.x
  test.equal(m:memory()["contacts.linear.results"] - results, 24 * m.contact_count, "one vector a contact")
  local mc = a.mass * b.mass / (a.mass + b.mass)
  test.is_true(c.fd.x > 0, "on piece 2, against the approach")
  test.near(c.fd.x, -2 * beta * math.sqrt(mc * kn) * vn, 1e-12, "-2 beta sqrt(mc kn) vn")
  test.equal(c.fd.x + c.fn * c.normal.x + c.fs.x, c.force.x, "force = fn n + fs + fd, bit for bit")
  local path = test.out_dir("derived_fields") .. "/dashpot.h5"
  m:save(path)
  local r = talus.restore(path)
  test.equal(r:contacts()[1].fd.x, c.fd.x, "restored bit for bit")
  -- dashpots off again (the set with them stays in the table until it is compacted, and
  -- with it the forces' column)
  c.dp_nratio = 0
  m:cycle(1)
  test.equal(c.fd.x, 0, "no dashpots again: 0")
  -- sets a contact no longer uses are dropped once they outnumber the contacts (twice,
  -- plus 64): then the forces' column goes too
  for j = 1, 70 do c.fric = 0.5 + j * 1e-3 end
  m:cycle(1)
  test.equal(m:memory()["contacts.linear.results"], results, "given back after the sets' compaction")
end)

test.case("a file of format 6 (fd and the edge stresses saved as fields) restores to the same values", function()
  -- written by the engine of abdaa6c: two bonded balls of radius 1 mm closing at 5 cm/s
  -- for 20 steps, linear part kn = 1e5 with a normal dashpot of ratio 0.3
  local m = talus.restore("tests/data/format6_pbond_dashpot.h5")
  local c = m:contacts()[1]
  local a, b = c.ball1, c.ball2
  local mc = a.mass * b.mass / (a.mass + b.mass)
  -- the last force computation followed the last move: the saved velocities are its
  test.near(c.fd.x, -2 * 0.3 * math.sqrt(mc * 1e5) * (b.vel.x - a.vel.x), 1e-12, "fd, the saved dashpot force")
  test.is_true(c.fd.x > 0, "against the approach")
  test.near(c.pb_sigma, -c.pb_fn / (math.pi * 1e-6), 1e-12, "pb_sigma from the saved bond force (no bending)")
  local path = test.out_dir("derived_fields") .. "/format7.h5"
  m:save(path)
  test.equal(talus.restore(path):contacts()[1].fd.x, c.fd.x, "saved again (current format) and restored: bit for bit")
end)
