-- talus.psd: constructors, interpolation in log d, coarsening, fines, sampling by volume
-- (Kolmogorov-Smirnov against the curve), expected counts and the Bentheimer default
-- against the thesis's counts (Table 4-5).
local talus = require "talus"
local test = require "talus.test"
local P = talus.psd

-- The thesis's core: 1.5 in x 3 in.
local CORE_VOLUME = math.pi * 0.01905 ^ 2 * 0.0762

local function uniform_of(seed)
  local m = talus.model{ seed = seed }
  return function() return m:random() end
end

local function sphere_volume(r) return 4 / 3 * math.pi * r ^ 3 end

-- Kolmogorov-Smirnov statistic of weighted samples against a CDF F (with F(x-) for
-- steps): D = sup |F_n - F| over the sample points, where F_n is the weighted empirical
-- CDF. Returns D and the effective sample size (sum w)^2 / sum w^2 (n for equal weights).
local function ks(xs, ws, F, F_below)
  local idx = {}
  for i = 1, #xs do idx[i] = i end
  table.sort(idx, function(a, b) return xs[a] < xs[b] end)
  local total, total2 = 0, 0
  for i = 1, #ws do total = total + ws[i]; total2 = total2 + ws[i] ^ 2 end
  local D, cum, k = 0, 0, 1
  while k <= #idx do
    local x = xs[idx[k]]
    local before = cum / total
    while k <= #idx and xs[idx[k]] == x do cum = cum + ws[idx[k]]; k = k + 1 end
    local after = cum / total
    D = math.max(D, math.abs(after - F(x)), math.abs(before - F_below(x)))
  end
  return D, total * total / total2
end

local KS_5 = 1.36  -- the 5 % critical value of sqrt(n) D (large n)

-- Volume-weighted and number KS tests of a sample_volume draw of about n grains.
local function ks_tests(psd, n, seed)
  local V = n * psd:mean_volume()
  local radii, total = psd:sample_volume(V, uniform_of(seed))
  local d, v, ones = {}, {}, {}
  for i, r in ipairs(radii) do d[i] = 2 * r; v[i] = sphere_volume(r); ones[i] = 1 end
  local below = function(weight) return function(x) return psd:passing(x * (1 - 1e-12), weight) end end
  local Dv, nv = ks(d, v, function(x) return psd:passing(x) end, below("volume"))
  local Dn, nn = ks(d, ones, function(x) return psd:passing(x, "number") end, below("number"))
  return { radii = radii, total = total, Dv = Dv, nv = nv, Dn = Dn, nn = nn }
end

test.case("curve and bins interpolate linearly in log d; quantile inverts passing", function()
  local c = P.curve{ diameters = { 1e-4, 2e-4, 4e-4 }, passing = { 0, 50, 100 } }
  test.near(c:passing(math.sqrt(2) * 1e-4), 0.25, 1e-12, "half way in log d between 0 % and 50 %")
  test.near(c:passing(2e-4), 0.5, 1e-15)
  test.equal(c:passing(0.99e-4), 0, "below the finest point")
  test.equal(c:passing(5e-4), 1, "above the coarsest point")
  test.near(c:d50(), 2e-4, 1e-12, "d50")
  test.near(c:quantile(0.75), math.sqrt(8) * 1e-4, 1e-12, "quantile(0.75)")
  for _, p in ipairs({ 0.01, 0.1, 0.33, 0.5, 0.9, 0.999 }) do
    test.near(c:passing(c:quantile(p)), p, 1e-12, "passing(quantile(" .. p .. "))")
  end
  -- the same curve as two bins with fractions 1 : 1 (normalised)
  local b = P.bins{ diameters = { 1e-4, 2e-4, 4e-4 }, fractions = { 3, 3 } }
  for _, x in ipairs({ 1.2e-4, 2e-4, 3.1e-4 }) do test.near(b:passing(x), c:passing(x), 1e-12, "bins = curve") end
  local b2 = P.bins{ diameters = { 1e-4, 2e-4, 4e-4 }, fractions = { 0.1, 0.3 } }
  test.near(b2:passing(2e-4), 0.25, 1e-12, "bin fractions normalised")
  -- a curve that does not start at 0 % or end at 100 % is taken between its end points
  local c2 = P.curve{ diameters = { 1e-4, 2e-4, 4e-4 }, passing = { 10, 50, 90 } }
  test.near(c2:passing(2e-4), 0.5, 1e-12, "rescaled between the end points")
  -- volume-weighted mean diameter of a single bin uniform in log d: (b - a) / ln(b / a)
  local one = P.bins{ diameters = { 1e-4, 4e-4 }, fractions = { 1 } }
  test.near(one:mean_diameter("volume"), 3e-4 / math.log(4), 1e-12, "volume mean of one bin")
  -- number distribution: density proportional to d^-3 in log d, so the number CDF at d is
  -- (a^-3 - d^-3) / (a^-3 - b^-3)
  local a, bb = 1e-4, 4e-4
  test.near(one:passing(2e-4, "number"), (a ^ -3 - (2e-4) ^ -3) / (a ^ -3 - bb ^ -3), 1e-12, "number CDF")
  -- mean grain volume: pi/6 / integral of d^-3 dP
  local n3 = (a ^ -3 - bb ^ -3) / (3 * math.log(4))
  test.near(one:mean_volume(), math.pi / 6 / n3, 1e-12, "mean grain volume")
  test.is_true(c:describe():find("d50 200.0 um", 1, true), "describe: " .. c:describe())
end)

