-- Material genesis by grain scaling (Potyondy 2016, the procedure of PFC's material-
-- modeling package; physics.md "Material genesis"): a vessel of frictionless walls, a
-- cloud of grains drawn from a PSD at a cloud porosity, frictionless rearrangement, and
-- uniform radius scaling until the isotropic pressure reaches the material pressure.
--   local v = talus.genesis.vessel{ model = m, shape = "cylinder", radius = 0.01905, height = 0.0762 }
--   local r = talus.genesis.pack{ model = m, vessel = v, psd = talus.psd.bentheimer():coarsen(6),
--                                 pressure = 0.1e6 }
local genesis = {}

local options = require "talus.options"
local need, check_options = options.need, options.check
local clock = require("talus.core").clock

-- A vessel: frictionless walls in group "vessel", with a linear ball-facet contact whose
-- stiffness follows from the vessel modulus. shape: "cylinder" (radius, height, base),
-- "box" (lo, hi), "hollow_cylinder" (inner_radius, outer_radius, height, base), or
-- "periodic" (lo, hi): no walls, the model's domain becomes a periodic cell on every
-- axis, and the region is the whole cell (its stress is the cell's: no wall effect).
function genesis.vessel(t)
  local fn = "genesis.vessel"
  check_options(t, fn, { "model", "shape", "radius", "height", "base", "lo", "hi", "inner_radius",
                         "outer_radius", "modulus", "resolution" })
  local m = need(t, "model", fn)
  local shape = t.shape or "cylinder"
  local E = t.modulus or 1e9
  local v = { model = m, shape = shape }
  local base = t.base or {0, 0, 0}
  if shape == "cylinder" or shape == "hollow_cylinder" then
    local h = need(t, "height", fn)
    local R = shape == "cylinder" and need(t, "radius", fn) or need(t, "outer_radius", fn)
    local Ri = shape == "hollow_cylinder" and need(t, "inner_radius", fn) or 0
    if not (R > Ri and h > 0) then error(fn .. ": needs radius > inner radius >= 0 and height > 0", 2) end
    local res = t.resolution or 64
    v.walls = { m:wall_cylinder{ name = "vessel.side", base = base, radius = R, height = h, resolution = res, group = "vessel" },
                m:wall_disk{ name = "vessel.bottom", center = base, normal = {0, 0, 1}, radius = R * 1.01, resolution = res, group = "vessel" },
                m:wall_disk{ name = "vessel.top", center = {base[1], base[2], base[3] + h}, normal = {0, 0, -1},
                             radius = R * 1.01, resolution = res, group = "vessel" } }
    if Ri > 0 then
      v.walls[#v.walls + 1] = m:wall_cylinder{ name = "vessel.core", base = base, radius = Ri, height = h,
                                               resolution = res, inner_facing = false, group = "vessel" }
    end
    v.volume = math.pi * (R * R - Ri * Ri) * h
    -- where a grain of radius r may be centred
    function v.inside(p, r)
      local dx, dy = p[1] - base[1], p[2] - base[2]
      local rr = math.sqrt(dx * dx + dy * dy)
      return rr <= R - r and rr >= Ri + r and p[3] >= base[3] + r and p[3] <= base[3] + h - r
    end
    function v.random_point(u)
      return { base[1] + R * (2 * u() - 1), base[2] + R * (2 * u() - 1), base[3] + h * u() }
    end
    v.region = { cylinder = { base = {base[1], base[2], base[3] + 0.1 * h}, top = {base[1], base[2], base[3] + 0.9 * h},
                              radius = 0.8 * R } }
  elseif shape == "box" or shape == "periodic" then
    local lo, hi = need(t, "lo", fn), need(t, "hi", fn)
    local periodic = shape == "periodic"
    v.walls = {}
    if periodic then
      m.domain = { lo = lo, hi = hi, condition = "periodic" }
    else
      for _, w in pairs(m:wall_box{ name = "vessel", lo = lo, hi = hi, group = "vessel" }) do v.walls[#v.walls + 1] = w end
    end
    v.volume = (hi[1] - lo[1]) * (hi[2] - lo[2]) * (hi[3] - lo[3])
    function v.inside(p, r)
      if periodic then r = 0 end  -- a grain may stick out through a face
      for a = 1, 3 do if p[a] < lo[a] + r or p[a] > hi[a] - r then return false end end
      return true
    end
    function v.random_point(u)
      return { lo[1] + (hi[1] - lo[1]) * u(), lo[2] + (hi[2] - lo[2]) * u(), lo[3] + (hi[3] - lo[3]) * u() }
    end
    local c, d = {}, {}
    for a = 1, 3 do c[a] = 0.5 * (lo[a] + hi[a]); d[a] = 0.4 * (hi[a] - lo[a]) end
    v.region = { box = periodic and { lo = lo, hi = hi }
                       or { lo = {c[1] - d[1], c[2] - d[2], c[3] - d[3]}, hi = {c[1] + d[1], c[2] + d[2], c[3] + d[3]} } }
  else
    error(fn .. ": unknown shape '" .. tostring(shape) .. "' (cylinder, box, hollow_cylinder or periodic)", 2)
  end
  if #v.walls > 0 then
    m:contact_rule{ name = "grain-vessel", type = "ball-facet", groups = "vessel", model = "linear", emod = E,
                    kratio = 1, fric = 0 }
  end
  return v
end

-- The vessel v as it is in model m, a copy of v's model restored from a checkpoint (so a
-- packed sample saved once can be finalised again, as a calibration does per trial): the
-- same geometry and region, with m's walls of group "vessel".
function genesis.vessel_in(m, v)
  local out = {}
  for k, x in pairs(v) do out[k] = x end
  out.model, out.walls = m, {}
  for _, w in ipairs(m:walls()) do
    for _, g in ipairs(w.groups) do if g == "vessel" then out.walls[#out.walls + 1] = w end end
  end
  return out
end

-- Isotropic pressure (compression positive) in the vessel's measurement region.
local function isotropic(s) return -(s[1][1] + s[2][2] + s[3][3]) / 3 end
function genesis.pressure(m, v) return isotropic(m:measure(v.region).stress) end

-- Packs grains into a vessel. Options: model, vessel, psd (an object with
-- sample_volume(volume, uniform)), pressure (target, Pa), cloud_porosity (0.35), emod and
-- kratio of the grain contacts (linear, frictionless during packing), density (2650),
-- density_scaling (true: every grain gets the critical time step of the largest while packing),
-- tolerance (0.05 relative), ratio (mean force ratio of each equilibrium, 1e-3), method
-- ("fire" or "damping", with damp 0.7), fire_dt (2: FIRE's time step may grow to twice the
-- automatic one), max_steps (per equilibrium; 1,000 per mean grain
-- diameter across the vessel, at least 20,000), min_contacts
-- (remove floaters with fewer; nil keeps all), max_iterations (30), group ("grains"), log
-- (true: a line per equilibrium, so a long packing shows how far it is).
function genesis.pack(t)
  local fn = "genesis.pack"
  check_options(t, fn, { "model", "vessel", "psd", "pressure", "cloud_porosity", "emod", "kratio", "density",
                         "tolerance", "min_contacts", "max_iterations", "group", "damp", "zone", "method", "ratio",
                         "max_steps", "density_scaling", "log", "fire_dt" })
  local m, v, psd = need(t, "model", fn), need(t, "vessel", fn), need(t, "psd", fn)
  local target = need(t, "pressure", fn)
  local nc = t.cloud_porosity or 0.35
  local tol = t.tolerance or 0.05
  local group = t.group or "grains"
  local u = function() return m:random() end
  -- 1. the cloud: radii by volume, centres uniform where the grain fits (overlaps allowed).
  -- A zone {psd = fine, inside = function(p) -> boolean, volume = V} gets grains of its own
  -- PSD, the rest of the vessel those of `psd`; both are packed together, so the boundary
  -- has neither a gap nor extra overlap.
  local zone = t.zone
  local classes = { { psd = psd, volume = v.volume, inside = function() return true end } }
  if zone then
    if type(zone.inside) ~= "function" or not zone.psd or not (type(zone.volume) == "number" and zone.volume > 0
        and zone.volume < v.volume) then
      error(fn .. ": zone needs psd, inside (a function of a point) and volume (0 < volume < vessel volume)", 2)
    end
    classes = { { psd = zone.psd, volume = zone.volume, inside = zone.inside },
                { psd = psd, volume = v.volume - zone.volume, inside = function(p) return not zone.inside(p) end } }
  end
  local radii, pos = {}, {}
  for _, c in ipairs(classes) do
    local rs = c.psd:sample_volume((1 - nc) * c.volume, u)
    for i = 1, #rs do
      local p
      local tries = 0
      repeat
        p = v.random_point(u)
        tries = tries + 1
        if tries > 100000 then error(fn .. ": cannot place a grain of radius " .. rs[i] .. " in its zone", 2) end
      until v.inside(p, rs[i]) and c.inside(p)
      radii[#radii + 1] = rs[i]
      pos[#pos + 1] = p[1]; pos[#pos + 1] = p[2]; pos[#pos + 1] = p[3]
    end
  end
  local emod = t.emod or 1e9
  m:contact_rule{ name = "grain-grain", type = "ball-ball", model = "linear", emod = emod,
                  kratio = t.kratio or 1, fric = 0 }
  local density = t.density or 2650
  m:create_balls{ pos = pos, radius = radii, density = density, damp = t.damp or 0.7, group = group }
  -- Density scaling: the packing's equilibrium does not depend on the masses, only the
  -- way there does. With kn proportional to r and mass to r^3, the smallest grains set
  -- the critical time step; giving each grain the density rho (r_max / r)^2 gives every
  -- grain the time step of the largest (2.5 times longer for the Bentheimer curve).
  -- Measured on the CF 10 core, seeds 1-4: 35,810 / 83,220 / 29,190 / 32,240 steps,
  -- against 80,640 / 50,060 / 45,120 / 94,200 without. Grains get their density back
  -- after the packing.
  local scaled = t.density_scaling ~= false
  if scaled then
    local rmax = 0
    for _, r in ipairs(radii) do rmax = math.max(rmax, r) end
    local rho = {}
    for i, r in ipairs(radii) do rho[i] = density * (rmax / r) ^ 2 end
    m:set("density", rho, group)
  end
  -- 2. frictionless rearrangement, then 3. radius scaling to the target pressure. Each
  -- relaxation is a FIRE solve (engine: motion/relax.cpp), which reaches the jammed
  -- equilibrium in about 0.65 of the steps of local damping; letting its time step grow
  -- to twice the automatic one takes 0.6 of the steps again (CF 10 core, seeds 1-6:
  -- 277,410 steps in all at fire_dt 1, 167,970 at 2; CF 14, seeds 1-4: 153,410 and
  -- 127,730; single seeds go either way, the path near jamming being chaotic; seed 1 of
  -- CF 10 took 39,610 steps at 3, against 21,100 at 2).
  -- The slowest modes of a packing take a number of steps that grows with its size in
  -- grains, so the cap per equilibrium does too: a fixed cap sized for a few thousand
  -- grains leaves every equilibrium of a large sample unfinished, and an unfinished one
  -- never ends the packing (CF 3 core: its first relaxation was still at 9e6 Pa, ratio
  -- above 1e-3, after 20,000 steps; CF 10's converged in about 7,600).
  if #radii == 0 then error(fn .. ": the cloud has no grains (cloud_porosity " .. nc .. ")", 2) end
  local mean_r = 0
  for _, r in ipairs(radii) do mean_r = mean_r + r / #radii end
  local cap = t.max_steps or math.max(20000, math.ceil(1000 * v.volume ^ (1 / 3) / (2 * mean_r)))
  local steps = 0
  local function settle()
    local s = m:solve{ ratio = t.ratio or 1e-3, max_ratio = 1, steps = cap,
                       method = t.method or "fire", fire_dt = t.fire_dt or 2 }
    steps = steps + s.steps
    return s
  end
  -- pressure, coordination and porosity
  local function state()
    local x = m:measure(v.region)
    local solid = 0
    for _, r in ipairs(m:get("radius", group)) do solid = solid + 4 / 3 * math.pi * r ^ 3 end
    return isotropic(x.stress), x.coordination, 1 - solid / v.volume
  end
  local t0 = clock()
  local function report(alpha, p, z, eq)
    if t.log then
      print(string.format("genesis.pack: radius factor %.6f, pressure %.4g Pa, coordination %.2f, %d steps%s (%.0f s)",
        alpha, p, z, eq.steps, eq.converged and "" or " (not converged)", clock() - t0))
    end
  end
  local eq = settle()
  local p, z, n = state()
  report(1, p, z, eq)
  local history = { { 1, p, eq.steps } }
  -- Scaling every radius by f adds (f - 1)(r1 + r2) to each overlap; with linear
  -- contacts (kn = E pi r^2 / (r1 + r2)) and no rearrangement the pressure then rises by
  -- K (f - 1), K = Z (1 - n) E / 4. Rearrangement makes the true response softer, by a
  -- factor kappa (about 0.5) that is measured on the large steps far from the target,
  -- where the pressure change stands well above the noise; near the target the last
  -- kappa is kept (secants of small steps near jamming are too noisy to steer with).
  local kappa = 1
  local function stiffness() return kappa * z * (1 - n) * emod / 4 end
  local alpha, iterations = 1, 0
  local max_iterations = t.max_iterations or 30
  local function done() return math.abs(p - target) <= tol * target and eq.converged end
  -- The bracket: the latest scale found to give less than the target (lo) and the latest
  -- found to give more (hi), lo < hi. A Newton step that would leave it, and any step
  -- from an unjammed state (whose pressure says little about how far jamming is), takes
  -- the bracket's middle instead: an overshoot below jamming then costs one relaxation,
  -- not a creep back by small growth steps that each relax to their step limit (CF 20
  -- core, seed 1: two such relaxations of 20,000 steps were 60 % of the packing).
  -- (Only an equilibrium counts as above the target: an unfinished relaxation's pressure
  -- is still falling. Below the target it counts either way. The packing's history
  -- moves the jamming point, so an end found three or more scalings before the other
  -- has gone stale and is dropped: a packing that keeps relaxing towards zero pressure
  -- must not halve an old bracket for ever.)
  local lo, hi, lo_at, hi_at
  local function bracket(a)
    if p > target then
      if not eq.converged then return end
      hi, hi_at = a, iterations
      if lo and (lo >= a or hi_at - lo_at >= 3) then lo = nil end
    else
      lo, lo_at = a, iterations
      if hi and (hi <= a or lo_at - hi_at >= 3) then hi = nil end
    end
  end
  bracket(1)
  while not done() and iterations < max_iterations do
    iterations = iterations + 1
    local f
    local jammed = p > 0 and z >= 4
    if jammed then f = 1 + (target - p) / stiffness() else f = 1.005 end  -- unjammed: grow
    f = math.max(0.97, math.min(1.03, f))
    -- (far below the target a packing is as good as unjammed: the affine stiffness is no guide)
    local lost = not jammed or p < 0.1 * target
    if lo and hi and (lost or alpha * f <= lo or alpha * f >= hi) then
      f = math.max(0.97, math.min(1.03, 0.5 * (lo + hi) / alpha))
    end
    local predicted = stiffness() * (f - 1)
    local r = m:get("radius", group)
    for i = 1, #r do r[i] = r[i] * f end
    m:set("radius", r, group)
    alpha = alpha * f
    eq = settle()
    local p_before = p
    p, z, n = state()
    if jammed and p > 0 and p_before > 3 * target then
      kappa = math.max(0.3, math.min(1, kappa * (p - p_before) / predicted))
    end
    bracket(alpha)
    history[#history + 1] = { alpha, p, eq.steps }
    report(alpha, p, z, eq)
  end
  if scaled then m:set("density", density, group) end
  -- 4. floaters, deleted together (one pass over the contacts)
  local removed = 0
  if t.min_contacts then
    for _, id in ipairs(m:ids(group)) do
      local b = m:find_ball(id)
      local k = 0
      for _, c in ipairs(b:contacts()) do if c.force:norm() > 0 then k = k + 1 end end
      if k < t.min_contacts then b:group("genesis.floaters"); removed = removed + 1 end
    end
    if removed > 0 then m:delete_balls("genesis.floaters") end
  end
  if removed > 0 then p, z, n = state() end
  return {
    balls = m:count(group), pressure = p, target = target, converged = math.abs(p - target) <= tol * target,
    iterations = iterations, scale = alpha, porosity = n, coordination = z, steps = steps,
    floaters_removed = removed, history = history,
  }
end

-- Finalises a packed sample (physics.md, step 6): installs the bond model at grain-grain
-- contacts with gap up to the installation gap, makes fractions of them slit or gapped,
-- scatters strengths, keeps grain-wall contacts linear, releases the vessel and
-- re-equilibrates, and records the parameters in the model's metadata (so a checkpoint
-- of the sample says how it was made). Options:
--   model, vessel, group ("grains"), bond = {model = "flatjoint" | "linearpbond", <properties>},
--   gap (absolute installation gap) or gap_ratio (times the smallest grain radius),
--   slit (fraction, 0), gapped (fraction, 0), gapped_gap (fj_gap0 of gapped joints),
--   scatter = {{property = "fj_ten", uniform = 0.2}, ...}, fric (grain friction after
--   bonding, in the bond properties), new_contacts = {model = ..., <properties>} (the
--   model of grain-grain contacts that form after bonding, as PFC's contact-model table
--   would give them; nil: the bond model, unbonded), release (true: delete the vessel walls),
--   equilibrium ratio (1e-4) or settled (1e-3: the stress in the vessel's region is below
--   and has moved by less than this times the packing pressure over 500 steps), steps
--   (cap, 50000), record = {name = value, ...} (more metadata).
function genesis.finalise(t)
  local fn = "genesis.finalise"
  check_options(t, fn, { "model", "vessel", "group", "bond", "gap", "gap_ratio", "slit", "gapped", "gapped_gap",
                         "scatter", "release", "ratio", "record", "steps", "settled", "new_contacts" })
  local m = need(t, "model", fn)
  local group = t.group or "grains"
  local bond = need(t, "bond", fn)
  local radii = m:get("radius", group)
  if #radii == 0 then error(fn .. ": no grains in group '" .. group .. "'", 2) end
  local rmin = math.huge
  for _, r in ipairs(radii) do rmin = math.min(rmin, r) end
  local gap = t.gap or (t.gap_ratio and t.gap_ratio * rmin)
  if not gap then error(fn .. ": give gap (absolute) or gap_ratio (times the smallest grain radius)", 2) end
  local slit, gapped = t.slit or 0, t.gapped or 0
  if slit < 0 or gapped < 0 or slit + gapped > 1 then error(fn .. ": slit and gapped fractions must be >= 0 and sum to <= 1", 2) end
  local region = t.vessel and t.vessel.region
  local p_pack = region and math.abs(isotropic(m:measure(region).stress)) or 0  -- the packing pressure
  -- 1. the grain-grain rule: the bond model, contacts from the installation gap
  local rule = { name = "grain-grain bond", type = "ball-ball", groups = { group, group }, gap = gap }
  for k, v in pairs(bond) do rule[k] = v end
  m:contact_rules_clear()
  m:contact_rule(rule)
  local function vessel_rule()
    if t.vessel and #t.vessel.walls > 0 then m:contact_rule{ name = "grain-vessel", type = "ball-facet", groups = "vessel", model = "linear",
                                     emod = 1e9, kratio = 1, fric = 0 } end
  end
  vessel_rule()
  m:contact_apply()
  m:update_forces()
  -- 2. bond all within the installation gap, then draw the slit and gapped ones
  local n = m:bond{ gap = { -math.huge, gap }, type = "ball-ball", range = group }
  local cs = m:contacts{ type = "ball-ball", model = bond.model }
  table.sort(cs, function(a, b)
    local a1, b1 = a.ball1.id, b.ball1.id
    if a1 ~= b1 then return a1 < b1 end
    return a.ball2.id < b.ball2.id
  end)
  local n_slit, n_gapped = 0, 0
  for _, c in ipairs(cs) do
    if c.gap <= gap then
      local u = m:random()
      if u < slit then
        c:unbond(); n_slit = n_slit + 1
      elseif u < slit + gapped then
        if t.gapped_gap then c.fj_gap0 = t.gapped_gap end
        c:unbond(); n_gapped = n_gapped + 1
      end
    end
  end
  -- 3. strength scatter
  for _, sc in ipairs(t.scatter or {}) do
    m:scatter{ model = bond.model, property = sc.property, uniform = sc.uniform, sd = sc.sd }
  end
  -- Contacts that form from now on get new_contacts' model (from touching: the rule has
  -- no creation gap); the joints keep theirs (a rule change does not re-create contacts),
  -- and unbonded ones (slit, gapped) end once their gap is open, as contacts of that rule.
  if t.new_contacts then
    if type(t.new_contacts) ~= "table" or not t.new_contacts.model then
      error(fn .. ": new_contacts must be a table {model = ..., <properties>}", 2)
    end
    local later = { name = "grain-grain new", type = "ball-ball", groups = { group, group } }
    for k, v in pairs(t.new_contacts) do later[k] = v end
    m:contact_rules_clear()
    m:contact_rule(later)
    vessel_rule()
  end
  -- 4. release and re-equilibrate
  if t.release ~= false and t.vessel then
    for _, w in ipairs(t.vessel.walls) do if w:exists() then w:delete() end end
  end
  -- Bonds are installed force-free at the packed geometry, so the stress left after the
  -- release is tiny, and so are the contact forces the force ratio is measured against:
  -- the ratio then stays noisy for thousands of steps (CF 10 core: 1e-4 after 5,500
  -- steps, while every stress component was below 1e-6 of the packing pressure after
  -- 1,000). So the re-equilibration also ends once the stress in the region has settled
  -- (it moved by less than `settled` times the packing pressure over a round of 500
  -- steps) and is that small itself. (Mean ratio only: a grain held by a single contact
  -- keeps a max ratio near 1.)
  -- the largest component of a - b (of a when b is nil)
  local function largest(a, b)
    local big = 0
    for i = 1, 3 do for j = 1, 3 do big = math.max(big, math.abs(a[i][j] - (b and b[i][j] or 0))) end end
    return big
  end
  local settled = (t.settled or 1e-3) * p_pack
  local cap = t.steps or 50000
  local eq = { steps = 0, converged = false }
  local last = region and m:measure(region).stress
  while eq.steps < cap and not eq.converged do
    local s = m:solve{ ratio = t.ratio or 1e-4, max_ratio = 2, steps = math.min(500, cap - eq.steps) }
    eq.steps, eq.converged, eq.mean_ratio, eq.max_ratio = eq.steps + s.steps, s.converged, s.mean_ratio, s.max_ratio
    if region and settled > 0 and not eq.converged then
      local now = m:measure(region).stress
      if largest(now, last) <= settled and largest(now) <= settled then eq.converged, eq.settled = true, true end
      last = now
    end
  end
  -- 5. the record
  local record = { ["genesis.bond_model"] = bond.model, ["genesis.installation_gap"] = gap,
                   ["genesis.slit_fraction"] = slit, ["genesis.gapped_fraction"] = gapped,
                   ["genesis.bonds"] = n - n_slit - n_gapped, ["genesis.grains"] = #radii }
  for k, v in pairs(bond) do record["genesis.bond." .. k] = v end
  for k, v in pairs(t.new_contacts or {}) do record["genesis.new_contacts." .. k] = v end
  for _, sc in ipairs(t.scatter or {}) do
    record["genesis.scatter." .. sc.property] = sc.uniform and ("uniform " .. sc.uniform) or ("sd " .. tostring(sc.sd))
  end
  for k, v in pairs(t.record or {}) do record[k] = v end
  for k, v in pairs(record) do m:meta(k, v) end
  return { contacts = n, bonded = n - n_slit - n_gapped, slit = n_slit, gapped = n_gapped,
           installation_gap = gap, equilibrium = eq }
end

return genesis
