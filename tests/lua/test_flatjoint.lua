-- The flat joint (flatjoint) on single contacts against hand calculation (physics.md,
-- "Flat joint"): uniform tension and shear, progressive bending and the residual moment
-- of a broken joint under compression, slit and gapped joints, twist, and the same
-- elastic response for any element layout.
local talus = require "talus"
local test = require "talus.test"
local pi = math.pi

local R = 0.01
local A = pi * R ^ 2
local I = pi * R ^ 4 / 4
local KN = 1e12

-- Two touching balls with a flat joint, bonded unless told otherwise; both held, ball 2
-- driven by fixed velocity and spin.
local function pair(props, bonded)
  local m = talus.model{ timestep = 1e-6 }
  local p = { model = "flatjoint", type = "ball-ball", gap = 1e-9, fj_kn = KN, fj_ks = KN,
              fj_ten = 1e12, fj_coh = 1e12 }
  for k, v in pairs(props or {}) do p[k] = v end
  m:contact_model(p)
  local a = m:ball{ pos = {0, 0, 0}, radius = R, fix = "all" }
  local b = m:ball{ pos = {2 * R, 0, 0}, radius = R, fix = "all" }
  m:update_forces()
  if bonded ~= false then test.equal(m:bond{}, 1, "joint bonded") end
  return m, a, b, m:contacts()[1]
end

-- Cycles until `stop(c)` or `max` steps; returns the largest `measure(c)` seen before.
local function run_until(m, c, stop, measure, max)
  local peak = 0
  for _ = 1, max do
    m:cycle(1)
    if stop(c) then return peak end
    peak = math.max(peak, measure(c))
  end
  error("condition not reached within " .. max .. " steps")
end

local function tension(c) return -c.force.x end  -- pulling ball 2 back towards ball 1

