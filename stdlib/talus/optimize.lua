-- Bounded minimisation without derivatives, for calibration (each evaluation is a virtual
-- lab test: no gradients, each one minutes to hours, and some noise). Two methods, both
-- deterministic (the same function gives the same sequence of trial points, which is what
-- lets a cached calibration resume):
-- * nelder_mead: the simplex method (Nelder & Mead 1965, with the standard coefficients
--   1, 2, 1/2, 1/2) in variables that map onto the bounds by x = lo + (hi - lo)(1 + sin
--   y)/2 (the transformation MINUIT uses), so every trial point is inside the bounds. Any
--   function; a few tens of evaluations per parameter.
-- * least_squares: for a vector of residuals (the relative misfits of the targets), a
--   Levenberg-Marquardt iteration in the logarithms of the parameters whose Jacobian is
--   found once by forward differences and then kept up to date by Broyden's rank-one
--   update from every trial (Broyden 1965; Nocedal & Wright, Numerical Optimization,
--   ch. 11), so each iteration costs one evaluation. A macro-property that grows about
--   as a power of a micro-property is nearly linear in the logarithms, where a few
--   iterations suffice.
local optimize = {}

local function to_x(y, lo, hi)
  local x = {}
  for i = 1, #y do x[i] = lo[i] + (hi[i] - lo[i]) * (1 + math.sin(y[i])) / 2 end
  return x
end

local function to_y(x, lo, hi)
  local y = {}
  for i = 1, #x do
    local u = 2 * (x[i] - lo[i]) / (hi[i] - lo[i]) - 1
    y[i] = math.asin(math.max(-1, math.min(1, u)))
  end
  return y
end

-- Errors (at the caller's caller) for bounds that are not lo < hi (with `positive`,
-- 0 < lo < hi) or a start outside them.
local function check_bounds(fn, start, lo, hi, positive)
  for i = 1, #start do
    if not (lo[i] < hi[i]) or (positive and not (lo[i] > 0)) then
      error(string.format("%s: bound %d: needs %slo (%g) < hi (%g)", fn, i, positive and "0 < " or "", lo[i], hi[i]), 3)
    end
    if start[i] < lo[i] or start[i] > hi[i] then
      error(string.format("%s: start %d (%g) is outside its bounds [%g, %g]", fn, i, start[i], lo[i], hi[i]), 3)
    end
  end
end

