-- The verification problems of the core (docs: /work/shared/reference/verification.md,
-- engine versions in tests/engine/), each reproduced once from Lua and checked against
-- its analytical, published or exact value.
local talus = require "talus"
local test = require "talus.test"

local pi = math.pi

-- Times at which a sampled signal crosses zero, linearly interpolated.
local function zero_crossings(t, g)
  local out = {}
  for i = 2, #g do
    if (g[i - 1] > 0) ~= (g[i] > 0) then
      out[#out + 1] = t[i - 1] + (t[i] - t[i - 1]) * g[i - 1] / (g[i - 1] - g[i])
    end
  end
  return out
end

local function ball_mass(R, rho) return rho * 4 / 3 * pi * R ^ 3 end

---------------------------------------------------------------- linear normal impact

-- Two equal balls approach head-on at 1 m/s each (kn = 1e5, R = 1 cm, rho = 2000) with
-- 1600 steps per undamped contact duration: with dashpots the restitution converges
-- only at first order in dt (-3.3 % at zeta = 0.7 with tc/200; docs/verification.md).
local function linear_impact(zeta)
  local R, rho, kn, per_tc = 0.01, 2000, 1e5, 1600
  local mstar = ball_mass(R, rho) / 2
  local tc0 = pi * math.sqrt(mstar / kn)
  local m = talus.model{timestep = tc0 / per_tc}
  m:contact_model{model = "linear", kn = kn, dp_nratio = zeta}
  local a = m:ball{pos = {0, 0, 0}, radius = R, density = rho, vel = {1, 0, 0}}
  local b = m:ball{pos = {2 * R + 1e-4, 0, 0}, radius = R, density = rho, vel = {-1, 0, 0}}
  local ke_before = m.kinetic_energy
  local t, gap = {}, {}
  for i = 1, 4 * per_tc do
    m:cycle(1)
    t[i] = m.time
    gap[i] = (b.pos - a.pos):norm() - 2 * R
  end
  local x = zero_crossings(t, gap)
  test.equal(#x, 2, "gap zero crossings (contact begins and ends once)")
  return {
    en = (b.vel.x - a.vel.x) / 2,  -- the approach was at -2 m/s
    tc_ratio = (x[2] - x[1]) / tc0,
    ke_ratio = m.kinetic_energy / ke_before,
  }
end

test.case("linear impact: restitution and contact duration over the damping-ratio table", function()
  -- verification.md: en within 0.5 %, tc within 1 % (met here at dt = tc/1600).
  local rows = {
    {0, 1.000000, 1.000000}, {0.05, 0.854468, 1.001252}, {0.10, 0.729248, 1.005038},
    {0.30, 0.372326, 1.048285}, {0.50, 0.163034, 1.154701}, {0.70, 0.045988, 1.400280},
  }
  local bad = {}
  for _, row in ipairs(rows) do
    local zeta, en, tc = row[1], row[2], row[3]
    -- The table itself is the closed form: en = exp(-pi z / sqrt(1 - z^2)).
    test.near(math.exp(-pi * zeta / math.sqrt(1 - zeta * zeta)), en, 1e-5, "closed form en")
    test.near(1 / math.sqrt(1 - zeta * zeta), tc, 1e-5, "closed form tc")
    local r = linear_impact(zeta)
    if math.abs(r.en / en - 1) > 0.005 then
      bad[#bad + 1] = string.format("zeta %.2f: en %.6f, expected %.6f (%+.2f %%)", zeta, r.en, en, 100 * (r.en / en - 1))
    end
    if math.abs(r.tc_ratio / tc - 1) > 0.01 then
      bad[#bad + 1] = string.format("zeta %.2f: tc ratio %.6f, expected %.6f", zeta, r.tc_ratio, tc)
    end
    if zeta == 0 then test.near(r.ke_ratio, 1, 1e-4, "kinetic energy kept without damping") end
  end
  test.is_true(#bad == 0, "outside the tolerances: " .. table.concat(bad, "; "))
end)

test.case("linear impact: published cross-code displacement 0.0666373 m", function()
  -- kn = 2370.678 N/m on each sphere (inherited: two springs in series), zeta 0.357857.
  local r = 0.1
  local m = talus.model{timestep = 1e-5}
  m:contact_model{model = "linear", dp_nratio = 0.357857}
  local a = m:ball{pos = {0, 0, 0}, radius = r, density = 2000, vel = {2, 0, 0}}
  local b = m:ball{pos = {2 * r, 0, 0}, radius = r, density = 2000, vel = {-2, 0, 0}}
  a:attr("kn", 2370.678)
  b:attr("kn", 2370.678)
  m:cycle(5001)
  test.near(m.time, 0.05001, 1e-12, "time")
  test.near(a.disp.x, 0.0666373, 1e-4, "displacement of one sphere")
  test.near(b.disp.x, -0.0666373, 1e-4, "displacement of the other sphere")
  test.near(m:contacts()[1].kn, 2370.678 / 2, 1e-12, "inherited contact stiffness")
end)

---------------------------------------------------------------- Hertz impacts

-- Chung & Ooi (2011): maximum overlap, maximum force, duration and rebound speed.
local function hertz_impact(c)
  local steps_per_tc = 1000
  local m = talus.model{timestep = c.tc / steps_per_tc}
  local G = c.E / (2 * (1 + c.nu))
  m:contact_model{model = "hertz", type = c.wall and "ball-facet" or "ball-ball", hz_shear = G, hz_poiss = c.nu}
  local gap0 = 1e-3 * c.R
  local a, b
  if c.wall then
    m:wall_plane{name = "floor", normal = {0, 0, 1}, size = 10 * c.R}
    a = m:ball{pos = {0, 0, c.R + gap0}, radius = c.R, density = c.rho, vel = {0, 0, -c.v}}
  else
    a = m:ball{pos = {0, 0, 0}, radius = c.R, density = c.rho, vel = {c.v, 0, 0}}
    b = m:ball{pos = {2 * c.R + gap0, 0, 0}, radius = c.R, density = c.rho, vel = {-c.v, 0, 0}}
  end
  local approach = c.wall and c.v or 2 * c.v
  local steps = math.floor(gap0 / approach / m.timestep) + 2 * steps_per_tc
  local t, gap, dmax, fmax = {}, {}, 0, 0
  for i = 1, steps do
    m:cycle(1)
    local g = c.wall and a.pos.z - c.R or (b.pos - a.pos):norm() - 2 * c.R
    t[i], gap[i] = m.time, g
    dmax = math.max(dmax, -g)
    fmax = math.max(fmax, a.force:norm())
  end
  local x = zero_crossings(t, gap)
  test.equal(#x, 2, c.name .. ": gap zero crossings")
  local rebound = c.wall and a.vel.z or (b.vel.x - a.vel.x) / 2
  return dmax, fmax, x[2] - x[1], rebound
end

test.case("hertz impacts: Chung and Ooi glass pair and Al alloy on a rigid wall", function()
  local cases = {
    {name = "glass pair", wall = false, R = 0.01, E = 48e9, nu = 0.20, rho = 2800, v = 10,
     dmax = 2.741e-4, fmax = 10.70e3, tc = 40.34e-6},
    {name = "Al alloy on a rigid wall", wall = true, R = 0.1, E = 70e9, nu = 0.30, rho = 2699, v = 0.2,
     dmax = 4.972e-5, fmax = 11.37e3, tc = 0.7320e-3},
  }
  for _, c in ipairs(cases) do
    local dmax, fmax, tc, rebound = hertz_impact(c)
    test.near(dmax, c.dmax, 0.01, c.name .. " delta max")
    test.near(fmax, c.fmax, 0.01, c.name .. " F max")
    test.near(tc, c.tc, 0.01, c.name .. " contact duration")
    test.near(rebound, c.v, 0.001, c.name .. " rebound speed")
  end
end)

---------------------------------------------------------------- gravity and statics

test.case("free fall: the integrator's exact formula and g t^2 / 2", function()
  local g, dt, z0 = 9.81, 1e-4, 1.0
  local m = talus.model{gravity = {0, 0, -g}, timestep = dt}
  local b = m:ball{pos = {0.1, 0.2, z0}, radius = 0.01}
  for _, n in ipairs{1, 10, 137, 1000, 10000} do
    m:cycle(n - m.step)
    local t = m.time
    test.near(t, n * dt, 1e-12, "time")
    -- Central differences, velocity half a step ahead: v_n = -g n dt, z_n = z0 - g dt^2 n(n+1)/2.
    test.near(b.vel.z, -g * n * dt, 1e-12, "velocity at step " .. n)
    test.near(b.pos.z, z0 - g * dt * dt * n * (n + 1) / 2, 1e-12, "height at step " .. n)
    test.near(z0 - b.pos.z, 0.5 * g * t * t, math.max(1e-3, 1.01 * dt / t), "free-fall drop at step " .. n)
    test.equal(b.pos.x, 0.1, "no sideways motion")
  end
  test.near(m.time, 1.0, 1e-12)
  test.near(b.pos.z, z0 - 0.5 * g, 1e-3, "fall in one second")
end)

test.case("a ball resting on a floor: contact force equals its weight", function()
  local g, kn = 9.81, 1e5
  local m = talus.model{gravity = {0, 0, -g}}
  local floor = m:wall_plane{name = "floor", normal = {0, 0, 1}, size = 1}
  m:contact_model{model = "linear", kn = kn, ks = kn, fric = 0.5}
  local b = m:ball{pos = {0, 0, 0.0101}, radius = 0.01, damp = 0.7}
  local r = m:solve{ratio = 1e-9, max_ratio = 1e-9, steps = 200000}
  test.is_true(r.converged, "settled")
  local w = b.mass * g
  test.near(-floor.force.z, w, 1e-6, "floor force")
  test.near(b.force.z, w, 1e-6, "contact force on the ball")
  local c = m:contacts()[1]
  test.near(c.normal_force, w, 1e-6, "normal force of the contact")
  test.near(-c.gap, w / kn, 1e-6, "overlap = m g / kn")
end)

test.case("balls settled in a closed box of facets: the floor carries their weight", function()
  local g = 9.81
  local m = talus.model{seed = 7, gravity = {0, 0, -g}}
  local L = 0.01
  local box = m:wall_box{name = "box", lo = {0, 0, 0}, hi = {L, L, 2 * L}}
  m:contact_model{model = "linear", type = "ball-ball", kn = 1e4, ks = 1e4, fric = 0.3}
  m:contact_model{model = "linear", type = "ball-facet", kn = 2e4, ks = 2e4}  -- frictionless walls
  local weight = 0
  for i = 0, 2 do
    for j = 0, 2 do
      for k = 0, 3 do
        local b = m:ball{pos = {(i + 0.5) * L / 3, (j + 0.5) * L / 3, (k + 0.5) * L / 3},
                         radius = 1.2e-3 + 0.3e-3 * m:random(), damp = 0.7}
        weight = weight + b.mass * g
      end
    end
  end
  local r = m:solve{ratio = 1e-7, max_ratio = 1e-5, steps = 200000}
  test.is_true(r.converged, "settled")
  test.is_true(m.coordination > 1, "a packing, not isolated balls: coordination " .. m.coordination)
  test.near(-box.zmin.force.z, weight, 1e-4, "floor force = sum of m g")
  test.equal(box.zmax.force:norm(), 0, "the lid is not touched")
  for _, side in ipairs{"xmin", "xmax", "ymin", "ymax"} do
    test.is_true(math.abs(box[side].force.z) <= 1e-9 * weight, side .. " carries no weight")
  end
end)

test.case("simple cubic lattice: E = kn/(2R) and nu = 0", function()
  local n, R, kn = 3, 1e-3, 1e6
  local m = talus.model{timestep = 1e-6}
  for i = 0, n - 1 do
    for j = 0, n - 1 do
      for k = 0, n - 1 do
        m:ball{pos = {(2 * i + 1) * R, (2 * j + 1) * R, (2 * k + 1) * R}, radius = R, damp = 0.7}
      end
    end
  end
  local h = 2 * R * n
  local bottom = m:wall_plane{name = "bottom", origin = {n * R, n * R, 0}, normal = {0, 0, 1}, size = 4 * h}
  local top = m:wall_plane{name = "top", origin = {n * R, n * R, h}, normal = {0, 0, -1}, size = 4 * h}
  m:contact_model{model = "linear", type = "ball-ball", kn = kn, ks = 0.5 * kn}
  m:contact_model{model = "linear", type = "ball-facet", kn = 2 * kn, ks = kn}
  -- Distance between the mean positions of the first and the last layer along an axis
  -- (layers by initial position = position - displacement).
  local function layer_span(axis)
    local p, d = m:get("pos"), m:get("disp")
    local lo, hi, nlo, nhi = 0, 0, 0, 0
    for s = 0, #p / 3 - 1 do
      local x0 = p[3 * s + axis] - d[3 * s + axis]
      if math.abs(x0 - R) < 0.5 * R then lo, nlo = lo + p[3 * s + axis], nlo + 1 end
      if math.abs(x0 - (2 * n - 1) * R) < 0.5 * R then hi, nhi = hi + p[3 * s + axis], nhi + 1 end
    end
    test.equal(nlo, n * n, "balls in a layer")
    return hi / nhi - lo / nlo
  end
  local z0, x0 = layer_span(3), layer_span(1)
  top.velocity = {0, 0, -1e-3}
  m:cycle(math.floor(1e-5 * h / 1e-3 / 1e-6 + 0.5))  -- the top platen moves 1e-5 h
  top.velocity = {0, 0, 0}
  test.is_true(m:solve{ratio = 1e-9, max_ratio = 1e-7}.converged, "lattice at rest")
  local eps_z = layer_span(3) / z0 - 1
  local eps_x = layer_span(1) / x0 - 1
  test.is_true(eps_z < -1e-7, "the lattice was compressed")
  local stress = top.force.z / (h * h)
  test.near(bottom.force.z, -top.force.z, 1e-6, "platen forces balance")
  test.near(stress / -eps_z, kn / (2 * R), 0.005, "Young's modulus")
  test.is_true(math.abs(eps_x / eps_z) < 1e-3, "Poisson's ratio " .. eps_x / -eps_z)
end)

---------------------------------------------------------------- ball-facet contacts

test.case("a ball on a face, a shared edge or a shared vertex of a box gets one contact", function()
  local R, kn, delta = 0.1, 1e6, 1e-3
  local places = {
    {"face centre", {0, 0, 1}, {0, 0, 1}},
    {"face, off the diagonal", {0.3, -0.2, 1}, {0, 0, 1}},
    {"edge", {0.2, 1, 1}, {0, 1, 1}},
    {"edge, off the bisector", {-0.4, 1, 1}, {0, 1, 2}},
    {"vertex", {1, 1, 1}, {1, 1, 1}},
    {"vertex, off the diagonal", {1, -1, 1}, {2, -1, 1.5}},
  }
  for _, p in ipairs(places) do
    local name = p[1]
    local m = talus.model{}
    local box = m:wall_box{name = "box", lo = {-1, -1, -1}, hi = {1, 1, 1}, one_wall = true}
    m:contact_model{model = "linear", kn = kn}
    local dir = talus.vec(p[3]):unit()
    local b = m:ball{pos = talus.vec(p[2]) + dir * (R - delta), radius = R}
    m:update_forces()
    test.equal(m.contact_count, 1, name .. ": contacts")
    test.near(b.force:norm(), kn * delta, 1e-9, name .. ": force")
    test.near(b.force:unit():dot(dir), 1, 1e-12, name .. ": force direction")
    test.is_true((box.force + b.force):norm() < 1e-9 * b.force:norm(), name .. ": wall reaction")
  end
end)

test.case("a ball leaving a shared edge of two coplanar facets keeps one contact", function()
  -- A ball resting on the diagonal of a square plane (the edge its two triangles share)
  -- is pushed along x: at every step it must have one contact carrying its weight,
  -- never one per facet.
  local g, R = 9.81, 0.01
  local m = talus.model{gravity = {0, 0, -g}, timestep = 1e-5}
  local floor = m:wall_plane{name = "floor", normal = {0, 0, 1}, size = 1}
  m:contact_model{model = "linear", kn = 1e4, ks = 1e4, fric = 0.3, dp_nratio = 0.5}
  local b = m:ball{pos = {0, 0, R + 1e-4}, radius = R, density = 2000}
  m:cycle(2000)
  test.equal(m.contact_count, 1, "contacts at rest")
  local w = b.mass * g
  test.near(-floor.force.z, w, 0.01, "floor force at rest")
  b.applied_force = {w, 0, 0}
  local most, worst = 0, 0
  for _ = 1, 20 do
    m:cycle(1)
    most = math.max(most, m.contact_count)
    worst = math.max(worst, -floor.force.z / w)
  end
  test.equal(most, 1, "largest number of ball-facet contacts while moving off the edge")
  test.is_true(worst < 1.05, "floor force stays near the weight, got " .. worst .. " times it")
end)

---------------------------------------------------------------- friction and rolling

test.case("a sliding ball obeys Coulomb friction: a = (F - mu m g)/m", function()
  local mu, g, R = 0.4, 9.81, 0.01
  local m = talus.model{gravity = {0, 0, -g}}
  m:wall_plane{name = "floor", normal = {0, 0, 1}, size = 10}
  m:contact_model{model = "linear", kn = 1e5, ks = 1e5, fric = mu, dp_nratio = 0.3}
  local b = m:ball{pos = {0, 0, R}, radius = R, density = 2000, fix = "spin", damp = 0.7}
  m:cycle(20000)  -- settle
  b.damp = 0
  local w = b.mass * g
  b.applied_force = {2 * mu * w, 0, 0}
  m:cycle(2000)
  local v0, t0 = b.vel.x, m.time
  m:cycle(5000)
  local a = (b.vel.x - v0) / (m.time - t0)
  test.near(a, mu * g, 1e-3, "acceleration")  -- (2 mu W - mu W)/m
  local c = m:contacts()[1]
  test.equal(c.slip, 1, "the contact slides")
  test.near(c.shear_force:norm(), mu * c.normal_force, 1e-6, "|Fs| = mu Fn")
end)

test.case("rolling resistance (rrlinear) decelerates a rolling ball at 5/7 mu_r g", function()
  local g, R, mur, v = 9.81, 0.01, 0.05, 0.5
  local m = talus.model{gravity = {0, 0, -g}}
  m:wall_plane{name = "floor", normal = {0, 0, 1}, size = 100}
  m:contact_model{model = "rrlinear", kn = 1e6, ks = 1e6, fric = 1.0, rr_fric = mur, dp_nratio = 0.5}
  local b = m:ball{pos = {0, 0, R}, radius = R, density = 2000, damp = 0.7}
  m:cycle(20000)  -- settle
  b.damp = 0
  b.vel = {v, 0, 0}
  b.spin = {0, v / R, 0}  -- rolling without slip
  m:cycle(2000)
  local v0, t0 = b.vel.x, m.time
  m:cycle(10000)
  local a = (b.vel.x - v0) / (m.time - t0)
  -- Moment mu_r R Fn against inertia 2/5 m R^2: a = -mu_r g / (1 + 2/5).
  test.near(a, -5 / 7 * mur * g, 2e-3, "deceleration")
  test.is_true(b.vel.x > 0, "still rolling")
  local c = m:contacts()[1]
  test.equal(c.rr_slip, 1, "the rolling moment is at its limit")
  test.near(c.rr_moment:norm(), mur * R * c.normal_force, 1e-6, "|Mr| = mu_r R Fn")
end)

---------------------------------------------------------------- energy

test.case("energy balance: stored = initial + work - dissipation (energy_tracking)", function()
  local m = talus.model{seed = 5, gravity = {0, 0, -9.81}, energy_tracking = true, timestep = 2e-6}
  m:wall_plane{name = "floor", normal = {0, 0, 1}, size = 1}
  local pusher = m:wall_plane{name = "pusher", origin = {-0.03, 0, 0.03}, normal = {1, 0, 0}, size = 0.2}
  pusher.velocity = {0.05, 0, 0}
  m:contact_model{model = "linear", type = "ball-ball", kn = 1e4, ks = 1e4, fric = 0.3, dp_nratio = 0.2, dp_sratio = 0.1}
  m:contact_model{model = "linear", type = "ball-facet", kn = 2e4, ks = 2e4, fric = 0.4, dp_nratio = 0.2}
  for _ = 1, 20 do
    m:ball{pos = {0.04 * (m:random() - 0.5), 0.04 * (m:random() - 0.5), 0.005 + 0.03 * m:random()},
           radius = 0.004, damp = 0.1, vel = {m:random() - 0.5, m:random() - 0.5, 0},
           spin = {50 * (m:random() - 0.5), 50 * (m:random() - 0.5), 50 * (m:random() - 0.5)}}
  end
  m:update_forces()
  local e0 = m.kinetic_energy + m.strain_energy
  m:cycle(20000)
  local e = m.energy
  test.near(e.kinetic, m.kinetic_energy, 0, "energy.kinetic")
  test.near(e.strain, m.strain_energy, 0, "energy.strain")
  for _, k in ipairs{"slip", "dashpot", "local_damping", "boundary_work", "body_work"} do
    test.is_true(e[k] > 0, k .. " > 0 (the run exercises it), got " .. e[k])
  end
  local input = e0 + e.body_work + e.boundary_work
  local balance = e.kinetic + e.strain - (input - e.local_damping - e.slip - e.dashpot)
  test.is_true(math.abs(balance) < 1e-3 * input,
    string.format("energy balance off by %.3g of the input %.3g", balance, input))
end)

---------------------------------------------------------------- determinism

-- 96 slightly overlapping balls in a box with a moving side wall, storage reordered often.
local function settle(threads)
  local m = talus.model{seed = 3, gravity = {0, 0, -9.81}}
  m.threads = threads
  m.reorder_every = 2
  local L = 0.01
  local box = m:wall_box{name = "box", lo = {0, 0, 0}, hi = {L, L, 2 * L}}
  m:contact_model{model = "linear", type = "ball-ball", kn = 1e4, ks = 1e4, fric = 0.5, dp_nratio = 0.1}
  m:contact_model{model = "rrlinear", type = "ball-facet", kn = 2e4, ks = 2e4, fric = 0.3, rr_fric = 0.1}
  for i = 0, 3 do
    for j = 0, 3 do
      for k = 0, 5 do
        m:ball{pos = {(i + 0.5) * L / 4, (j + 0.5) * L / 4, (k + 0.5) * L / 4},
               radius = 1.2e-3 + 0.15e-3 * m:random(), damp = 0.1,
               vel = {0.2 * (m:random() - 0.5), 0.2 * (m:random() - 0.5), 0.2 * (m:random() - 0.5)}}
      end
    end
  end
  box.xmax.velocity = {-0.01, 0, 0}
  m:cycle(400)
  local out = {time = m.time, ids = m:ids(), contacts = m.contact_count, walls = {}}
  for _, q in ipairs{"pos", "vel", "spin", "force", "moment"} do out[q] = m:get(q) end
  for _, w in ipairs(m:walls()) do out.walls[#out.walls + 1] = w.force end
  test.equal(m.threads, threads, "threads in use")
  m.threads = 1
  return out
end

test.case("1 and 2 threads give bit-identical results", function()
  local a, b = settle(1), settle(2)
  test.equal(a.time, b.time, "time")
  test.equal(a.contacts, b.contacts, "contacts")
  test.is_true(a.contacts > 20, "a packing with contacts, got " .. a.contacts)
  test.equal(#a.ids, #b.ids, "balls")
  for k = 1, #a.ids do test.equal(a.ids[k], b.ids[k], "storage order") end
  local moving = 0
  for _, q in ipairs{"pos", "vel", "spin", "force", "moment"} do
    for k = 1, #a[q] do
      if a[q][k] ~= b[q][k] then
        error(string.format("%s[%d] differs: %.17g (1 thread) and %.17g (2 threads)", q, k, a[q][k], b[q][k]))
      end
    end
  end
  for k = 1, #a.vel do if a.vel[k] ~= 0 then moving = moving + 1 end end
  test.is_true(moving > 0, "balls move")
  for k = 1, #a.walls do test.is_true(a.walls[k] == b.walls[k], "wall force " .. k) end
end)