test.case("uniform tension fails every element at once at sigma_c A, for 1x1, 3x1 and 10x5", function()
  local ten = 1e6
  for _, layout in ipairs{ {1, 1}, {3, 1}, {10, 5} } do
    local m, a, b, c = pair{ fj_ten = ten, fj_nr = layout[1], fj_nal = layout[2] }
    test.equal(c:element_count(), layout[1] * layout[2], "elements")
    b.vel = {1e-3, 0, 0}
    local peak = run_until(m, c, function(k) return k.fj_nbond < k:element_count() end, tension, 5000)
    test.near(peak, ten * A, 1e-3, "peak tension " .. layout[1] .. "x" .. layout[2])
    test.equal(c.fj_nbond, 0, "all elements broke in the same step")
    test.equal(#m:cracks{ mode = "tension" }, layout[1] * layout[2], "one tension crack per element")
    test.equal(c:element(1).state, 1, "element state: broken in tension")
    test.near(c.force:norm(), 0, 1e-12, "no force once open")
    m:cycle(10)
    test.is_true(not c:exists(), "an open, unbonded joint is deleted like any contact")
  end
end)

test.case("pure normal load: 1x1, 3x1 and 10x5 layouts give the same elastic response kn A d", function()
  local forces = {}
  for _, layout in ipairs{ {1, 1}, {3, 1}, {10, 5} } do
    local m, a, b, c = pair{ fj_nr = layout[1], fj_nal = layout[2] }
    b.vel = {-1e-3, 0, 0}
    m:cycle(1000)  -- closes 1e-6 m
    forces[#forces + 1] = c.force.x
    test.near(c.force.x, KN * A * 1e-6, 1e-9, "compression " .. layout[1] .. "x" .. layout[2])
    test.near(c.moment:norm(), 0, 1e-9, "no moment")
  end
  test.near(forces[2], forces[1], 1e-12)
  test.near(forces[3], forces[1], 1e-12)
end)

test.case("bonding after the layout changed bonds the new layout: every element carries kn A_e d", function()
  local m, a, b, c = pair{ fj_nr = 1, fj_nal = 3 }
  c.fj_nr, c.fj_nal = 2, 4
  c:bond()
  test.equal(c:element_count(), 8, "elements laid out 2 x 4 at once")
  test.equal(c.fj_nbond, 8, "all bonded")
  b.vel = {1e-3, 0, 0}
  m:cycle(1000)  -- opens 1e-6 m: only bonded elements carry tension
  test.equal(c.fj_nbond, 8, "still bonded after cycling")
  test.near(-c.force.x, KN * A * 1e-6, 1e-9, "tension kn A d over the whole interface")
  c:unbond()
  test.equal(c:element_count(), 8, "unbonding keeps the layout")
  test.equal(c.fj_nbond, 0, "none bonded")
end)

test.case("shear under constant normal stress fails at (c - sigma tan phi) A", function()
  local coh, fa, sigma = 2e6, 30, -1e6
  local m, a, b, c = pair{ fj_coh = coh, fj_fa = fa, fj_fric = 0.3 }
  b.vel = {-1e-3, 0, 0}
  m:cycle(math.floor(-sigma / KN / 1e-9 + 0.5))
  test.near(-c.force.x / A, sigma, 1e-6, "normal stress")
  b.vel = {0, 1e-3, 0}
  local peak = run_until(m, c, function(k) return k.fj_nbond == 0 end,
                         function(k) return math.abs(k.force.y) end, 20000)
  test.near(peak, (coh - sigma * math.tan(fa * pi / 180)) * A, 2e-3, "peak shear")
  test.equal(m:cracks()[1].mode, "shear")
  -- afterwards the element slides with friction: |Fs| = mu |Fn|
  m:cycle(100)
  local e = c:element(1)
  test.near(e.fs:norm(), 0.3 * math.abs(e.fn), 1e-9, "Coulomb friction after failure")
  test.equal(e.slip, 1, "sliding")
end)

test.case("bending breaks the tensile half first; the compressed half holds", function()
  local ten = 1e6
  -- two half-disc elements; ball 2 turns about z, so one half opens and the other closes
  local m, a, b, c = pair{ fj_ten = ten, fj_nal = 2 }
  b.spin = {0, 0, 1e-2}
  local peak = run_until(m, c, function(k) return k.fj_nbond < 2 end,
                         function(k) return k.moment:norm() end, 100000)
  -- the open half fails when its mean stress kn theta (2R^3/3) / (pi R^2 / 2) reaches
  -- sigma_c, while the whole joint carries M = kn I theta: M = sigma_c 3 pi^2 R^3 / 16
  test.near(peak, ten * 3 * pi * pi * R ^ 3 / 16, 2e-3, "moment at the first failure")
  test.equal(c.fj_nbond, 1, "one element left")
  local broken = m:cracks()[1].element
  test.is_true(c:element(broken).state == 1 and c:element(3 - broken).state == 3, "the other half still bonded")
  test.is_true(c:element(3 - broken).fn < 0, "the bonded half is compressed")
end)

-- An element's fn and gap are not stored but follow from the joint's gap and rotation:
-- over a bent and pressed 3 x 4 joint, the gaps lie on one plane through fj_gap (their
-- area-weighted mean is fj_gap, the centroid of the whole disc being its centre) and a
-- bonded element's fn is -kn times its area times its centroid gap.
test.case("element gaps and normal forces follow the interface's gap and rotation", function()
  local m, a, b, c = pair{ fj_nr = 3, fj_nal = 4 }
  b.vel = {-1e-4, 0, 0}
  b.spin = {0, 2e-2, 1e-2}
  m:cycle(50)
  test.equal(c.fj_nbond, 12, "still bonded")
  local mean, lo, hi, worst = 0, math.huge, -math.huge, 0
  for k = 1, 12 do
    local ring = (k - 1) // 4 + 1  -- annuli of radii (ring - 1) R / 3 .. ring R / 3
    local area = A * ((ring / 3) ^ 2 - ((ring - 1) / 3) ^ 2) / 4
    local e = c:element(k)
    mean = mean + area * e.gap / A
    lo, hi = math.min(lo, e.gap), math.max(hi, e.gap)
    worst = math.max(worst, math.abs(e.fn - KN * area * e.gap) / (KN * area))
  end
  test.is_true(lo < 0 and hi - lo > 0.5 * -lo, "pressed and bent: the gaps differ (" .. lo .. " to " .. hi .. ")")
  local scale = math.max(-lo, hi)
  test.is_true(worst <= 1e-12 * scale, "fn = kn A_e gap_e, off by " .. worst .. " m of gap")
  test.is_true(math.abs(mean - c.fj_gap) <= 1e-12 * scale, "area-weighted mean gap " .. mean .. " = fj_gap " .. c.fj_gap)
end)

test.case("a fully broken joint still resists rotation while compressed: M = kn I theta", function()
  local m, a, b, c = pair({ fj_nr = 2, fj_nal = 4 }, false)  -- slit: no bond at all
  b.vel = {-1e-3, 0, 0}
  m:cycle(1000)            -- compressed by 1e-6 m
  b.vel = {0, 0, 0}
  b.spin = {0, 0, 1e-3}    -- theta R stays below 1e-6 for 100 steps: the disc stays closed
  m:cycle(50)
  local theta = 50 * 1e-6 * 1e-3
  test.near(c.moment:norm(), KN * I * theta, 1e-6, "bending resistance of the closed disc")
  -- rotate further, faster: theta R exceeds the closure, part of the disc opens, and the
  -- moment falls behind kn I theta
  b.spin = {0, 0, 1}
  m:cycle(300)
  local theta2 = theta + 300 * 1e-6
  test.is_true(c.moment:norm() < KN * I * theta2, "an opening joint is softer")
  test.is_true(c.moment:norm() > 0.2 * KN * I * theta2, "but still resists")
end)

test.case("a slit joint carries compression and no tension", function()
  local m, a, b, c = pair({ gap = 1e-6 }, false)  -- the contact lives while the gap < 1e-6
  b.vel = {-1e-3, 0, 0}
  m:cycle(500)
  test.near(c.force.x, KN * A * 5e-7, 1e-9, "compression")
  b.vel = {1e-3, 0, 0}
  m:cycle(600)  -- now open by 1e-7
  test.near(c.fj_gap, 1e-7, 1e-6, "open")
  test.near(c.force:norm(), 0, 1e-12, "no tension")
  test.equal(m.crack_count, 0, "nothing to break")
end)

test.case("a gapped joint carries nothing until its gap closes", function()
  local g0 = 3e-7
  local m, a, b, c = pair({ fj_gap0 = g0 }, false)
  m:unbond{}  -- unbonded with the interface gap fj_gap0
  test.near(c.fj_gap, g0, 1e-12, "initial gap")
  b.vel = {-1e-3, 0, 0}
  m:cycle(250)  -- closes 2.5e-7 < g0
  test.near(c.force:norm(), 0, 1e-12, "gap still open")
  m:cycle(750)  -- closed 1e-6: overlap 7e-7 beyond the gap
  test.near(c.force.x, KN * A * (1e-6 - g0), 1e-9, "force after closing")
end)

test.case("twist: elements shear around the axis and fail together at M_t = 4 c R^3 / 3", function()
  local coh = 1e6
  local m, a, b, c = pair{ fj_coh = coh, fj_nal = 2 }
  b.spin = {1e-2, 0, 0}
  local peak = run_until(m, c, function(k) return k.fj_nbond < 2 end,
                         function(k) return math.abs(k.moment.x) end, 100000)
  -- each half disc shears by theta rc at its centroid rc = 4R/(3 pi): failure when
  -- ks theta rc = c, with M = 2 (c A/2) rc
  test.near(peak, 4 * coh * R ^ 3 / 3, 2e-3, "twisting moment at failure")
  test.equal(c.fj_nbond, 0, "both halves failed in shear")
  test.equal(#m:cracks{ mode = "shear" }, 2)
end)

-- fj_t1 is kept as two components in a frame that follows from the normal alone, and
-- that frame switches where the normal comes within 26 degrees of x (FlatJointModel::
-- reference_axis): the layout must still turn with the pair, through the switch.
test.case("the element layout turns with the pair: a rigid rotation through the frame switch and a twist", function()
  local m, a, b, c = pair()
  local centre = { x = R, y = 0, z = 0 }
  local function drive(w)  -- both balls spin at w and move as one body about the centre
    for _, ball in ipairs{ a, b } do
      local p = ball.pos
      local r = { p.x - centre.x, p.y - centre.y, p.z - centre.z }
      ball.vel = { w[2] * r[3] - w[3] * r[2], w[3] * r[1] - w[1] * r[3], w[1] * r[2] - w[2] * r[1] }
      ball.spin = w
    end
    m:cycle(1)
  end
  local function near_vec(v, want, what)
    for _, k in ipairs{ "x", "y", "z" } do test.near(v[k], want[k], 1e-6, what .. " " .. k) end
  end
  m.timestep = 1e-4
  local n0, t0 = c.normal, c.fj_t1  -- before any rotation: the normal x, t1 = n x y = z
  test.near(t0.z, 1, 1e-15, "the first t1 is n x y")
  -- about y, 1e-3 rad a step, to 60 degrees: the normal leaves the x cap at 25.8
  for _ = 1, 1047 do drive{ 0, 10, 0 } end
  local n = c.normal
  test.near(math.deg(math.acos(n.x)), 60, 0.1, "the pair turned 60 degrees")
  near_vec(c.fj_t1, n:cross(talus.vec(0, 1, 0)), "t1 turned with it: n x y")
  test.near(c.fj_t1:norm(), 1, 1e-12, "a unit vector")
  test.near(c.fj_t1:dot(n), 0, 1e-12, "in the plane")
  test.near(c.fj_thetab:norm(), 0, 1e-12, "a rigid rotation does not bend the joint")
  -- twist both about the normal by 30 degrees: t1 turns about n by as much
  -- twist both about the normal by 30 degrees: t1 turns about n by as much, and the
  -- elements' shear forces (from the orbit's integration), kept along t1 and n x t1, do
  -- not change: nothing moves relative to the joint
  local t1, fs = c.fj_t1, {}
  for k = 1, c:element_count() do fs[k] = c:element(k).fs end
  for _ = 1, 524 do drive{ 10 * n.x, 10 * n.y, 10 * n.z } end
  local th = 524e-3
  local want = t1 * math.cos(th) + n:cross(t1) * math.sin(th)
  near_vec(c.fj_t1, want, "t1 twisted with the pair")
  for k = 1, c:element_count() do
    local e, f0 = c:element(k).fs, fs[k]:norm()
    test.is_true(f0 > 0 and (e - fs[k]):norm() <= 1e-9 * f0,
                 string.format("element %d: shear %.17g N before, changed by %.3g N", k, f0, (e - fs[k]):norm()))
  end
end)

test.case("with fj_emod the stiffness per area is E*/L of the current radii, read as fj_kn, and follows a new modulus", function()
  local m, a, b, c = pair{ fj_kn = 0, fj_ks = 0, fj_emod = 1e9, fj_kratio = 2 }
  test.equal(c.fj_kn, 1e9 / (2 * R), "fj_kn = E*/(R1 + R2)")
  test.equal(c.fj_ks, c.fj_kn / 2, "fj_ks = fj_kn / fj_kratio")
  -- pulled apart by v dt a step: the tension is the stiffness of that step times A and
  -- the gap (a total form: a new modulus rescales the whole force)
  local v, dt = 1e-3, m.timestep
  b.vel = {v, 0, 0}
  m:cycle(1)
  test.near(tension(c), c.fj_kn * A * v * dt, 1e-9, "kn A v dt")
  c.fj_emod = 2e9
  test.equal(c.fj_kn, 2e9 / (2 * R), "a new modulus: a new stiffness")
  m:cycle(1)
  test.near(tension(c), c.fj_kn * A * 2 * v * dt, 1e-9, "the next step's force at the new stiffness")
  test.raises(function() c.fj_kn = 1e12 end, "either as a modulus")
  test.raises(function() m:scatter{ model = "flatjoint", property = "fj_ks", uniform = 0.1 } end,
              "follows from their other properties (fj_emod): scatter those instead")
  test.equal(m:scatter{ model = "flatjoint", property = "fj_emod", uniform = 0.1 }, 1, "the modulus scatters")
  test.is_true(c.fj_emod ~= 2e9 and math.abs(c.fj_emod / 2e9 - 1) <= 0.1, "within 10 %: " .. c.fj_emod)
  c.fj_emod = 2e9
  test.equal(c.fj_emod, 2e9, "the refused set left the joint as it was")
  c.fj_emod = 0
  c.fj_kn, c.fj_ks = 1e12, 5e11
  test.equal(c.fj_kn, 1e12, "per area once the modulus is 0")
  test.raises(function()
    talus.model{}:contact_model{ model = "flatjoint", type = "ball-ball", fj_emod = 1e9, fj_kn = 1e12 }
  end, "either as a modulus")
end)

-- tests/data/format8_flatjoint_emod.h5, saved by Talus 1732f6b (checkpoint format 8:
-- stiffnesses per joint): the script below up to the save, with cs[2]'s fj_kn and fj_ks
-- set by hand beside the rule's fj_emod, which that engine allowed.
test.case("a format-8 file's per-joint stiffnesses convert to the same joints", function()
  local dir = debug.getinfo(1, "S").source:match("^@(.*)/[^/]*$") or "."
  local old = talus.restore(dir .. "/../data/format8_flatjoint_emod.h5")
  local function build()
    local m = talus.model{ seed = 1 }
    m:contact_model{ model = "flatjoint", type = "ball-ball", gap = 1e-9, fj_emod = 1e9, fj_kratio = 2, fj_nal = 3,
                     fj_ten = 1e12, fj_coh = 1e12, fj_fric = 0.5 }
    local radii, x = { 1e-3, 1.2e-3, 0.9e-3 }, 0
    for i, r in ipairs(radii) do
      if i > 1 then x = x + radii[i - 1] + r end
      m:ball{ pos = { x, 0, 0 }, radius = r, density = 2650 }
    end
    m:update_forces()
    m:bond{ gap = { -1, 1e-9 } }
    local cs = m:contacts()
    cs[2].fj_emod = 0  -- (now: the joint set by hand has no modulus)
    cs[2].fj_kn, cs[2].fj_ks = 3e12, 1e12
    m.timestep = 1e-8
    for b in m:balls() do b.vel = { -b.pos.x * 10, 1e-3 * b.id, 0 } end
    m:cycle(20)
    return m
  end
  local new = build()
  local co, cn = old:contacts(), new:contacts()
  test.equal(co[1].fj_emod, 1e9, "the joint its modulus gave keeps the modulus")
  test.equal(co[1].fj_kn, 1e9 / (1e-3 + 1.2e-3), "and reads its stiffness from it")
  test.equal(co[2].fj_emod, 0, "the joint set by hand loses it")
  test.equal(co[2].fj_kn, 3e12, "and keeps its fj_kn")
  test.equal(co[2].fj_ks, 1e12, "and fj_ks")
  -- (the same to rounding, not bit for bit: the file's 20 steps ran with the gap in
  -- double precision, kept in single since, which moves the lever arms by ~1e-11)
  local function same(what)
    for i = 1, 2 do
      for _, f in ipairs{ "force", "moment" } do
        local a, b = co[i][f], cn[i][f]
        test.is_true((a - b):norm() <= 1e-9 * b:norm(),
                     string.format("%s: joint %d %s off by %.3g of %.3g", what, i, f, (a - b):norm(), b:norm()))
      end
    end
    for id = 1, 3 do test.near(old:find_ball(id).pos.y, new:find_ball(id).pos.y, 1e-12, what .. ": ball " .. id) end
  end
  same("restored")
  old:cycle(10)
  new:cycle(10)
  same("10 steps on")
end)

-- tests/data/format9_flatjoint_t1.h5, saved by Talus ba69f4b (checkpoint format 9: fj_t1
-- as a vector), from the script below up to the save: a joint sheared, bent and twisted
-- for 300 steps, so that its t1 has turned away from the axes.
test.case("a format-9 file's fj_t1 converts to the two components this build keeps", function()
  local dir = debug.getinfo(1, "S").source:match("^@(.*)/[^/]*$") or "."
  local old = talus.restore(dir .. "/../data/format9_flatjoint_t1.h5")
  local new = talus.model{ timestep = 1e-6 }
  new:contact_model{ model = "flatjoint", type = "ball-ball", gap = 1e-9, fj_kn = 1e12, fj_ks = 1e12,
                     fj_ten = 1e12, fj_coh = 1e12, fj_nal = 3 }
  new:ball{ pos = {0, 0, 0}, radius = 0.01, fix = "all" }
  local b = new:ball{ pos = {0.02, 0, 0}, radius = 0.01, fix = "all" }
  new:update_forces()
  new:bond{}
  b.vel = {0, 0.3, -0.2}
  b.spin = {40, 25, -15}
  new:cycle(300)
  local function same(what)
    local co, cn = old:contacts()[1], new:contacts()[1]
    local dt1 = (co.fj_t1 - cn.fj_t1):norm()
    test.is_true(dt1 <= 1e-7, string.format("%s: fj_t1 %.3g apart", what, dt1))
    for _, f in ipairs{ "force", "moment" } do
      local d = (co[f] - cn[f]):norm()
      test.is_true(d <= 1e-6 * cn[f]:norm(), string.format("%s: %s %.3g apart of %.3g", what, f, d, cn[f]:norm()))
    end
    return co, cn
  end
  -- (the file's 300 steps turned the frame to first order, as builds before the exact
  -- frame rotation did, 1e-10 off the exact turn per step: 2e-8 of t1 apart from this
  -- build's 300 steps; a joint decoded in the wrong frame is off by order one)
  local co, cn = same("restored")
  test.is_true(math.abs(cn.fj_t1.y) > 5e-3, "t1 turned away from z (" .. cn.fj_t1.y .. ")")
  test.equal(co.fj_t1_local.z, 0, "kept in the plane")
  old:cycle(100)
  new:cycle(100)
  same("100 steps on")
end)

test.case("a partly broken 3x4 joint saves and restores bit-identically, elements included", function()
  local dir = test.out_dir("flatjoint")
  local path = dir .. "/partly_broken.h5"
  local m, a, b, c = pair{ fj_ten = 1e6, fj_nr = 3, fj_nal = 4, fj_fric = 0.5 }
  b.spin = {0, 0.6e-2, 1e-2}
  run_until(m, c, function(k) return k.fj_nbond <= 8 end, function() return 0 end, 100000)
  test.is_true(c.fj_nbond > 0 and c.fj_nbond < 12, "partly broken")
  m:save(path)
  local function trace(model)
    local out = {}
    for _ = 1, 200 do
      model:cycle(1)
      local k = model:contacts()[1]
      out[#out + 1] = string.format("%.17g %.17g %.17g %d %.17g", k.moment.x, k.moment.y, k.moment.z,
                                    k.fj_nbond, k:element(7).fn)
    end
    return table.concat(out, "\n")
  end
  local cracks_before = m.crack_count
  local t1 = trace(m)
  local r = talus.restore(path)
  test.equal(r.crack_count, cracks_before, "crack records restored")
  test.equal(r:contacts()[1]:element_count(), 12, "elements restored")
  test.equal(trace(r), t1, "restored run continues bit-identically")
  os.remove(path)
end)

test.case("bending a 3x4 joint breaks elements one by one, outer tensile elements first", function()
  local m, a, b, c = pair{ fj_ten = 1e6, fj_nr = 3, fj_nal = 4 }
  local order = {}
  m:on("bond_break", function(ev) order[#order + 1] = { element = ev.element, step = ev.step } end)
  b.spin = {0, 1.2e-2, 3e-2}  -- bend about an axis between the sectors' centres
  m:cycle(30000)
  test.is_true(#order >= 3, "several elements broke (" .. #order .. ")")
  local steps = {}
  for _, o in ipairs(order) do steps[o.step] = true end
  local distinct = 0
  for _ in pairs(steps) do distinct = distinct + 1 end
  test.is_true(distinct >= 3, "at different steps (" .. distinct .. ")")
  test.is_true(order[1].element > 8, "the first to fail is in the outer annulus (element " .. order[1].element .. ")")
  for _, cr in ipairs(m:cracks()) do test.equal(cr.mode, "tension", "bending opens the joint") end
  test.is_true(c.fj_nbond > 0, "the compressed side still holds")
end)

test.case("contacts that form during cycling get the rule's model: an unbonded flat joint", function()
  local m = talus.model{ timestep = 1e-6 }
  m:contact_model{ model = "flatjoint", type = "ball-ball", fj_kn = KN, fj_ks = KN, fj_nal = 3, fj_fric = 0.5 }
  m:ball{ pos = {0, 0, 0}, radius = R, fix = "all" }
  local b = m:ball{ pos = {2 * R + 1e-6, 0, 0}, radius = R, fix = "all" }
  b.vel = {-1e-3, 0, 0}
  m:cycle(500)                           -- 5e-7 m closer: still apart, no contact
  test.equal(m.contact_count, 0, "not yet touching")
  m:cycle(1500)                          -- 1.5e-6 m closer: 5e-7 m overlap
  local c = m:contacts()[1]
  test.equal(c.model, "flatjoint")
  test.equal(c.fj_nbond, 0, "unbonded")
  test.equal(c:element_count(), 3)
  test.near(c.fj_gap, c.gap, 1e-6, "the interface gap follows the contact gap")
  test.near(c.force.x, KN * A * -c.gap, 1e-3, "compression kn A overlap")
end)

test.case("bonded samples give bit-identical results on 1 and 2 threads (flat joints and parallel bonds)", function()
  local function run(threads, model)
    local m = talus.model{ seed = 2, threads = threads }
    local props = model == "flatjoint"
      and { model = model, type = "ball-ball", gap = 1e-9, fj_kn = 1e10, fj_ks = 1e10, fj_ten = 2e5, fj_coh = 4e5,
            fj_nr = 2, fj_nal = 3, fj_fric = 0.4 }
      or { model = model, type = "ball-ball", gap = 1e-9, kn = 1e5, ks = 1e5, fric = 0.4, pb_kn = 1e10, pb_ks = 1e10,
           pb_ten = 2e5, pb_coh = 4e5 }
    m:contact_model(props)
    for k = 0, 3 do for j = 0, 3 do for i = 0, 3 do
      m:ball{ pos = {2 * R * i, 2 * R * j, 2 * R * k}, radius = R, damp = 0.3 }
    end end end
    m:update_forces()
    m:bond{ gap = {-1, 1e-9} }
    m:scatter{ model = model, property = model == "flatjoint" and "fj_ten" or "pb_ten", uniform = 0.3 }
    m:fix("vel", talus.range.halfspace{ point = {0, 0, R}, normal = {0, 0, -1} })  -- the bottom layer held
    for b in m:balls(talus.range.halfspace{ point = {0, 0, 5 * R}, normal = {0, 0, 1} }) do
      b:fix("vel"); b.vel = {0.02, 0, 0.05}  -- the top layer pulled up and sideways
    end
    m:cycle(1500)
    local out = {}
    for _, x in ipairs(m:get("pos")) do out[#out + 1] = string.format("%.17g", x) end
    return table.concat(out, " "), m.crack_count
  end
  for _, model in ipairs{ "flatjoint", "linearpbond" } do
    local a, ca = run(1, model)
    local b, cb = run(2, model)
    test.is_true(ca > 0, model .. ": bonds broke (" .. ca .. ")")
    test.equal(ca, cb, model .. ": same cracks")
    test.is_true(a == b, model .. ": same positions, bit for bit")
  end
  talus.model{ threads = 1 }  -- threads are process-wide: back to one for the other tests
end)

-- tests/data/flatjoint_format1.h5: a 3x4 joint sheared, bent and twisted until partly
-- broken, saved by Talus 67fea30 (checkpoint format 1, global element shear forces).
test.case("a format-1 checkpoint's bend rotation and element shear forces are read into the interface frame", function()
  local dir = debug.getinfo(1, "S").source:match("^@(.*)/[^/]*$") or "."
  local m = talus.restore(dir .. "/../data/flatjoint_format1.h5")
  local c = m:contacts()[1]
  test.is_true(c.fj_nbond > 0 and c.fj_nbond < 12, "partly broken")
  local n, t1 = c.normal, c.fj_t1
  local t2 = n:cross(t1)
  -- the saved interface force (old code) against the sum of the converted elements
  local f = { x = 0, y = 0, z = 0 }
  local shear = 0
  for k = 1, c:element_count() do
    local e = c:element(k)
    test.equal(e.fs.z, 0, "in the plane")
    shear = shear + e.fs:norm()
    for _, ax in ipairs{ "x", "y", "z" } do f[ax] = f[ax] - e.fn * n[ax] + e.fs.x * t1[ax] + e.fs.y * t2[ax] end
  end
  test.is_true(shear > 1, "the elements carry shear (" .. shear .. " N)")
  local F = c.force
  test.near(f.x, F.x, 1e-12 * F:norm(), "force x")
  test.near(f.y, F.y, 1e-12 * F:norm(), "force y")
  test.near(f.z, F.z, 1e-12 * F:norm(), "force z")
  test.equal(c.fj_thetab.z, 0, "bend rotation in the plane")
  test.is_true(c.fj_thetab:norm() > 0, "bent")
  -- and the next step's force and moment (the moment mostly from the converted bend
  -- rotation) are the old ones plus a small increment
  local F0, M0 = F, c.moment
  m:cycle(1)
  test.is_true((c.force - F0):norm() < 0.01 * F0:norm(), "force continues smoothly")
  test.is_true((c.moment - M0):norm() < 0.01 * M0:norm(), "moment continues smoothly")
end)
