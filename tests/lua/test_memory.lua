-- m:memory(), what a model's storage holds, against the layout it counts: after a
-- restore every array holds exactly its entries, so each part is its count times the
-- bytes of one entry; the parts add up to the total; detection's grids are not kept.
local talus = require "talus"
local test = require "talus.test"
local fixtures = dofile((debug.getinfo(1, "S").source:match("^@(.*)/[^/]*$") or ".") .. "/fixtures.lua")

test.case("m:memory() after a restore: each part is its entries times their size", function()
  local o = { R = 1e-3, nx = 4, nz = 6, K = 1e14 }
  local m = fixtures.lattice(o)
  local nb = o.nx * o.nx * o.nz
  -- bonds along the three lattice directions
  local nc = 3 * o.nx * o.nx * o.nz - 2 * o.nx * o.nz - o.nx * o.nx
  test.equal(m.contact_count, nc, "lattice bonds")
  m:cycle(3)
  local path = test.out_dir("memory") .. "/lattice.h5"
  m:save(path)
  local r = talus.restore(path)
  r:cycle(1)
  local t = r:memory()
  local sum = 0
  for k, v in pairs(t) do
    if k ~= "total" then sum = sum + v end
    test.is_true(v >= 0 and v == math.floor(v), k .. " is a whole number of bytes")
  end
  test.equal(t.total, sum, "the parts add up to the total")
  test.equal(t["broad phase"], nil, "detection's grids live only during a rebuild")
  test.equal(t["contacts.linearpbond.common"], 96 * nc, "common data: 96 B a contact")
  -- the diagonal neighbours lie beyond the reach: each pair is a bond
  test.equal(t.pairs, 16 * nc, "pairs: 16 B each, one per bond")
  test.equal(t["pair lists"], 3 * 4 * (nb + 1) + 4 * nc, "pair lists: three offsets a ball, one entry a pair")
  test.equal(t["rebuild reference"], 12 * nb, "rebuild reference: a position a ball, in single precision")
  local state = t["contacts.linearpbond.state"]
  test.is_true(state > 0 and state % nc == 0, "state: the same bytes for every contact")
  test.equal(t["contacts.linear.state"], 0, "no linear contacts, no linear state")
end)

test.case("applied loads take memory only once a ball has one, and survive a restore", function()
  local m = talus.model{ timestep = 1e-6 }
  local balls = {}
  for i = 1, 10 do balls[i] = m:ball{ pos = {3e-3 * i, 0, 0}, radius = 1e-3 } end
  local before = m:memory().balls
  test.equal(balls[3].applied_force.x, 0, "read as zero while absent")
  test.equal(m:get("applied_moment")[30], 0, "bulk read as zero while absent")
  balls[3].applied_force = {0, 0, 2e-3}
  test.equal(m:memory().balls - before, 10 * 48, "two vectors a ball once one ball has a load")
  m:cycle(100)
  -- a free ball under a constant force: v = F t / m exactly as the integrator sums it
  local b = balls[3]
  test.near(b.vel.z, 2e-3 * 100 * 1e-6 / b.mass, 1e-12, "the load moves its ball")
  test.equal(balls[4].vel.z, 0, "and no other")
  local dir = test.out_dir("memory")
  m:save(dir .. "/applied.h5")
  local r = talus.restore(dir .. "/applied.h5")
  test.equal(r:find_ball(balls[3].id).applied_force.z, 2e-3, "the load comes back")
  local plain = talus.model{}
  for i = 1, 10 do plain:ball{ pos = {3e-3 * i, 0, 0}, radius = 1e-3 } end
  plain:save(dir .. "/plain.h5")
  test.equal(r:memory().balls - talus.restore(dir .. "/plain.h5"):memory().balls, 10 * 48,
             "restored with its columns; a model saved without loads restores without them")
end)

test.case("a ball's mass and inertia follow its radius and density (computed, not stored)", function()
  local m = talus.model{}
  local b = m:ball{ pos = {0, 0, 0}, radius = 2e-3, density = 2650 }
  local function check(r, rho, what)
    local mass = rho * (4 / 3 * math.pi * r * r * r)
    test.near(b.mass, mass, 1e-15, what .. ": m = rho 4/3 pi r^3")
    test.near(b.inertia, 0.4 * mass * r * r, 1e-15, what .. ": I = 2/5 m r^2")
    test.equal(m:get("mass")[1], b.mass, what .. ": m:get('mass') is the same number")
    test.equal(m:get("inertia")[1], b.inertia, what .. ": m:get('inertia') is the same number")
  end
  check(2e-3, 2650, "created")
  b.radius = 3e-3
  check(3e-3, 2650, "radius changed")
  b.density = 1000
  check(3e-3, 1000, "density changed")
  m:ball{ pos = {1, 0, 0}, radius = 1e-3 }
  local path = test.out_dir("memory") .. "/one_ball.h5"
  m:save(path)
  local r = talus.restore(path)
  test.equal(r:find_ball(b.id).mass, b.mass, "restored: the same mass, bit for bit")
  test.equal(r:find_ball(b.id).inertia, b.inertia, "restored: the same inertia, bit for bit")
end)

test.case("a density change sets the automatic time step of the very next step", function()
  -- two touching balls, linear springs kn = ks = k: the step is 0.8 sqrt(min(m/k, I/(k arm^2))),
  -- so a hundredth of the density gives a tenth of the step at once (the model keeps
  -- only the least m/k of its last force computation, and a density change renews it)
  for _, how in ipairs{ "property", "m:set" } do
    local m = talus.model{}
    m:contact_model{ model = "linear", type = "ball-ball", kn = 1e6, ks = 1e6 }
    local a = m:ball{ pos = {0, 0, 0}, radius = 0.01 }
    local b = m:ball{ pos = {0.02 - 1e-7, 0, 0}, radius = 0.01 }
    m:cycle(1)
    local dt1 = m.dt
    if how == "property" then
      a.density, b.density = a.density / 100, b.density / 100
    else
      m:set("density", a.density / 100)
    end
    m:cycle(1)
    test.near(m.dt / dt1, 0.1, 1e-4, how .. ": the step follows the new masses at once")
  end
end)

test.case("a model saved after fixed steps, restored and switched to the automatic step, sums its stiffnesses", function()
  -- fixed steps skip the sums; the file says so, and the first automatic step after the
  -- restore sums them: 0.8 sqrt(min(m/k, I/(ks arm^2))), not the step of no stiffness
  local kn, R = 1e6, 0.01
  local m = talus.model{ timestep = 1e-7 }
  m:contact_model{ model = "linear", type = "ball-ball", kn = kn, ks = 0.5 * kn }
  m:ball{ pos = {0, 0, 0}, radius = R }
  m:ball{ pos = {2 * R - 1e-5, 0, 0}, radius = R }
  m:cycle(3)
  local path = test.out_dir("memory") .. "/fixed_steps.h5"
  m:save(path)
  local r = talus.restore(path)
  r.timestep = "auto"
  local a, b = r:find_ball(1), r:find_ball(2)
  local arm = math.abs(b.pos.x - a.pos.x) / 2  -- (the sums are those at the saved positions)
  r:cycle(1)
  local expected = 0.8 * math.min(math.sqrt(a.mass / kn), math.sqrt(a.inertia / (0.5 * kn * arm * arm)))
  test.near(r.dt, expected, 1e-6, "the first automatic step after the restore")
end)
