-- Grain-scaling genesis: the packing reaches the material pressure within its tolerance,
-- the same seed gives the same sample, and bad options are errors.
local talus = require "talus"
local test = require "talus.test"
local fixtures = dofile((debug.getinfo(1, "S").source:match("^@(.*)/[^/]*$") or ".") .. "/fixtures.lua")

local uniform_psd = fixtures.uniform_psd  -- radii uniform in 0.8-1.2 mm

local function pack(seed)
  local m = talus.model{ seed = seed }
  local v = talus.genesis.vessel{ model = m, shape = "box", lo = {0, 0, 0}, hi = {0.014, 0.014, 0.014}, modulus = 1e8 }
  local r = talus.genesis.pack{ model = m, vessel = v, psd = uniform_psd, pressure = 1e5, emod = 1e8, tolerance = 0.03 }
  return m, v, r
end

test.case("grain scaling reaches the material pressure within the tolerance", function()
  local m, v, r = pack(3)
  test.is_true(r.converged, "converged")
  test.near(r.pressure, 1e5, 0.03, "pressure in the measurement region")
  test.near(talus.genesis.pressure(m, v), r.pressure, 1e-12, "reported pressure is the measured one")
  test.is_true(r.balls > 300, "a few hundred grains (" .. r.balls .. ")")
  test.is_true(r.coordination > 4, "a connected packing (coordination " .. r.coordination .. ")")
  -- the same seed gives the same sample, bit for bit
  local m2 = pack(3)
  local a, b = m:get("pos"), m2:get("pos")
  test.equal(#a, #b)
  local same = true
  for i = 1, #a do same = same and a[i] == b[i] end
  test.is_true(same, "same seed, same sample")
end)

test.case("genesis options are checked", function()
  local m = talus.model{}
  test.raises(function() talus.genesis.vessel{ model = m, shape = "sphere", radius = 1 } end, "unknown shape 'sphere'")
  test.raises(function() talus.genesis.vessel{ model = m, shape = "cylinder", radius = 1 } end, "missing option 'height'")
  local v = talus.genesis.vessel{ model = m, shape = "box", lo = {0, 0, 0}, hi = {1, 1, 1} }
  test.raises(function() talus.genesis.pack{ model = m, vessel = v, psd = uniform_psd, presure = 1 } end, "unknown option 'presure'")
end)

test.case("the Bentheimer builders check their options (sample takes those of pack and bond)", function()
  local core = { shape = "cylinder", radius = 0.01905, height = 0.0762 }
  test.raises(function() talus.bentheimer.sample{ model = talus.model{}, cf = 40, vessel = core, gap_ratoi = 0.3 } end,
              "unknown option 'gap_ratoi'; did you mean gap_ratio?")
  test.raises(function() talus.bentheimer.pack{ model = talus.model{}, cf = 40, vessel = core, slit = 0.1 } end,
              "bentheimer.pack: unknown option 'slit'")
  test.raises(function() talus.bentheimer.bond{ model = talus.model{}, cf = 40, vessel = {}, emod = 1 } end,
              "bentheimer.bond: unknown option 'emod'")
  test.raises(function() talus.bentheimer.bond{ model = talus.model{}, cf = 40 } end, "missing option 'vessel'")
end)

test.case("a packed Bentheimer core holds the grains expected_count predicts at the packed porosity", function()
  -- (measured: CF 3 259,915 against 257,986 expected, CF 6 32,340 against 32,248)
  local m = talus.model{ seed = 1 }
  local pack, v = talus.bentheimer.pack{ model = m, cf = 16,
    vessel = { shape = "cylinder", radius = 0.01905, height = 0.0762 } }
  local expected = talus.psd.bentheimer():coarsen(16):expected_count(v.volume, talus.psd.bentheimer_packed_porosity)
  print(string.format("      CF 16 core: %d grains packed, %.0f expected (%+.1f %%)", pack.balls, expected,
    100 * (pack.balls / expected - 1)))
  test.is_true(pack.converged, "the packing converged")
  test.near(pack.balls, expected, 0.05, "packed against expected")
end)

test.case("finalising bonds the grains within the installation gap, with the slit fraction, and records it", function()
  local m, v = pack(5)
  local f = talus.genesis.finalise{ model = m, vessel = v, gap_ratio = 0.05, slit = 0.25,
    bond = { model = "flatjoint", fj_emod = 1e8, fj_kratio = 2, fj_nal = 3, fj_ten = 1e6, fj_coh = 1e7, fj_fric = 0.5 },
    scatter = { { property = "fj_ten", uniform = 0.2 } } }
  test.is_true(f.contacts > 300, "contacts within the installation gap (" .. f.contacts .. ")")
  test.equal(f.bonded + f.slit + f.gapped, f.contacts)
  -- the slit fraction is a binomial draw: within 4 standard deviations
  local sd = math.sqrt(0.25 * 0.75 / f.contacts)
  test.is_true(math.abs(f.slit / f.contacts - 0.25) < 4 * sd, "slit fraction " .. f.slit / f.contacts)
  local bonded, tmin, tmax = 0, math.huge, 0
  for _, c in ipairs(m:contacts{ type = "ball-ball" }) do
    test.equal(c.model, "flatjoint")
    if c.fj_nbond == 3 then bonded = bonded + 1 end
    tmin, tmax = math.min(tmin, c.fj_ten), math.max(tmax, c.fj_ten)
  end
  test.equal(bonded, f.bonded, "bonded joints (none broke on release)")
  test.is_true(tmin >= 0.8e6 and tmax <= 1.2e6 and tmax - tmin > 0.2e6, "strengths scattered within +-20 %")
  test.equal(m.wall_count, 0, "vessel released")
  -- released and re-equilibrated: the stress left is tiny against the packing pressure
  local s = m:measure(v.region).stress
  test.is_true(math.abs(s[1][1] + s[2][2] + s[3][3]) / 3 < 1e-2 * 1e5, "near-zero stress after release")
  -- the recipe travels with the sample
  local path = test.out_dir("genesis") .. "/genesis_sample.h5"
  m:save(path)
  local r = talus.restore(path)
  test.equal(r:meta("genesis.bond_model"), "flatjoint")
  test.equal(tonumber(r:meta("genesis.slit_fraction")), 0.25)
  test.equal(tonumber(r:meta("genesis.bonds")), f.bonded)
  os.remove(path)
end)

test.case("a packing saved and restored finalises exactly as the original (genesis.vessel_in)", function()
  local m, v = pack(6)
  local path = test.out_dir("genesis") .. "/genesis_packed.h5"
  m:save(path)
  local copy = talus.restore(path)
  os.remove(path)
  local function finalise(model, vessel)
    return talus.genesis.finalise{ model = model, vessel = vessel, gap_ratio = 0.05, slit = 0.25,
      bond = { model = "flatjoint", fj_emod = 1e8, fj_kratio = 2, fj_nal = 3, fj_ten = 1e6, fj_coh = 1e7, fj_fric = 0.5 },
      scatter = { { property = "fj_ten", uniform = 0.2 } } }
  end
  local cv = talus.genesis.vessel_in(copy, v)
  test.equal(#cv.walls, #v.walls, "the restored vessel's walls")
  local a, b = finalise(m, v), finalise(copy, cv)
  test.is_true(a.bonded > 300, a.bonded .. " joints")
  test.equal(b.bonded, a.bonded)
  test.equal(b.slit, a.slit, "the same slit joints drawn")
  test.equal(b.equilibrium.steps, a.equilibrium.steps)
  test.equal(copy.wall_count, 0, "the restored vessel released")
  local pa, pb = m:get("pos"), copy:get("pos")
  local same = #pa == #pb
  for i = 1, #pa do same = same and pa[i] == pb[i] end
  test.is_true(same, "bit-identical grains after the release")
end)

test.case("contacts that form after finalising get new_contacts' model; the joints keep theirs", function()
  local m, v = pack(3)
  local f = talus.genesis.finalise{ model = m, vessel = v, gap_ratio = 0.05,
    bond = { model = "flatjoint", fj_emod = 1e8, fj_kratio = 2, fj_nal = 3, fj_ten = 1e6, fj_coh = 1e7, fj_fric = 0.1 },
    new_contacts = { model = "linear", emod = 1e8, kratio = 2.5, fric = 0.5 } }
  local joints = 0
  for _, c in ipairs(m:contacts{ type = "ball-ball", model = "flatjoint" }) do
    if c.fj_nbond == 3 then joints = joints + 1 end
  end
  test.equal(joints, f.bonded, "every joint is still a bonded flat joint")
  -- a new grain touching an existing one: its contact is linear with the given properties
  local g = m:balls("grains")()
  local x, r = g.pos, g.radius
  m:ball{ pos = { x.x, x.y, x.z + 1.99 * r }, radius = r, group = "grains" }
  m:update_forces()
  local fresh
  for _, c in ipairs(g:contacts()) do
    if c.model == "linear" then fresh = c end
  end
  test.is_true(fresh ~= nil, "the new contact is linear")
  test.equal(fresh.fric, 0.5)
  test.near(fresh.kn, math.pi * r ^ 2 * 1e8 / (2 * r), 1e-12, "kn from emod (pi r^2 E / (2 r))")
  test.equal(m:meta("genesis.new_contacts.model"), "linear")
  test.raises(function() talus.genesis.finalise{ model = m, gap = 0, bond = { model = "flatjoint" }, new_contacts = "linear" } end,
    "new_contacts must be a table")
end)

test.case("a zoned sample: fine grains in the zone, coarse outside, packed together without voids", function()
  local L, zt = 0.012, 0.004
  local m = talus.model{ seed = 11 }
  local v = talus.genesis.vessel{ model = m, shape = "box", lo = {0, 0, 0}, hi = {L, L, L}, modulus = 1e8 }
  local coarse = talus.psd.bins{ diameters = {1.6e-3, 2.4e-3}, fractions = {1} }
  local fine = coarse:coarsen(0.5)
  local r = talus.genesis.pack{ model = m, vessel = v, psd = coarse, pressure = 1e5, emod = 1e8, tolerance = 0.05,
    zone = { psd = fine, volume = L * L * zt, inside = function(p) return p[3] > L - zt end } }
  test.is_true(r.converged, "packed to the pressure")
  -- fine grains (radius < 0.6 mm, CF 0.5 of 0.8-1.2 mm) stay in or near their zone: during
  -- the frictionless rearrangement a few slip into the first layer of coarse pores
  local n_fine, stray = 0, 0
  for b in m:balls() do
    if b.radius < 0.7e-3 then
      n_fine = n_fine + 1
      if b.pos.z < L - zt - 2.4e-3 then stray = stray + 1 end  -- deeper than a coarse grain
    end
  end
  test.is_true(n_fine > 200, "fine grains (" .. n_fine .. ")")
  test.is_true(stray <= 0.05 * n_fine, "fine grains stay in their zone (" .. stray .. " of " .. n_fine .. " strayed)")
  -- no overlap beyond 6 % of the smaller radius anywhere, the boundary included
  local worst = 0
  for _, c in ipairs(m:contacts{ type = "ball-ball" }) do
    worst = math.max(worst, -c.gap / math.min(c.ball1.radius, c.ball2.radius))
  end
  test.is_true(worst < 0.06, "largest overlap " .. worst .. " of the radius")
  -- no void along the boundary: porosity there no larger than in the coarse bulk
  local at = m:measure{ sphere = { center = {L / 2, L / 2, L - zt}, radius = 0.2 * L } }.porosity
  local bulk = m:measure{ sphere = { center = {L / 2, L / 2, 0.3 * L}, radius = 0.2 * L } }.porosity
  test.is_true(at <= bulk + 0.02, string.format("porosity at the boundary %.3f, in the bulk %.3f", at, bulk))
end)
