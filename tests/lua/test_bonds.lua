-- The linear parallel bond (linearpbond) on single contacts against hand calculation
-- (physics.md, "Linear parallel bond"): tension, shear under normal stress, bending,
-- twisting, what remains after failure, the time step, scatter and crack records.
local talus = require "talus"
local test = require "talus.test"
local pi = math.pi

local R = 0.01          -- ball radius, and the bond radius (pb_rmul = 1)
local A = pi * R ^ 2
local I = pi * R ^ 4 / 4
local J = pi * R ^ 4 / 2

-- Two touching balls with a bond; ball 1 held, ball 2 driven by fixed velocity and spin.
local function pair(props)
  local m = talus.model{ timestep = 1e-6 }
  local p = { model = "linearpbond", type = "ball-ball", gap = 1e-9, kn = 0, ks = 0,
              pb_kn = 1e12, pb_ks = 1e12, pb_ten = 1e12, pb_coh = 1e12 }
  for k, v in pairs(props or {}) do p[k] = v end
  m:contact_model(p)
  local a = m:ball{ pos = {0, 0, 0}, radius = R, fix = "all" }
  local b = m:ball{ pos = {2 * R, 0, 0}, radius = R, fix = "all" }
  m:update_forces()
  test.equal(m:bond{}, 1, "bonds installed")
  return m, a, b, m:contacts()[1]
end

-- Cycles until the bond breaks (or `max` steps), returning the largest value of
-- `measure(c)` seen while it held.
local function load_to_failure(m, c, measure, max)
  local peak = 0
  for _ = 1, max do
    m:cycle(1)
    if c.pb_state ~= 3 then return peak end
    peak = math.max(peak, measure(c))
  end
  error("the bond did not break within " .. max .. " steps")
end