test.case("sample_volume follows the curve by volume: Kolmogorov-Smirnov at 5 %", function()
  local raw = P.bentheimer{ replace_fines = false }
  local r = ks_tests(raw, 20000, 11)
  print(string.format("      bentheimer (raw): %d grains, volume KS D = %.5f (n_eff %.0f, 5 %% critical %.5f), "
    .. "number KS D = %.5f (n %d, critical %.5f)", #r.radii, r.Dv, r.nv, KS_5 / math.sqrt(r.nv), r.Dn, r.nn,
    KS_5 / math.sqrt(r.nn)))
  test.is_true(#r.radii > 15000, "about 20000 grains drawn")
  test.is_true(r.Dv < KS_5 / math.sqrt(r.nv), string.format("volume-weighted KS D = %.5f < %.5f", r.Dv, KS_5 / math.sqrt(r.nv)))
  test.is_true(r.Dn < KS_5 / math.sqrt(r.nn), string.format("number KS D = %.5f < %.5f", r.Dn, KS_5 / math.sqrt(r.nn)))
  -- with a step: the thesis's curve, 8 % of the volume in 0.2 mm grains
  local b = P.bentheimer():coarsen(3)
  local s = ks_tests(b, 20000, 12)
  print(string.format("      bentheimer CF 3: %d grains, volume KS D = %.5f (critical %.5f), number KS D = %.5f (critical %.5f)",
    #s.radii, s.Dv, KS_5 / math.sqrt(s.nv), s.Dn, KS_5 / math.sqrt(s.nn)))
  test.is_true(s.Dv < KS_5 / math.sqrt(s.nv), string.format("volume-weighted KS D = %.5f < %.5f", s.Dv, KS_5 / math.sqrt(s.nv)))
  test.is_true(s.Dn < KS_5 / math.sqrt(s.nn), string.format("number KS D = %.5f < %.5f", s.Dn, KS_5 / math.sqrt(s.nn)))
  -- the test has teeth: the same grains against the uncoarsened curve, and grains drawn
  -- with the volume fractions taken as number fractions (d = quantile(u)), both fail
  local d, w = {}, {}
  for i, x in ipairs(s.radii) do d[i] = 2 * x; w[i] = sphere_volume(x) end
  local cf1 = P.bentheimer()
  local wrong = ks(d, w, function(x) return cf1:passing(x) end, function(x) return cf1:passing(x * (1 - 1e-12)) end)
  test.is_true(wrong > 0.5, "KS sees the wrong curve (D = " .. wrong .. ")")
  local u = uniform_of(13)
  local dq, wq = {}, {}
  for i = 1, 20000 do dq[i] = b:quantile(u()); wq[i] = dq[i] ^ 3 end
  local Dq, nq = ks(dq, wq, function(x) return b:passing(x) end, function(x) return b:passing(x * (1 - 1e-12)) end)
  print(string.format("      number fractions taken for volume fractions: volume KS D = %.4f (critical %.5f)", Dq, KS_5 / math.sqrt(nq)))
  test.is_true(Dq > 3 * KS_5 / math.sqrt(nq), "KS sees a draw by number from the volume curve (D = " .. Dq .. ")")
  -- the total volume reaches the target, overshooting by less than one grain
  local V = 20000 * b:mean_volume()
  local dmax = select(2, b:range())
  test.is_true(s.total >= V and s.total < V + sphere_volume(dmax / 2), "total volume reaches the target")
end)

test.case("coarsen(cf) scales sizes by cf and counts by cf^-3", function()
  local b = P.bentheimer()
  for _, cf in ipairs({ 1.4, 2, 3, 6, 0.5 }) do
    local c = b:coarsen(cf)
    test.near(c:mean_diameter("number"), cf * b:mean_diameter("number"), 1e-12, "number-weighted mean, CF " .. cf)
    test.near(c:mean_diameter("volume"), cf * b:mean_diameter("volume"), 1e-12, "volume-weighted mean, CF " .. cf)
    test.near(c:mean_diameter(), cf * b:mean_diameter(), 1e-12, "mean diameter (number by default)")
    test.near(c:d50(), cf * b:d50(), 1e-12, "d50, CF " .. cf)
    test.near(c:mean_volume(), cf ^ 3 * b:mean_volume(), 1e-12, "mean grain volume, CF " .. cf)
    test.near(c:expected_count(CORE_VOLUME, 0.22), cf ^ -3 * b:expected_count(CORE_VOLUME, 0.22), 1e-12,
      "expected count, CF " .. cf)
    test.near(c:passing(cf * 0.3e-3), b:passing(0.3e-3), 1e-12, "same shape, CF " .. cf)
  end
end)

test.case("expected_count is within 10 % of the number sample_volume draws", function()
  local V = CORE_VOLUME
  for _, case in ipairs({ { P.bentheimer():coarsen(6), 0.22, 21 }, { P.bentheimer():coarsen(4), 0.35, 22 },
                          { P.bentheimer{ replace_fines = false }:coarsen(8), 0.22, 23 } }) do
    local psd, n, seed = case[1], case[2], case[3]
    local expected = psd:expected_count(V, n)
    local radii = psd:sample_volume((1 - n) * V, uniform_of(seed))
    print(string.format("      expected %.0f, drawn %d (%+.2f %%)", expected, #radii, 100 * (#radii / expected - 1)))
    test.near(#radii, expected, 0.10, "drawn against expected")
  end
end)

test.case("replace_fines(0.08, 0.2 mm) puts 8 % of the volume at 0.2 mm and nothing below", function()
  local raw = P.bentheimer{ replace_fines = false }
  local b = raw:replace_fines(0.08, 0.2e-3)
  local eps = 1e-9
  test.equal(b:passing(0.2e-3 - eps), 0, "nothing finer than 0.2 mm")
  test.near(b:passing(0.2e-3), 0.08, 1e-12, "8 % at 0.2 mm")
  test.near(b:passing(0.2e-3) - b:passing(0.2e-3 - eps), 0.08, 1e-12, "a step of 0.08 at 0.2 mm")
  test.equal((b:range()), 0.2e-3, "the finest grain is 0.2 mm")
  -- above the replaced 8 % the curve is unchanged
  for _, x in ipairs({ 0.25e-3, 0.3e-3, 0.45e-3 }) do test.near(b:passing(x), raw:passing(x), 1e-12, "unchanged at " .. x) end
  -- by sampling: the volume in 0.2 mm grains is 8 % (about 1.3 % standard error here)
  local radii = b:sample_volume(4000 * b:mean_volume(), uniform_of(5))
  local at, total = 0, 0
  for _, r in ipairs(radii) do
    local v = sphere_volume(r)
    total = total + v
    if r == 0.1e-3 then at = at + v end
  end
  test.near(at / total, 0.08, 0.1, "sampled volume fraction at 0.2 mm")
  -- drop_fines: the finest 5 % removed, the rest renormalised
  local q = raw:quantile(0.05)
  local dropped = raw:drop_fines(0.05)
  test.near((dropped:range()), q, 1e-12, "starts at the old 5 % quantile")
  for _, x in ipairs({ 0.22e-3, 0.3e-3, 0.4e-3 }) do
    test.near(dropped:passing(x), (raw:passing(x) - 0.05) / 0.95, 1e-12, "renormalised at " .. x)
  end
  -- replacing by grains coarser than some that remain mixes them in
  local c = P.curve{ diameters = { 1e-4, 1e-3 }, passing = { 0, 100 } }
  local mixed = c:replace_fines(0.5, 5e-4)
  test.near(mixed:passing(4.99e-4), 0.5 * (math.log(4.99) - math.log(10 ^ 0.5)) / math.log(10 ^ 0.5), 1e-9, "below the step")
  test.near(mixed:passing(5e-4), 0.5 + 0.5 * (math.log(5) - math.log(10 ^ 0.5)) / math.log(10 ^ 0.5), 1e-12, "at the step")
end)

test.case("from_csv reads what write_csv writes, and a hand-written file", function()
  local b = P.bentheimer()
  local path = os.tmpname()
  b:write_csv(path)
  local back = P.from_csv(path)
  local d1, p1 = b:points()
  local d2, p2 = back:points()
  test.equal(#d2, #d1, "same number of points")
  for i = 1, #d1 do
    test.equal(d2[i], d1[i], "diameter " .. i)
    test.near(p2[i], p1[i], 1e-13, "passing " .. i)
  end
  -- (the file holds percentages: x 100 and / 100 again may round the last bit)
  test.near(back:expected_count(CORE_VOLUME, 0.22), b:expected_count(CORE_VOLUME, 0.22), 1e-13, "same count")
  local f = assert(io.open(path, "w"))
  f:write("size (m); passing (%)\n\n# a comment\n1e-4; 0\n2e-4;\t50\n 4e-4 ; 100 \n")
  f:close()
  local c = P.from_csv(path)
  test.near(c:passing(math.sqrt(2) * 1e-4), 0.25, 1e-12, "semicolons, blanks, a header and a comment")
  f = assert(io.open(path, "w"))
  f:write("diameter_m,passing_percent\n1e-4,0\n2e-4,50\n4e-4,120\n")
  f:close()
  test.raises(function() P.from_csv(path) end, path .. ":4: passing (line 4) = 120 is outside 0..100")
  f = assert(io.open(path, "w"))
  f:write("diameter_m,passing_percent\n1e-4,0\n2e-4,fifty\n")
  f:close()
  test.raises(function() P.from_csv(path) end, path .. ":3: expected two numbers")
  f = assert(io.open(path, "w"))
  f:write("diameter_m,passing_percent\n2e-4,0\n1e-4,50\n")
  f:close()
  test.raises(function() P.from_csv(path) end, path .. ":3: diameters must be ascending")
  os.remove(path)
  test.raises(function() P.from_csv(path) end, "talus.psd.from_csv: cannot open '" .. path .. "'")
end)

test.case("bad input is an error naming the argument", function()
  test.raises(function() P.curve{ diameters = { 2e-4, 1e-4 }, passing = { 0, 100 } } end,
    "talus.psd.curve: diameters must be ascending, but diameters[2] = 0.0001 is below diameters[1] = 0.0002")
  test.raises(function() P.curve{ diameters = { 1e-4, 2e-4, 3e-4 }, passing = { 0, 50, 120 } } end,
    "talus.psd.curve: passing[3] = 120 is outside 0..100")
  test.raises(function() P.curve{ diameters = { 1e-4, 2e-4 }, passing = { 60, 40 } } end,
    "passing must be non-decreasing")
  test.raises(function() P.curve{ diameters = { 1e-4, 2e-4 }, passing = { 0 } } end,
    "'passing' has 1 values but 'diameters' has 2")
  test.raises(function() P.curve{ diameters = { -1e-4, 2e-4 }, passing = { 0, 100 } } end, "diameters[1] must be positive")
  test.raises(function() P.curve{ diameter = { 1e-4, 2e-4 }, passing = { 0, 100 } } end, "unknown option 'diameter'")
  test.raises(function() P.curve{ passing = { 0, 100 } } end, "'diameters' must be a list of numbers")
  test.raises(function() P.bins{ diameters = { 1e-4, 2e-4 }, fractions = { 1, 2 } } end, "n bins need n + 1 edges")
  test.raises(function() P.bins{ diameters = { 1e-4, 2e-4 }, fractions = { -1 } } end, "fractions[1] must be a non-negative number")
  local b = P.bentheimer()
  test.raises(function() b:coarsen(-2) end, "psd:coarsen: the coarsening factor cf must be a positive number, got -2")
  test.raises(function() b:coarsen(0) end, "cf must be a positive number")
  test.raises(function() b:replace_fines(8, 0.2e-3) end, "psd:replace_fines: fraction must be a number in [0, 1)")
  test.raises(function() b:replace_fines(0.08, -1) end, "psd:replace_fines: diameter must be a positive number")
  test.raises(function() b:drop_fines(1) end, "psd:drop_fines: fraction must be a number in [0, 1)")
  test.raises(function() b:quantile(50) end, "psd:quantile: p must be a fraction in [0, 1]")
  test.raises(function() b:passing(0.3e-3, "mass") end, "weight must be \"volume\" or \"number\"")
  test.raises(function() b:expected_count(CORE_VOLUME, 22) end, "psd:expected_count: porosity must be a number in [0, 1)")
  test.raises(function() b:expected_count(-1, 0.2) end, "psd:expected_count: vessel_volume must be a positive number")
  test.raises(function() b:sample_volume(1e-6, 42) end, "psd:sample_volume: uniform must be a function")
  test.raises(function() b:sample_volume(1e-6, function() return 1 end) end, "uniform() must return numbers in [0, 1)")
  test.raises(function() b:sample_volume(1, math.random) end, "over max_count")
  test.raises(function() P.from_csv("/nonexistent/psd.csv") end, "cannot open '/nonexistent/psd.csv'")
  test.raises(function() P.lognormal{ median = 3e-4, sigma = 0.3, d_min = 5e-4, d_max = 1e-4 } end, "needs d_min < d_max")
end)

test.case("the same uniform generator seed gives the same sample", function()
  local b = P.bentheimer():coarsen(3)
  local V = 3000 * b:mean_volume()
  local r1 = b:sample_volume(V, uniform_of(42))
  local r2 = b:sample_volume(V, uniform_of(42))
  local r3 = b:sample_volume(V, uniform_of(43))
  test.equal(#r2, #r1, "same count")
  local same = true
  for i = 1, #r1 do same = same and r1[i] == r2[i] end
  test.is_true(same, "same radii, bit for bit")
  local differ = #r3 ~= #r1
  for i = 1, math.min(#r1, #r3) do differ = differ or r1[i] ~= r3[i] end
  test.is_true(differ, "another seed, another sample")
  local s1, s2 = b:sample(100, uniform_of(9)), b:sample(100, uniform_of(9))
  test.equal(#s1, 100)
  for i = 1, 100 do test.equal(s1[i], s2[i], "sample(n) radius " .. i) end
end)

test.case("bentheimer(): the thesis's packed cores, about 258,000 grains at CF 3 and 33,000 at CF 6 (Table 4-5)", function()
  local b = P.bentheimer()
  local n = P.bentheimer_packed_porosity
  test.equal(n, 0.38, "porosity of a packed sample, for the counts")
  local n1 = b:expected_count(CORE_VOLUME, n)
  local n3 = b:coarsen(3):expected_count(CORE_VOLUME, n)
  local n6 = b:coarsen(6):expected_count(CORE_VOLUME, n)
  print(string.format("      expected count at porosity %.2f: CF 3 %.0f (%+.1f %% of the thesis's 258,000), CF 6 %.0f "
    .. "(%+.1f %% of 33,000), CF 1 %.0f (%+.1f %% of its 5.6e6)", n, n3, 100 * (n3 / 258000 - 1), n6,
    100 * (n6 / 33000 - 1), n1, 100 * (n1 / 5.6e6 - 1)))
  test.near(n3, 258000, 0.02, "CF 3 count against the thesis's 258,000")
  test.near(n6, 33000, 0.05, "CF 6 count against the thesis's 33,000")
  -- Table 4-5's CF 1 row is 5.6 million; its other rows times CF^3 give 6.9-7.1 million
  for cf, count in pairs({ [1.4] = 2.5e6, [2] = 863000, [4] = 110000, [5] = 57000 }) do
    local nc = b:coarsen(cf):expected_count(CORE_VOLUME, n)
    test.near(nc, count, 0.06, "CF " .. cf .. " count against Table 4-5's " .. count)
  end
  -- what the curve was built to honour
  local raw = P.bentheimer{ replace_fines = false }
  local lo, hi = raw:range()
  test.near(lo, 18e-6, 1e-12, "finest grain 18 um")
  test.near(hi, 500e-6, 1e-12, "coarsest grain 500 um")
  test.is_true(raw:quantile(0.08) >= 0.2e-3, "the finest 8 % are the grains below 0.2 mm")
  test.near(raw:quantile(0.08), 0.2e-3, 0.01, "and no more")
  test.equal((b:range()), 0.2e-3, "the finest grain after the replacement is the thesis's D_min, 0.2 mm")
  test.is_true(b:d50() > 0.2e-3 and b:d50() < 0.3e-3, "typical grain under about 0.3 mm")
  test.near(b:passing(0.2e-3), 0.08, 1e-12, "8 % at 0.2 mm")
end)
