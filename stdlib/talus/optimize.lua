-- Bounded minimisation without derivatives, for calibration (each evaluation is a virtual
-- lab test, so no gradients, a few tens of evaluations, and noise). Nelder-Mead
-- (Nelder & Mead 1965, with the standard coefficients 1, 2, 1/2, 1/2) in variables that
-- map onto the bounds by x = lo + (hi - lo)(1 + sin y)/2 (the transformation MINUIT
-- uses), so every trial point is inside the bounds. Deterministic: the same function
-- gives the same sequence of trial points, which is what lets a cached calibration resume.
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

-- Minimises f(x) over lo <= x <= hi from `start`. opts: step (initial simplex edge in the
-- transformed variables, 0.3 rad), xtol (relative to the bounds' width, 1e-6), ftol
-- (1e-12), max_evals (200). Returns {x, f, evals, converged}.
function optimize.nelder_mead(f, start, lo, hi, opts)
  opts = opts or {}
  local n = #start
  for i = 1, n do
    if not (lo[i] < hi[i]) then error(string.format("optimize: bound %d: lo (%g) must be below hi (%g)", i, lo[i], hi[i]), 2) end
    if start[i] < lo[i] or start[i] > hi[i] then
      error(string.format("optimize: start %d (%g) is outside its bounds [%g, %g]", i, start[i], lo[i], hi[i]), 2)
    end
  end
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

return optimize
