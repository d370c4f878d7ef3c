-- talus.psd: particle-size distributions for material genesis (pure Lua).
--
-- A PSD is a cumulative curve of volume (= mass, for grains of one density) passing
-- against diameter: points (d_1, P_1) ... (d_m, P_m), diameters in metres, ascending,
-- P from 0 to 1 inside (the constructors take percent, 0..100). Between two points the
-- curve is linear in log(d): the volume is spread uniformly in log(d) over the piece.
-- Two points with the same diameter make a step: that volume is in grains of exactly
-- that diameter (what replace_fines makes). Every method returns a new PSD; a PSD is
-- never changed.
--
-- Numbers of grains follow from the volume curve: a piece of volume fraction dP holds
-- dP / (pi d^3 / 6) grains per unit solid volume, so the number density is the volume
-- density divided by d^3. sample_volume draws grains from that number distribution, so
-- the VOLUME of the grains drawn follows the curve (as PFC's ball distribute does).
--
-- The built-in Bentheimer curve (psd.bentheimer) is documented where it is defined,
-- below, and in docs/genesis.md.
local psd = {}

local PSD = {}
PSD.__index = PSD
PSD.__name = "talus.psd"

local options = require "talus.options"

local log, exp, huge = math.log, math.exp, math.huge

local function is_finite(x) return type(x) == "number" and x == x and x > -huge and x < huge end

local function fmt(x) return string.format("%.6g", x) end

local function um(d) return string.format("%.1f um", d * 1e6) end

local function is_psd(x) return getmetatable(x) == PSD end

-- ---------------------------------------------------------------- construction
-- Makes a PSD from diameters d[1..m] (non-decreasing) and fractions p[1..m]
-- (non-decreasing, p[1] = 0, p[m] = 1). No checks: callers have validated. Leading points
-- below which there is no volume, trailing ones above which there is none, and repeated
-- points are dropped, so the curve runs from its finest to its coarsest grain.
local function make(d, p)
  local first, last = 1, #d
  while first < last - 1 and p[first + 1] <= 0 do first = first + 1 end
  while last > first + 1 and p[last - 1] >= 1 do last = last - 1 end
  local D, P = {}, {}
  for i = first, last do
    if #D == 0 or d[i] ~= D[#D] or p[i] ~= P[#P] then D[#D + 1], P[#P + 1] = d[i], p[i] end
  end
  if #D == 1 then D[2], P[2] = D[1], 1 end
  P[1], P[#P] = 0, 1
  return setmetatable({ _d = D, _p = P }, PSD)
end

-- Validates a diameters / passing pair. dlabel(i) and plabel(i) name entry i in messages.
-- Returns nil, or the index of the bad entry (0 for the whole list) and a message.
local function validate(diameters, passing, dlabel, plabel, scale)
  local n = #diameters
  for i = 1, n do
    local d, q = diameters[i], passing[i]
    if not is_finite(d) then return i, string.format("%s must be a finite number, got %s", dlabel(i), tostring(d)) end
    if d <= 0 then return i, string.format("%s must be positive (metres), got %s", dlabel(i), fmt(d)) end
    if i > 1 and d < diameters[i - 1] then
      return i, string.format("diameters must be ascending, but %s = %s is below %s = %s", dlabel(i), fmt(d), dlabel(i - 1), fmt(diameters[i - 1]))
    end
    if not is_finite(q) then return i, string.format("%s must be a finite number, got %s", plabel(i), tostring(q)) end
    if q < 0 or q > scale then
      return i, string.format("%s = %s is outside 0..%s (percent passing)", plabel(i), fmt(q), fmt(scale))
    end
    if i > 1 and q < passing[i - 1] then
      return i, string.format("passing must be non-decreasing (cumulative), but %s = %s is below %s = %s", plabel(i), fmt(q), plabel(i - 1), fmt(passing[i - 1]))
    end
  end
  if not (passing[n] > passing[1]) then
    return 0, string.format("passing must rise somewhere: it is %s everywhere", fmt(passing[1]))
  end
end

local function indexed(name) return function(i) return string.format("%s[%d]", name, i) end end

local function check_list(where, opts, name)
  local v = opts[name]
  if type(v) ~= "table" then error(string.format("%s: '%s' must be a list of numbers, got %s", where, name, type(v)), 3) end
  return v
end

-- From validated percent values: rescale so the first point is 0 and the last 1 (the
-- volume finer than the first point or coarser than the last has no size in the curve).
local function from_percent(diameters, passing)
  local d, p = {}, {}
  local lo, hi = passing[1], passing[#passing]
  for i = 1, #diameters do
    d[i] = diameters[i]
    p[i] = (passing[i] - lo) / (hi - lo)
  end
  p[1], p[#p] = 0, 1
  return make(d, p)
end

-- talus.psd.curve{diameters = {...}, passing = {...}}: a measured cumulative curve.
function psd.curve(opts)
  local where = "talus.psd.curve"
  options.check(opts, where, { "diameters", "passing" })
  local d, p = check_list(where, opts, "diameters"), check_list(where, opts, "passing")
  if #d < 2 then error(string.format("%s: 'diameters' needs at least two points, got %d", where, #d), 2) end
  if #p ~= #d then
    error(string.format("%s: 'passing' has %d values but 'diameters' has %d (one per diameter)", where, #p, #d), 2)
  end
  local _, msg = validate(d, p, indexed("diameters"), indexed("passing"), 100)
  if msg then error(where .. ": " .. msg, 2) end
  return from_percent(d, p)
end

-- talus.psd.bins{diameters = {d0, ..., dn}, fractions = {f1, ..., fn}}: bin i holds the
-- volume fraction f_i between d_{i-1} and d_i (spread uniformly in log d); normalised.
function psd.bins(opts)
  local where = "talus.psd.bins"
  options.check(opts, where, { "diameters", "fractions" })
  local d, f = check_list(where, opts, "diameters"), check_list(where, opts, "fractions")
  if #f < 1 or #d ~= #f + 1 then
    error(string.format("%s: n bins need n + 1 edges in 'diameters': it has %d values and 'fractions' %d", where, #d, #f), 2)
  end
  local cum, total = { 0 }, 0
  for i = 1, #f do
    if not is_finite(f[i]) or f[i] < 0 then
      error(string.format("%s: fractions[%d] must be a non-negative number, got %s", where, i, tostring(f[i])), 2)
    end
    total = total + f[i]
    cum[i + 1] = total
  end
  if not (total > 0) then error(where .. ": 'fractions' are all zero", 2) end
  local _, msg = validate(d, cum, indexed("diameters"), indexed("cumulative fractions"), huge)
  if msg then error(where .. ": " .. msg, 2) end
  local p = {}
  for k = 1, #cum do p[k] = cum[k] / total end
  return make(d, p)
end

-- talus.psd.from_csv(path): a curve from a CSV file of diameter_m, passing_percent
-- (comma, semicolon, tab or space separated; one header line, blank lines and lines
-- starting with # allowed).
function psd.from_csv(path)
  local where = "talus.psd.from_csv"
  if type(path) ~= "string" then error(where .. ": expected a file path, got " .. type(path), 2) end
  local f, err = io.open(path, "r")
  if not f then error(where .. ": cannot open '" .. path .. "': " .. tostring(err), 2) end
  local diameters, passing, lines = {}, {}, {}
  local n, started = 0, false
  for line in f:lines() do
    n = n + 1
    local text = line:gsub("\r$", ""):match("^%s*(.-)%s*$")
    if text ~= "" and text:sub(1, 1) ~= "#" then
      local fields = {}
      for field in text:gmatch("[^,;%s]+") do fields[#fields + 1] = field end
      local x, y = tonumber(fields[1]), tonumber(fields[2])
      if x and y and #fields == 2 then
        diameters[#diameters + 1], passing[#passing + 1], lines[#lines + 1] = x, y, n
      elseif started or tonumber(fields[1]) then
        f:close()
        error(string.format("%s: %s:%d: expected two numbers 'diameter_m, passing_percent', got '%s'", where, path, n, text), 2)
      end
      started = true  -- only the first line may be a header
    end
  end
  f:close()
  if #diameters < 2 then
    error(string.format("%s: %s: needs at least two data lines 'diameter_m, passing_percent', found %d", where, path, #diameters), 2)
  end
  local function label(col) return function(i) return string.format("%s (line %d)", col, lines[i]) end end
  local i, msg = validate(diameters, passing, label("diameter"), label("passing"), 100)
  if msg then
    local at = i > 0 and string.format("%s:%d", path, lines[i]) or path
    error(string.format("%s: %s: %s", where, at, msg), 2)
  end
  return from_percent(diameters, passing)
end

-- The standard normal CDF from erfc (Numerical Recipes' erfcc: relative error < 1.2e-7,
-- plenty for a curve that stands for a measured one).
local function erfc(x)
  local z = math.abs(x)
  local t = 1 / (1 + 0.5 * z)
  local r = t * exp(-z * z - 1.26551223 + t * (1.00002368 + t * (0.37409196 + t * (0.09678418 +
    t * (-0.18628806 + t * (0.27886807 + t * (-1.13520398 + t * (1.48851587 +
    t * (-0.82215223 + t * 0.17087277)))))))))
  return x >= 0 and r or 2 - r
end
local function normal_cdf(x) return 0.5 * erfc(-x / math.sqrt(2)) end

-- talus.psd.lognormal{median, sigma, d_min, d_max [, points = 64]}: volume log-normal in
-- diameter (ln d normal with mean ln(median) and standard deviation sigma), truncated to
-- [d_min, d_max] and renormalised, tabulated at `points` diameters spaced evenly in log d.
function psd.lognormal(opts)
  options.check(opts, "talus.psd.lognormal", { "median", "sigma", "d_min", "d_max", "points" })
  for _, k in ipairs({ "median", "sigma", "d_min", "d_max" }) do
    local v = opts[k]
    if not is_finite(v) or v <= 0 then
      error(string.format("talus.psd.lognormal: '%s' must be a positive number, got %s", k, tostring(v)), 2)
    end
  end
  if not (opts.d_max > opts.d_min) then
    error(string.format("talus.psd.lognormal: needs d_min < d_max, got %s and %s", fmt(opts.d_min), fmt(opts.d_max)), 2)
  end
  local k = opts.points or 64
  if not (is_finite(k) and k == math.floor(k) and k >= 2) then
    error("talus.psd.lognormal: 'points' must be a whole number >= 2, got " .. tostring(opts.points), 2)
  end
  local lm, s = log(opts.median), opts.sigma
  local la, lb = log(opts.d_min), log(opts.d_max)
  local Fa, Fb = normal_cdf((la - lm) / s), normal_cdf((lb - lm) / s)
  if not (Fb - Fa > 1e-12) then
    error("talus.psd.lognormal: [d_min, d_max] holds no volume of this log-normal (median far outside it)", 2)
  end
  local d, p = {}, {}
  k = math.tointeger(k)
  for i = 0, k - 1 do
    local u = la + (lb - la) * i / (k - 1)
    d[i + 1] = i == 0 and opts.d_min or (i == k - 1 and opts.d_max or exp(u))
    p[i + 1] = (normal_cdf((u - lm) / s) - Fa) / (Fb - Fa)
  end
  -- erfc's approximation is monotone to its accuracy only: make sure the curve is.
  for i = 2, k do if p[i] < p[i - 1] then p[i] = p[i - 1] end end
  p[1], p[k] = 0, 1
  return make(d, p)
end

-- ---------------------------------------------------------------- the Bentheimer default
-- The thesis (Joodi 2018, Ch. 4.2 and 4.3.3) gives for Bentheimer sandstone (Gildehaus):
--   grain size 18 to 500 um; typical grain about 0.3 mm (Al-Yaseri et al. 2014, from the
--   same batch, porosity 21-23 %); the finest 8 % of the measured curve (Figure 4-3, not in
--   the text) were replaced by grains of 0.2 mm; Table 4-5 lists the grains of the packed
--   1.5 in x 3 in core at each CF (258,000 at CF 3, 33,000 at CF 6; 5.6 million at CF 1,
--   a sample never built, and inconsistent with the other rows, which times CF^3 all give
--   6.9-7.1 million).
-- The curve, since Figure 4-3's points are not available:
--   * volume log-normal in diameter: ln d normal with median 0.252 mm and sigma 0.16,
--     truncated to [18 um, 500 um] and renormalised, tabulated at 64 diameters evenly
--     spaced in log d (talus.psd.lognormal);
--   * the two parameters were chosen together so that (a) the 8 % volume quantile of the
--     curve is 0.2 mm (200.8 um): "replace the finest 8 % by 0.2 mm grains" then lifts
--     exactly the grains finer than 0.2 mm to 0.2 mm, so the finest grain is 0.2 mm, the
--     D_min of the thesis's installation gap; and (b) the core packed by genesis.pack
--     (cloud porosity 0.35, floaters removed) has the grains of Table 4-5's coarser rows:
--     with median 0.252 mm the packed CF 6 core has 32,340 grains (33,000 in the thesis)
--     and the CF 3 core 259,915 (258,000);
--   * what it reproduces besides: d50 = 0.252 mm (the "typical grain of about 0.3 mm" is
--     the looser figure), d10 = 0.205 mm, d90 = 0.310 mm: a well-sorted sand.
-- psd.bentheimer() returns the curve after the replacement (what the thesis generated);
-- psd.bentheimer{replace_fines = false} the log-normal before it. expected_count at
-- psd.bentheimer_packed_porosity predicts the grains of a packed sample.
psd.bentheimer_packed_porosity = 0.38

function psd.bentheimer(opts)
  opts = opts or {}
  options.check(opts, "talus.psd.bentheimer", { "replace_fines" })
  local curve = psd.lognormal{ median = 0.252e-3, sigma = 0.16, d_min = 18e-6, d_max = 500e-6, points = 64 }
  if opts.replace_fines == false then return curve end
  return curve:replace_fines(0.08, 0.2e-3)
end

-- ---------------------------------------------------------------- pieces and mixtures
-- The pieces of a PSD: {a = d_lo, b = d_hi, w = volume fraction}; a == b for a step.
local function pieces(self)
  local out, D, P = {}, self._d, self._p
  for i = 1, #D - 1 do
    local w = P[i + 1] - P[i]
    if w > 0 then out[#out + 1] = { a = D[i], b = D[i + 1], w = w } end
  end
  return out
end

-- Fraction of a piece's volume at diameters <= x (uniform in log d; a step is all at a).
local function piece_below(pc, x)
  if x < pc.a then return 0 end
  if x >= pc.b then return 1 end
  return (log(x) - log(pc.a)) / (log(pc.b) - log(pc.a))
end
-- ... and strictly below x.
local function piece_strictly_below(pc, x)
  if x <= pc.a then return 0 end
  if x > pc.b then return 1 end
  if pc.a == pc.b then return 0 end
  return (log(x) - log(pc.a)) / (log(pc.b) - log(pc.a))
end

-- A PSD from weighted pieces that may overlap (their volume densities add up, which
-- stays uniform in log d between consecutive piece ends, so the result is exact).
local function mixture(list)
  local xs, total = {}, 0
  for _, pc in ipairs(list) do
    if pc.w > 0 then xs[#xs + 1] = pc.a; xs[#xs + 1] = pc.b; total = total + pc.w end
  end
  table.sort(xs)
  local d, p = {}, {}
  local last
  for _, x in ipairs(xs) do
    if x ~= last then
      last = x
      local below, upto = 0, 0
      for _, pc in ipairs(list) do
        if pc.w > 0 then
          below = below + pc.w * piece_strictly_below(pc, x)
          upto = upto + pc.w * piece_below(pc, x)
        end
      end
      below, upto = below / total, upto / total
      -- a point where the slope may change, and a second one above it for a step at x
      if #p > 0 and below < p[#p] then below = p[#p] end
      d[#d + 1], p[#p + 1] = x, below
      if upto > below then d[#d + 1], p[#p + 1] = x, upto end
    end
  end
  for i = 2, #p do if p[i] < p[i - 1] then p[i] = p[i - 1] end end
  p[1], p[#p] = 0, 1
  return make(d, p)
end

-- The part of the curve between cumulative fractions f0 and f1, renormalised.
local function slice(self, f0, f1)
  local list = {}
  for _, pc in ipairs(pieces(self)) do list[#list + 1] = pc end
  -- cumulative bounds of each piece
  local c, out = 0, {}
  for _, pc in ipairs(list) do
    local lo, hi = c, c + pc.w
    c = hi
    local s0, s1 = math.max(lo, f0), math.min(hi, f1)
    if s1 > s0 then
      local t0, t1 = (s0 - lo) / pc.w, (s1 - lo) / pc.w
      local a, b = pc.a, pc.b
      if a ~= b then
        local la, lb = log(a), log(b)
        a, b = exp(la + t0 * (lb - la)), exp(la + t1 * (lb - la))
        if t0 == 0 then a = pc.a end
        if t1 == 1 then b = pc.b end
      end
      out[#out + 1] = { a = a, b = b, w = s1 - s0 }
    end
  end
  return out
end

-- ---------------------------------------------------------------- methods
local function check_self(self, name)
  if not is_psd(self) then error("psd:" .. name .. ": call it as a method, psd:" .. name .. "(...)", 3) end
end

-- psd:coarsen(cf): every diameter multiplied by cf (the thesis's coarsening factor).
function PSD:coarsen(cf)
  check_self(self, "coarsen")
  if not is_finite(cf) or cf <= 0 then
    error("psd:coarsen: the coarsening factor cf must be a positive number, got " .. tostring(cf), 2)
  end
  local d, p = {}, {}
  for i = 1, #self._d do d[i], p[i] = self._d[i] * cf, self._p[i] end
  return setmetatable({ _d = d, _p = p }, PSD)
end

local function check_fraction(where, fraction)
  if not is_finite(fraction) or fraction < 0 or fraction >= 1 then
    error(string.format("%s: fraction must be a number in [0, 1) (0.08 for 8 %%), got %s", where, tostring(fraction)), 3)
  end
end

-- psd:drop_fines(fraction): the finest `fraction` of the volume removed, the rest renormalised.
function PSD:drop_fines(fraction)
  check_self(self, "drop_fines")
  check_fraction("psd:drop_fines", fraction)
  if fraction == 0 then return self end
  return mixture(slice(self, fraction, 1))
end

-- psd:replace_fines(fraction, diameter): the finest `fraction` of the volume replaced by
-- the same volume of grains of one diameter.
function PSD:replace_fines(fraction, diameter)
  check_self(self, "replace_fines")
  check_fraction("psd:replace_fines", fraction)
  if not is_finite(diameter) or diameter <= 0 then
    error("psd:replace_fines: diameter must be a positive number (metres), got " .. tostring(diameter), 2)
  end
  local list = slice(self, fraction, 1)
  if fraction > 0 then list[#list + 1] = { a = diameter, b = diameter, w = fraction } end
  return mixture(list)
end

-- Number weight of a piece: integral of d^-3 dP over it (grains per unit solid volume
-- times pi/6), and the integrals of d^-2 dP (for the number-mean diameter).
local function piece_n3(pc, a, b)
  a, b = a or pc.a, b or pc.b
  if pc.a == pc.b then return pc.w * pc.a ^ -3 end
  local c = pc.w / (log(pc.b) - log(pc.a))
  return c * (a ^ -3 - b ^ -3) / 3
end
local function piece_n2(pc)
  if pc.a == pc.b then return pc.w * pc.a ^ -2 end
  local c = pc.w / (log(pc.b) - log(pc.a))
  return c * (pc.a ^ -2 - pc.b ^ -2) / 2
end
local function piece_d(pc)  -- integral of d dP
  if pc.a == pc.b then return pc.w * pc.a end
  local c = pc.w / (log(pc.b) - log(pc.a))
  return c * (pc.b - pc.a)
end

-- Cached: the pieces and their cumulative number weights (for sampling).
local function number_table(self)
  local t = rawget(self, "_n")
  if t then return t end
  local list = pieces(self)
  local cum, s = {}, 0
  for i, pc in ipairs(list) do
    s = s + piece_n3(pc)
    cum[i] = s
  end
  t = { pieces = list, cum = cum, total = s }
  rawset(self, "_n", t)
  return t
end

local function check_weight(where, weight)
  if weight == nil or weight == "volume" then return "volume" end
  if weight == "number" then return "number" end
  error(string.format("%s: weight must be \"volume\" or \"number\", got %s", where, tostring(weight)), 3)
end

-- psd:passing(d [, weight = "volume"]): the fraction (0..1) of the volume, or of the
-- number of grains, in grains of diameter <= d.
function PSD:passing(d, weight)
  check_self(self, "passing")
  if not is_finite(d) then error("psd:passing: d must be a number (metres), got " .. tostring(d), 2) end
  weight = check_weight("psd:passing", weight)
  local D, P = self._d, self._p
  if weight == "volume" then
    if d < D[1] then return 0 end
    if d >= D[#D] then return 1 end
    -- the last point with D[i] <= d (so a step at d counts as passing)
    local lo, hi = 1, #D
    while hi - lo > 1 do
      local mid = (lo + hi) // 2
      if D[mid] <= d then lo = mid else hi = mid end
    end
    while lo < #D and D[lo + 1] <= d do lo = lo + 1 end
    if D[lo + 1] == D[lo] then return P[lo + 1] end
    local t = (log(d) - log(D[lo])) / (log(D[lo + 1]) - log(D[lo]))
    return P[lo] + t * (P[lo + 1] - P[lo])
  end
  local nt = number_table(self)
  local s = 0
  for i, pc in ipairs(nt.pieces) do
    if d >= pc.b then s = nt.cum[i]
    elseif d >= pc.a then
      s = (i > 1 and nt.cum[i - 1] or 0) + piece_n3(pc, pc.a, d)
      break
    else break end
  end
  return math.min(1, s / nt.total)
end

-- psd:quantile(p): the smallest diameter with passing(d) >= p (p in [0, 1], by volume).
function PSD:quantile(p)
  check_self(self, "quantile")
  if not is_finite(p) or p < 0 or p > 1 then
    error("psd:quantile: p must be a fraction in [0, 1] (0.5 for d50), got " .. tostring(p), 2)
  end
  local D, P = self._d, self._p
  if p <= 0 then return D[1] end
  for i = 1, #D - 1 do
    if P[i + 1] >= p and P[i + 1] > P[i] then
      if D[i] == D[i + 1] then return D[i] end
      local t = (p - P[i]) / (P[i + 1] - P[i])
      return exp(log(D[i]) + t * (log(D[i + 1]) - log(D[i])))
    end
  end
  return D[#D]
end

-- psd:d50(): the median diameter by volume.
function PSD:d50() check_self(self, "d50"); return self:quantile(0.5) end

-- psd:range(): the smallest and largest diameters.
function PSD:range() check_self(self, "range"); return self._d[1], self._d[#self._d] end

-- psd:points(): copies of the curve's points: diameters (m) and passing (percent).
function PSD:points()
  check_self(self, "points")
  local d, p = {}, {}
  for i = 1, #self._d do d[i], p[i] = self._d[i], 100 * self._p[i] end
  return d, p
end

-- psd:mean_volume(): the expected volume of one grain (mean of the number distribution).
function PSD:mean_volume()
  check_self(self, "mean_volume")
  return math.pi / (6 * number_table(self).total)
end

-- psd:mean_diameter([weight = "number"]): the mean diameter over grains ("number") or
-- over volume ("volume").
function PSD:mean_diameter(weight)
  check_self(self, "mean_diameter")
  if weight == nil then weight = "number" end
  weight = check_weight("psd:mean_diameter", weight)
  local list = pieces(self)
  if weight == "volume" then
    local s = 0
    for _, pc in ipairs(list) do s = s + piece_d(pc) end
    return s
  end
  local s2, s3 = 0, 0
  for _, pc in ipairs(list) do s2 = s2 + piece_n2(pc); s3 = s3 + piece_n3(pc) end
  return s2 / s3
end

-- psd:expected_count(vessel_volume, porosity): (1 - porosity) * V / mean grain volume.
function PSD:expected_count(vessel_volume, porosity)
  check_self(self, "expected_count")
  if not is_finite(vessel_volume) or vessel_volume <= 0 then
    error("psd:expected_count: vessel_volume must be a positive number (m^3), got " .. tostring(vessel_volume), 2)
  end
  if not is_finite(porosity) or porosity < 0 or porosity >= 1 then
    error("psd:expected_count: porosity must be a number in [0, 1), got " .. tostring(porosity), 2)
  end
  return (1 - porosity) * vessel_volume / self:mean_volume()
end

local function check_uniform(where, uniform)
  if type(uniform) ~= "function" then
    error(where .. ": uniform must be a function returning numbers in [0, 1), e.g. function() return m:random() end; got " .. type(uniform), 3)
  end
end

local function draw(nt, uniform)
  local u = uniform()
  if type(u) ~= "number" or not (u >= 0 and u < 1) then
    error("psd: uniform() must return numbers in [0, 1), got " .. tostring(u), 3)
  end
  local cum, target = nt.cum, u * nt.total
  local lo, hi = 1, #cum
  while lo < hi do
    local mid = (lo + hi) // 2
    if cum[mid] > target then hi = mid else lo = mid + 1 end
  end
  local pc = nt.pieces[lo]
  if pc.a == pc.b then return pc.a end
  local v = uniform()
  if type(v) ~= "number" or not (v >= 0 and v < 1) then
    error("psd: uniform() must return numbers in [0, 1), got " .. tostring(v), 3)
  end
  -- number density in log d is proportional to d^-3 on [a, b]: invert its CDF
  local ia, ib = pc.a ^ -3, pc.b ^ -3
  local d = (ia - v * (ia - ib)) ^ (-1 / 3)
  if d < pc.a then d = pc.a elseif d > pc.b then d = pc.b end
  return d
end

-- psd:sample(n, uniform): n radii drawn from the number distribution (two uniform
-- numbers per grain, one for a step).
function PSD:sample(n, uniform)
  check_self(self, "sample")
  if not (is_finite(n) and n == math.floor(n) and n >= 0) then
    error("psd:sample: n must be a whole number >= 0, got " .. tostring(n), 2)
  end
  check_uniform("psd:sample", uniform)
  local nt, out = number_table(self), {}
  for i = 1, math.tointeger(n) do out[i] = 0.5 * draw(nt, uniform) end
  return out
end

-- psd:sample_volume(volume, uniform [, max_count = 2e7]): radii drawn one by one from the
-- number distribution until their total sphere volume reaches `volume`; returns the
-- radii and their total volume. Refuses when more than max_count grains are expected.
function PSD:sample_volume(volume, uniform, max_count)
  check_self(self, "sample_volume")
  if not is_finite(volume) or volume < 0 then
    error("psd:sample_volume: volume must be a non-negative number (m^3 of solid), got " .. tostring(volume), 2)
  end
  check_uniform("psd:sample_volume", uniform)
  max_count = max_count or 2e7
  local expected = volume / self:mean_volume()
  if expected > max_count then
    error(string.format("psd:sample_volume: %.4g m^3 of these grains is about %.3g grains, over max_count = %.4g "
      .. "(check the units: metres and m^3; or pass a larger max_count)", volume, expected, max_count), 2)
  end
  local nt, out, total = number_table(self), {}, 0
  local k = math.pi / 6
  while total < volume do
    local d = draw(nt, uniform)
    out[#out + 1] = 0.5 * d
    total = total + k * d * d * d
  end
  return out, total
end

-- psd:write_csv(path): the points as diameter_m,passing_percent (read back by from_csv).
function PSD:write_csv(path)
  check_self(self, "write_csv")
  if type(path) ~= "string" then error("psd:write_csv: expected a file path, got " .. type(path), 2) end
  local lines = { "diameter_m,passing_percent" }
  for i = 1, #self._d do lines[#lines + 1] = string.format("%.17g,%.17g", self._d[i], 100 * self._p[i]) end
  return require("talus.files").write_atomic(path, table.concat(lines, "\n") .. "\n", "psd:write_csv")
end

-- psd:describe(): a summary in one line.
function PSD:describe()
  check_self(self, "describe")
  local lo, hi = self:range()
  local steps = {}
  local D, P = self._d, self._p
  for i = 1, #D - 1 do
    if D[i] == D[i + 1] then steps[#steps + 1] = string.format("%.3g %% at %s", 100 * (P[i + 1] - P[i]), um(D[i])) end
  end
  return string.format("PSD %s to %s (%d points%s): d10 %s, d50 %s, d90 %s; mean diameter %s by number, %s by volume; "
    .. "mean grain volume %.4g m^3", um(lo), um(hi), #D, #steps > 0 and ("; " .. table.concat(steps, ", ")) or "",
    um(self:quantile(0.1)), um(self:quantile(0.5)), um(self:quantile(0.9)),
    um(self:mean_diameter("number")), um(self:mean_diameter("volume")), self:mean_volume())
end

PSD.__tostring = function(self) return self:describe() end

-- psd.is_psd(x): whether x is a PSD.
psd.is_psd = is_psd

-- The method table, for documentation and checks.
psd._methods = PSD

return psd