test.case("tension: the bond fails at F = sigma_c A, in tension, and leaves a crack record", function()
  local ten = 1e6
  local m, a, b, c = pair{ pb_ten = ten }
  b.vel = {1e-3, 0, 0}  -- 1e-9 m per step: force steps of k A dx = 3.1e-4 of the strength
  local peak = load_to_failure(m, c, function(k) return -k.pb_fn end, 5000)
  test.near(peak, ten * A, 1e-3, "peak tensile force")
  test.equal(c.pb_state, 1, "state: broken in tension")
  test.equal(m.crack_count, 1, "one crack record")
  local cr = m:cracks()[1]
  test.equal(cr.mode, "tension")
  test.equal(cr.ball1, a.id)
  test.equal(cr.ball2, b.id)
  test.near(cr.size, R, 1e-12, "crack disc radius = bond radius")
  test.near(cr.pos.x, R, 1e-3, "crack at the contact point")
  test.equal(#m:cracks{ mode = "shear" }, 0, "no shear cracks")
end)

test.case("shear under constant normal stress fails at (c - sigma tan phi) A", function()
  local coh, fa, sigma = 2e6, 30, -1e6   -- sigma: axial stress, tension positive (here compression)
  local m, a, b, c = pair{ pb_coh = coh, pb_fa = fa }
  -- compress the bond to sigma A, then shear at constant normal position
  local dn = -sigma * A / (1e12 * A)
  b.vel = {-1e-3, 0, 0}
  m:cycle(math.floor(dn / 1e-9 + 0.5))
  b.vel = {0, 1e-3, 0}
  test.near(-c.pb_fn / A, sigma, 1e-6, "normal stress before shearing")
  local peak = load_to_failure(m, c, function(k) return k.pb_fs:norm() end, 20000)
  test.near(peak, (coh - sigma * math.tan(fa * pi / 180)) * A, 2e-3, "peak shear force")
  test.equal(c.pb_state, 2, "state: broken in shear")
  test.equal(m:cracks()[1].mode, "shear")
end)

test.case("bending fails first at M = sigma_c I / Rbar", function()
  local ten = 1e6
  local m, a, b, c = pair{ pb_ten = ten }
  b.spin = {0, 0, 1e-2}  -- relative bend rotation 1e-8 rad per step: 1e-4 of the strength
  local peak = load_to_failure(m, c, function(k) return k.pb_mb:norm() end, 20000)
  test.near(peak, ten * I / R, 2e-3, "peak bending moment")
  test.equal(c.pb_state, 1, "bending breaks the bond in tension (edge stress)")
end)

test.case("twisting fails at M_t = c J / Rbar (no normal stress)", function()
  local coh = 1e6
  local m, a, b, c = pair{ pb_coh = coh }
  b.spin = {1e-2, 0, 0}
  local peak = load_to_failure(m, c, function(k) return math.abs(k.pb_mt) end, 20000)
  test.near(peak, coh * J / R, 2e-3, "peak twisting moment")
  test.equal(c.pb_state, 2, "twist breaks the bond in shear")
end)

test.case("after failure the bond carries nothing and the linear part carries on", function()
  local kn = 1e6
  local m, a, b, c = pair{ pb_ten = 1e5, kn = kn, ks = kn }
  b.vel = {1e-3, 0, 0}
  load_to_failure(m, c, function(k) return -k.pb_fn end, 5000)
  test.equal(c.pb_fn, 0, "bond normal force")
  test.equal(c.pb_mb:norm(), 0, "bond moment")
  -- push the balls into overlap: only the linear spring (incremental, kn) resists
  b.vel = {-1e-3, 0, 0}
  local gap0 = c.gap
  m:cycle(3000)
  local overlap = -c.gap
  test.is_true(overlap > 0, "the balls overlap")
  test.near(c.force:norm(), kn * overlap, 2e-3, "linear force kn * overlap")
  test.near(c.force.x, c.force:norm(), 1e-12, "force along the normal (on ball 2, pushing it away)")
  test.is_true(gap0 > 0, "the gap had opened")
end)

test.case("the automatic time step includes the bond stiffness: a bonded pair vibrates stably", function()
  local m = talus.model{}
  m:contact_model{ model = "linearpbond", type = "ball-ball", gap = 1e-9, kn = 1e6, ks = 1e6,
                   pb_kn = 1e13, pb_ks = 1e13, pb_ten = 1e20, pb_coh = 1e20 }
  local a = m:ball{ pos = {0, 0, 0}, radius = R, vel = {-0.01, 0, 0}, spin = {0, 3, 1} }
  local b = m:ball{ pos = {2 * R, 0, 0}, radius = R, vel = {0.01, 0.002, 0} }
  m:update_forces()
  m:bond{}
  local e0 = m.kinetic_energy + m.strain_energy
  local mass = a.mass
  local k_axial = 1e13 * A + 1e6
  -- The step is below the critical one of the stiffest (bond) spring; the linear springs
  -- alone would allow sqrt(m / 1e6), 60 times more, and the pair would blow up.
  m:cycle(1)
  test.is_true(m.dt < math.sqrt(mass / k_axial), "dt below sqrt(m/k) of the bond")
  -- Sampled energy oscillates by O((w dt)^2) with central differences, but must not grow.
  local worst = 0
  for _ = 1, 200 do
    m:cycle(100)
    worst = math.max(worst, (m.kinetic_energy + m.strain_energy) / e0)
  end
  -- (observed: between 0.9 and 1.45; an unstable step grows it exponentially within tens of steps)
  test.is_true(worst < 2, "energy stays bounded over 20,000 steps (max ratio " .. worst .. ")")
end)

local function bonded_lattice(n, seed)
  local m = talus.model{ seed = seed }
  m:contact_model{ model = "linearpbond", type = "ball-ball", gap = 1e-9, kn = 1e6, ks = 1e6,
                   pb_kn = 1e10, pb_ks = 1e10, pb_ten = 5e6, pb_coh = 1e7 }
  local pos = {}
  for k = 0, n - 1 do for j = 0, n - 1 do for i = 0, n - 1 do
    pos[#pos + 1] = 2 * R * i; pos[#pos + 1] = 2 * R * j; pos[#pos + 1] = 2 * R * k
  end end end
  m:create_balls{ pos = pos, radius = R }
  m:update_forces()
  m:bond{ gap = {-1, 1e-9} }  -- lattice gaps are 0 up to rounding
  return m
end

local function values(m, field)
  local v = {}
  for _, c in ipairs(m:contacts()) do v[#v + 1] = c[field] end
  table.sort(v)
  return v
end

local function mean_sd(v)
  local s, s2 = 0, 0
  for _, x in ipairs(v) do s = s + x; s2 = s2 + x * x end
  local mean = s / #v
  return mean, math.sqrt(s2 / #v - mean * mean)
end

test.case("scatter: same seed same strengths, other seed others, mean and spread as asked", function()
  local n = 14  -- 3 n^2 (n - 1) = 7644 bonds
  local m1, m2, m3 = bonded_lattice(n, 1), bonded_lattice(n, 1), bonded_lattice(n, 2)
  for _, m in ipairs{ m1, m2, m3 } do
    test.equal(m:scatter{ model = "linearpbond", property = "pb_ten", uniform = 0.2 }, 3 * n * n * (n - 1))
  end
  local v1, v2, v3 = values(m1, "pb_ten"), values(m2, "pb_ten"), values(m3, "pb_ten")
  local same, differ = true, false
  for i = 1, #v1 do
    same = same and v1[i] == v2[i]
    differ = differ or v1[i] ~= v3[i]
  end
  test.is_true(same, "seed 1 twice gives identical strengths")
  test.is_true(differ, "seed 2 gives other strengths")
  local mean, sd = mean_sd(v1)
  test.near(mean, 5e6, 0.01, "uniform mean")
  test.near(sd, 5e6 * 0.2 / math.sqrt(3), 0.05, "uniform standard deviation (width/sqrt 3)")
  test.is_true(v1[1] >= 4e6 and v1[#v1] <= 6e6, "within +-20 %")
  -- Gaussian with an absolute standard deviation
  local mg = bonded_lattice(n, 3)
  mg:scatter{ model = "linearpbond", property = "pb_coh", sd = 2e6 }
  local gm, gsd = mean_sd(values(mg, "pb_coh"))
  test.near(gm, 1e7, 0.01, "Gaussian mean")
  test.near(gsd, 2e6, 0.05, "Gaussian standard deviation")
  test.raises(function() mg:scatter{ model = "linearpbond", property = "pb_state", uniform = 0.1 } end, "only real-valued properties")
end)

test.case("crack records match the failures: a bonded column pulled apart breaks once per bond", function()
  -- a chain of 5 held balls along x; the last is pulled away
  local m = talus.model{ timestep = 1e-6 }
  m:contact_model{ model = "linearpbond", type = "ball-ball", gap = 1e-9, pb_kn = 1e12, pb_ks = 1e12,
                   pb_ten = 1e6, pb_coh = 1e12 }
  local ids = {}
  for i = 0, 4 do ids[#ids + 1] = m:ball{ pos = {2 * R * i, 0, 0}, radius = R, fix = "all" }.id end
  m:update_forces()
  test.equal(m:bond{ gap = {-1, 1e-9} }, 4)
  local broken = {}
  m:on("bond_break", function(ev) broken[#broken + 1] = ev end)
  m:find_ball(ids[5]).vel = {1e-3, 0, 0}
  m:cycle(2000)
  test.equal(m.crack_count, 1, "only the last bond carries the pull")
  test.equal(#broken, 1, "one bond_break event")
  test.equal(broken[1].mode, "tension")
  test.equal(broken[1].ball1 + broken[1].ball2, ids[4] + ids[5], "between the last two balls")
  test.equal(broken[1].crack, 1)
end)

test.case("a bonded simple cubic lattice has E = pb_kn A / (2R) under uniaxial strain", function()
  local n, kb, rate = 4, 1e10, 1e-3
  local m = talus.model{ timestep = 1e-6 }
  m:contact_model{ model = "linearpbond", type = "ball-ball", gap = 1e-9, pb_kn = kb, pb_ks = kb,
                   pb_ten = 1e20, pb_coh = 1e20 }
  local pos = {}
  for k = 0, n - 1 do for j = 0, n - 1 do for i = 0, n - 1 do
    pos[#pos + 1] = 2 * R * i; pos[#pos + 1] = 2 * R * j; pos[#pos + 1] = 2 * R * k
  end end end
  m:create_balls{ pos = pos, radius = R }
  m:update_forces()
  test.equal(m:bond{ gap = {-1, 1e-9} }, 3 * n * n * (n - 1))
  -- an affine uniaxial strain rate, imposed on every ball: v_z = -rate z
  m:fix("all")
  for b in m:balls() do b.vel = {0, 0, -rate * b.pos.z} end
  m:cycle(1000)
  local top = talus.range.halfspace{ point = {0, 0, 2 * R * (n - 1) - 0.5 * R}, normal = {0, 0, 1} }
  local fz = 0
  for b in m:balls(top) do fz = fz + b.force.z end
  local stress = fz / (n * 2 * R) ^ 2  -- compression positive: the bonds push the top layer up
  local strain = rate * m.time
  test.near(stress / strain, kb * A / (2 * R), 1e-6, "E of the lattice")
end)

test.case("energy: the strain energy a breaking bond releases is booked as bond_break", function()
  -- dt small against the vibration: energy sampled at half-step velocities is off by
  -- about F v dt, 3e-4 of the kinetic energy here
  local m = talus.model{ timestep = 1e-8 }
  m.energy_tracking = true
  m:contact_model{ model = "linearpbond", type = "ball-ball", gap = 1e-9, pb_kn = 1e10, pb_ks = 1e10,
                   pb_ten = 5e3, pb_coh = 1e20 }
  local a = m:ball{ pos = {0, 0, 0}, radius = R, vel = {-0.01, 0, 0} }
  local b = m:ball{ pos = {2 * R, 0, 0}, radius = R, vel = {0.01, 0, 0} }
  m:update_forces()
  m:bond{}
  local ke0 = m.kinetic_energy
  m:cycle(5000)
  test.equal(m.crack_count, 1, "the bond broke")
  local e = m.energy
  local F = 5e3 * A
  test.near(e.bond_break, F * F / (2 * 1e10 * A), 2e-3, "released energy F^2 / (2 k A)")
  test.near(e.kinetic + e.strain + e.bond_break, ke0, 1e-3, "kinetic + strain + released = initial")
  test.equal(e.strain, 0, "nothing stored once apart")
end)

-- A rebuild adds a bond out of reach back to the pairs before it looks up the contacts
-- still to map: a ball-facet bond's pair, added back in place, moved the pairs those
-- lookups pointed at, and another ball's facet contact was deleted and made anew.
test.case("a bond to a wall pulled out of reach comes back without costing another facet contact", function()
  local m = talus.model{}
  m:contact_model{ model = "linear", type = "ball-facet", kn = 1e5 }
  m:contact_rule{ model = "linearpbond", type = "ball-facet", groups = {"held"}, kn = 1e5, pb_kn = 1e10, pb_ks = 1e10,
                  pb_ten = 1e12, pb_coh = 1e12 }
  -- (flat joints come after parallel bonds in the model order: their contacts are looked
  -- up after the bond's pair is added back)
  m:contact_rule{ model = "flatjoint", type = "ball-facet", groups = {"free"}, gap = 1e-6, fj_kn = 1e10, fj_ks = 1e10 }
  m:wall_plane{ normal = {0, 0, 1}, size = 0.01, origin = {0, 0, 0}, name = "under_a" }
  m:wall_plane{ normal = {0, 0, 1}, size = 0.01, origin = {0.05, 0, 0}, name = "under_b" }
  local a = m:ball{ pos = {0, 0, 1e-3 - 1e-7}, radius = 1e-3, group = "held", fix = "all" }
  -- (over one facet of its plane, within its creation gap: not bonded)
  m:ball{ pos = {0.053, 0.001, 1e-3 + 5e-7}, radius = 1e-3, group = "free" }
  m:update_forces()
  test.equal(m.contact_count, 2, "both on their planes")
  test.equal(m:bond{}, 1, "the one touching bonded")
  local deleted = {}
  m:on("contact_deleted", function(e) deleted[#deleted + 1] = e end)
  a.pos = {0, 0, 0.02}  -- out of reach: only its bond keeps the contact
  m:cycle(1)
  test.equal(#deleted, 0, "no contact deleted")
  test.equal(m.contact_count, 2, "the bond and the other contact")
  test.is_true(m:contacts{ model = "linearpbond" }[1].gap > 0.018, "the bond is the one out of reach")
end)