-- Minimises f(x) over lo <= x <= hi from `start`. opts: step (initial simplex edge in the
-- transformed variables, 0.3 rad), xtol (relative to the bounds' width, 1e-6), ftol
-- (1e-12), max_evals (200). Returns {x, f, evals, converged}.
function optimize.nelder_mead(f, start, lo, hi, opts)
  opts = opts or {}
  local n = #start
  check_bounds("optimize.nelder_mead", start, lo, hi, false)
  local step, xtol, ftol = opts.step or 0.3, opts.xtol or 1e-6, opts.ftol or 1e-12
  local max_evals, evals = opts.max_evals or 200, 0
  local function F(y)
    evals = evals + 1
    return f(to_x(y, lo, hi))
  end
  local y0 = to_y(start, lo, hi)
  local simplex = { { y = y0, f = F(y0) } }
  for i = 1, n do
    local y = { table.unpack(y0) }
    -- step away from the nearer bound, so the first moves stay inside
    y[i] = y[i] + (y[i] > 0 and -step or step)
    simplex[i + 1] = { y = y, f = F(y) }
  end
  local function sort() table.sort(simplex, function(a, b) return a.f < b.f end) end
  local function along(c, p, t)  -- c + t (p - c)
    local y = {}
    for i = 1, n do y[i] = c[i] + t * (p[i] - c[i]) end
    return y
  end
  local converged = false
  while evals < max_evals do
    sort()
    -- converged when the simplex is small in x and flat in f
    local best, worst = simplex[1], simplex[n + 1]
    local xb, size = to_x(best.y, lo, hi), 0
    for k = 2, n + 1 do
      local xk = to_x(simplex[k].y, lo, hi)
      for i = 1, n do size = math.max(size, math.abs(xk[i] - xb[i]) / (hi[i] - lo[i])) end
    end
    if size < xtol and math.abs(worst.f - best.f) <= ftol * (1 + math.abs(best.f)) then converged = true; break end
    local c = {}
    for i = 1, n do
      c[i] = 0
      for k = 1, n do c[i] = c[i] + simplex[k].y[i] / n end
    end
    local yr = along(c, worst.y, -1)
    local fr = F(yr)
    if fr < best.f then
      local ye = along(c, worst.y, -2)
      local fe = F(ye)
      if fe < fr then simplex[n + 1] = { y = ye, f = fe } else simplex[n + 1] = { y = yr, f = fr } end
    elseif fr < simplex[n].f then
      simplex[n + 1] = { y = yr, f = fr }
    else
      local yc = fr < worst.f and along(c, worst.y, -0.5) or along(c, worst.y, 0.5)
      local fc = F(yc)
      if fc < math.min(fr, worst.f) then
        simplex[n + 1] = { y = yc, f = fc }
      else  -- shrink towards the best point
        for k = 2, n + 1 do
          local y = along(best.y, simplex[k].y, 0.5)
          simplex[k] = { y = y, f = F(y) }
        end
      end
    end
  end
  sort()
  return { x = to_x(simplex[1].y, lo, hi), f = simplex[1].f, evals = evals, converged = converged }
end

-- Solves the n x n system A x = b by Gaussian elimination with partial pivoting (A and b
-- are copied); nil when A is singular.
local function solve(A, b)
  local n = #b
  local M = {}
  for i = 1, n do M[i] = { table.unpack(A[i]) }; M[i][n + 1] = b[i] end
  for k = 1, n do
    local p = k
    for i = k + 1, n do if math.abs(M[i][k]) > math.abs(M[p][k]) then p = i end end
    if M[p][k] == 0 then return nil end
    M[k], M[p] = M[p], M[k]
    for i = k + 1, n do
      local f = M[i][k] / M[k][k]
      for j = k, n + 1 do M[i][j] = M[i][j] - f * M[k][j] end
    end
  end
  local x = {}
  for i = n, 1, -1 do
    local s = M[i][n + 1]
    for j = i + 1, n do s = s - M[i][j] * x[j] end
    x[i] = s / M[i][i]
  end
  return x
end

local function sum_sq(r)
  local s = 0
  for i = 1, #r do s = s + r[i] * r[i] end
  return s
end

-- Minimises sum r_i(x)^2 over lo <= x <= hi (0 < lo) from `start`, where residuals(x)
-- returns the list r. opts: rtol (stop when every |r_i| <= rtol, 1e-3), xtol (stop when a
-- step changes no log x_i by more than this, 1e-6), max_evals (50), fd_step (the forward
-- difference in log x, 0.1, less where a bound leaves less room), max_step (the largest
-- change of a log x_i in one step, log 2: at most a factor 2 per trial; a longer step is shortened as a whole), jacobian (a
-- starting Jacobian d r_i / d log x_j, as jacobian[i][j]; columns that hold a nil are
-- found by differences). Returns {x (the best point tried), f (its sum of squares), r,
-- evals, converged (targets met to rtol, or a stationary point within the bounds),
-- jacobian (the last one, for a later call; nil in the columns never measured)}.
function optimize.least_squares(residuals, start, lo, hi, opts)
  opts = opts or {}
  local n = #start
  check_bounds("optimize.least_squares", start, lo, hi, true)
  local rtol, xtol = opts.rtol or 1e-3, opts.xtol or 1e-6
  local max_evals, fd_step, max_step = opts.max_evals or 50, opts.fd_step or 0.1, opts.max_step or math.log(2)
  local ulo, uhi, u = {}, {}, {}
  for i = 1, n do ulo[i], uhi[i], u[i] = math.log(lo[i]), math.log(hi[i]), math.log(start[i]) end
  local evals = 0
  local x = { table.unpack(start) }
  -- the trial point at log-parameters v; a coordinate that did not move keeps its value
  -- exactly, and a bound is the bound, not exp(log(bound)) (a cached trial is found by
  -- its parameters' digits)
  local function R(v)
    evals = evals + 1
    local xv = {}
    for i = 1, n do
      if v[i] == u[i] then xv[i] = x[i]
      elseif v[i] == ulo[i] then xv[i] = lo[i]
      elseif v[i] == uhi[i] then xv[i] = hi[i]
      else xv[i] = math.exp(v[i]) end
    end
    local r = residuals(xv)
    for i = 1, #r do
      if type(r[i]) ~= "number" or r[i] ~= r[i] then error("optimize.least_squares: residual " .. i .. " is not a number", 0) end
    end
    return r, xv
  end
  local function done(r)
    for i = 1, #r do if math.abs(r[i]) > rtol then return false end end
    return true
  end
  local r = R(u)
  local m = #r
  local J = {}
  for i = 1, m do J[i] = {} end
  if opts.jacobian then
    for i = 1, m do for j = 1, n do J[i][j] = opts.jacobian[i] and opts.jacobian[i][j] end end
  end
  local f, converged = sum_sq(r), done(r)
  -- forward differences for the columns not given, towards the inside of the bounds
  -- (by fd_step, or by what room there is)
  local measured = {}
  for j = 1, n do
    measured[j] = true
    for i = 1, m do if J[i][j] == nil then measured[j] = false end end
    if not measured[j] and not converged and evals < max_evals then
      local v = { table.unpack(u) }
      local up, down = uhi[j] - u[j], u[j] - ulo[j]
      if up >= fd_step then v[j] = u[j] + fd_step
      elseif down >= fd_step then v[j] = u[j] - fd_step
      elseif up >= down then v[j] = uhi[j]
      else v[j] = ulo[j] end
      local h = v[j] - u[j]
      local rv, xv = R(v)
      for i = 1, m do J[i][j] = (rv[i] - r[i]) / h end
      measured[j] = true
      local fv = sum_sq(rv)
      if fv < f then u, r, x, f, converged = v, rv, xv, fv, done(rv) end
    end
  end
  for i = 1, m do for j = 1, n do J[i][j] = J[i][j] or 0 end end
  local lambda = 0
  while not converged and evals < max_evals do
    -- (J'J + lambda diag(J'J)) d = -J'r over the free coordinates (a Gauss-Newton step
    -- while lambda is 0); a coordinate on a bound that the descent direction -J'r pushes
    -- outwards is held there
    local g, free = {}, {}
    for a = 1, n do
      g[a] = 0
      for i = 1, m do g[a] = g[a] - J[i][a] * r[i] end
      if not ((u[a] <= ulo[a] and g[a] <= 0) or (u[a] >= uhi[a] and g[a] >= 0)) then free[#free + 1] = a end
    end
    if #free == 0 then converged = true; break end  -- stationary on the bounds
    local A, gf = {}, {}
    for p, a in ipairs(free) do
      A[p], gf[p] = {}, g[a]
      for q, b in ipairs(free) do
        local s = 0
        for i = 1, m do s = s + J[i][a] * J[i][b] end
        A[p][q] = s
      end
    end
    for p = 1, #free do A[p][p] = A[p][p] * (1 + lambda) + 1e-12 end
    local df = solve(A, gf)
    if not df then break end
    local d = {}
    for j = 1, n do d[j] = 0 end
    for p, a in ipairs(free) do d[a] = df[p] end
    -- a step longer than max_step is shortened as a whole (clipping one coordinate
    -- would turn it), then projected onto the bounds
    local longest = 0
    for j = 1, n do longest = math.max(longest, math.abs(d[j])) end
    local shorten = longest > max_step and max_step / longest or 1
    local v, moved = {}, 0
    for j = 1, n do
      v[j] = math.max(ulo[j], math.min(uhi[j], u[j] + shorten * d[j]))
      d[j] = v[j] - u[j]
      moved = math.max(moved, math.abs(d[j]))
    end
    -- a Gauss-Newton step that cannot move: a stationary point within the bounds (a
    -- damped one that cannot: stalled)
    if moved < xtol then converged = lambda == 0; break end
    local rv, xv = R(v)
    -- Broyden's update from this trial, taken or not: J += (dr - J d) d' / d'd
    local dd = 0
    for j = 1, n do dd = dd + d[j] * d[j] end
    for i = 1, m do
      local Jd = 0
      for j = 1, n do Jd = Jd + J[i][j] * d[j] end
      local c = (rv[i] - r[i] - Jd) / dd
      for j = 1, n do J[i][j] = J[i][j] + c * d[j] end
    end
    local fv = sum_sq(rv)
    if fv < f then
      u, r, x, f, converged = v, rv, xv, fv, done(rv)
      lambda = lambda / 4
      if lambda < 1e-3 then lambda = 0 end
    else
      lambda = math.max(1e-2, 4 * lambda)
    end
  end
  -- columns never measured (the run ended before their differences) are not passed on
  for i = 1, m do for j = 1, n do if not measured[j] then J[i][j] = nil end end end
  return { x = x, f = f, r = r, evals = evals, converged = converged, jacobian = J }
end

return optimize
