-- Lab-test analysis (thesis chapter 4): the formulas and fits that turn test curves and
-- peak stresses into macro-properties. Stresses are compression positive here, as rock
-- mechanics reports them.
local lab = {}

local function check_points(points, fn)
  if type(points) ~= "table" or #points < 2 then error(fn .. ": needs at least two points {x, y}", 3) end
  for i, p in ipairs(points) do
    if type(p) ~= "table" or type(p[1]) ~= "number" or type(p[2]) ~= "number" then
      error(string.format("%s: point %d is not {number, number}", fn, i), 3)
    end
  end
end

-- Least-squares line y = a + b x; returns a, b and the coefficient of determination.
local function line_fit(xs, ys)
  local n = #xs
  local sx, sy, sxx, sxy = 0, 0, 0, 0
  for i = 1, n do sx = sx + xs[i]; sy = sy + ys[i]; sxx = sxx + xs[i] * xs[i]; sxy = sxy + xs[i] * ys[i] end
  local d = n * sxx - sx * sx
  if d == 0 then error("lab: the points do not span a line (all x equal)", 3) end
  local b = (n * sxy - sx * sy) / d
  local a = (sy - b * sx) / n
  local ss, sr, my = 0, 0, sy / n
  for i = 1, n do
    ss = ss + (ys[i] - my) ^ 2
    sr = sr + (ys[i] - a - b * xs[i]) ^ 2
  end
  return a, b, ss > 0 and 1 - sr / ss or 1
end
lab.line_fit = line_fit

-- Brazilian (indirect) tensile strength of a disc of diameter D and thickness t failing
-- at load P: sigma_t = 2 P / (pi D t).
function lab.brazilian_strength(P, D, t)
  assert(P >= 0 and D > 0 and t > 0, "lab.brazilian_strength(P, D, t): needs P >= 0, D > 0, t > 0")
  return 2 * P / (math.pi * D * t)
end

-- Mohr-Coulomb envelope from peak stresses {{sigma3, sigma1}, ...}: the line
-- sigma1 = q + k sigma3 gives phi = asin((k - 1)/(k + 1)) and c = q (1 - sin phi)/(2 cos phi).
function lab.fit_mohr_coulomb(points)
  check_points(points, "lab.fit_mohr_coulomb")
  local s3, s1 = {}, {}
  for i, p in ipairs(points) do s3[i], s1[i] = p[1], p[2] end
  local q, k, r2 = line_fit(s3, s1)
  if k <= 1 then error("lab.fit_mohr_coulomb: the envelope's slope " .. k .. " is not above 1", 2) end
  local sphi = (k - 1) / (k + 1)
  local phi = math.asin(sphi)
  return { cohesion = q * (1 - sphi) / (2 * math.cos(phi)), friction_angle = math.deg(phi),
           ucs = q, slope = k, r2 = r2 }
end

-- Hoek-Brown for intact rock (s = 1, a = 1/2): sigma1 = sigma3 + sc sqrt(m sigma3/sc + 1).
-- (sigma1 - sigma3)^2 = sc^2 + m sc sigma3 is linear in sigma3: its intercept gives sc and
-- its slope m sc.
function lab.fit_hoek_brown(points)
  check_points(points, "lab.fit_hoek_brown")
  local x, y = {}, {}
  for i, p in ipairs(points) do x[i], y[i] = p[1], (p[2] - p[1]) ^ 2 end
  local a, b, r2 = line_fit(x, y)
  if a <= 0 then error("lab.fit_hoek_brown: the fit gives no positive UCS", 2) end
  local sc = math.sqrt(a)
  return { m_i = b / sc, ucs = sc, r2 = r2 }
end

-- The index of the peak of ys and the first index before it where ys reaches `fraction` of it.
local function at_fraction(ys, fraction)
  local ip = 1
  for i = 2, #ys do if ys[i] > ys[ip] then ip = i end end
  local target = fraction * ys[ip]
  for i = 1, ip do
    if ys[i] >= target then return i, ip end
  end
  return ip, ip
end

-- The points (x[k], y[k]) up to the peak of stress whose stress lies between at - width
-- and at + width of the peak.
local function window(stress, ip, at, width, x, y)
  local peak = stress[ip]
  local xs, ys = {}, {}
  for k = 1, ip do
    if stress[k] >= (at - width) * peak and stress[k] <= (at + width) * peak then
      xs[#xs + 1], ys[#ys + 1] = x[k], y[k]
    end
  end
  return xs, ys
end

-- Young's modulus from a stress-strain curve (compression positive): the tangent at
-- `at` (default 0.5) of the peak stress, by a least-squares line over the points between
-- at - width and at + width of the peak (default width 0.1), and the secant to that point.
function lab.modulus(strain, stress, opts)
  opts = opts or {}
  local at, width = opts.at or 0.5, opts.width or 0.1
  assert(#strain == #stress and #strain >= 3, "lab.modulus: strain and stress need the same length, >= 3")
  local i, ip = at_fraction(stress, at)
  local peak = stress[ip]
  local xs, ys = window(stress, ip, at, width, strain, stress)
  local tangent = #xs >= 2 and select(2, line_fit(xs, ys)) or (stress[i] / strain[i])
  return { tangent = tangent, secant = stress[i] / strain[i], peak = peak, peak_strain = strain[ip] }
end

-- Poisson's ratio from axial and lateral strains (lateral negative when the sample
-- bulges): minus the slope of lateral against axial strain over the same window as
-- lab.modulus (around `at` of the peak stress).
function lab.poisson(axial, lateral, stress, opts)
  opts = opts or {}
  local at, width = opts.at or 0.5, opts.width or 0.1
  local _, ip = at_fraction(stress, at)
  local xs, ys = window(stress, ip, at, width, axial, lateral)
  if #xs < 2 then error("lab.poisson: too few points around " .. at .. " of the peak", 2) end
  return -select(2, line_fit(xs, ys))
end

return lab
