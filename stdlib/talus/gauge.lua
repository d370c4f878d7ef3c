-- Sensor balls and gauge grains: the balls nearest to chosen points (or to a regular grid
-- of points), their displacements, and strains between pairs or rows of them, as a lab
-- extensometer or strain gauge would read them.
--   local g = talus.gauge.sensors(m, { {0, 0, 0.03}, {0, 0, -0.03} })
--   ... m:cycle(...) ...
--   print(g:axial_strain(1, 2))   -- change of length / initial length, tension positive
local core = require "talus.core"

local gauge = {}
gauge.__index = gauge

-- Sensors at the balls nearest to the given points (m:nearest: ties go to the lower id);
-- `range` restricts the candidates.
function gauge.sensors(m, points, range)
  assert(type(points) == "table" and #points > 0, "gauge.sensors(m, {point, ...}): needs at least one point")
  if m:count(range) == 0 then error("gauge.sensors: no balls to choose from", 2) end
  local g = setmetatable({ model = m, ids = m:nearest(points, range), x0 = {} }, gauge)
  for i, id in ipairs(g.ids) do g.x0[i] = m:find_ball(id).pos end
  return g
end

-- Gauge grains on a regular grid: n = {nx, ny, nz} points spanning lo..hi (inclusive).
function gauge.grid(m, lo, hi, n, range)
  local pts = {}
  for k = 0, n[3] - 1 do for j = 0, n[2] - 1 do for i = 0, n[1] - 1 do
    local f = { n[1] > 1 and i / (n[1] - 1) or 0.5, n[2] > 1 and j / (n[2] - 1) or 0.5, n[3] > 1 and k / (n[3] - 1) or 0.5 }
    pts[#pts + 1] = { lo[1] + f[1] * (hi[1] - lo[1]), lo[2] + f[2] * (hi[2] - lo[2]), lo[3] + f[3] * (hi[3] - lo[3]) }
  end end end
  local g = gauge.sensors(m, pts, range)
  g.n = n
  return g
end

-- The gauge as plain numbers (ball ids and initial positions), for a test's checkpoint
-- (talus.lab.checkpoint); gauge.from_state(m, s) makes the same gauge on model m.
function gauge:state() return { ids = self.ids, x0 = self.x0, n = self.n } end

function gauge.from_state(m, s)
  local x0 = {}
  for i, x in ipairs(s.x0) do x0[i] = setmetatable({ x[1], x[2], x[3] }, core.vec_metatable) end
  return setmetatable({ model = m, ids = s.ids, x0 = x0, n = s.n }, gauge)
end

function gauge:ball(i)
  local b = self.model:find_ball(self.ids[i])
  if not b then error("gauge: sensor ball " .. tostring(self.ids[i]) .. " was deleted", 2) end
  return b
end

-- Where sensor i is, continued from where it started: in a periodic domain (d, the
-- model's) a ball that went through a face is taken at its image nearest its start (a
-- sensor moves less than half a cell).
local function continued(self, i, d)
  local x = self:ball(i).pos
  if not d then return x end
  local out, moved = { x[1], x[2], x[3] }, false
  for a = 1, 3 do
    if (type(d.condition) == "table" and d.condition[a] or d.condition) == "periodic" then
      local L = d.hi[a] - d.lo[a]
      out[a] = x[a] - L * math.floor((x[a] - self.x0[i][a]) / L + 0.5)
      moved = moved or out[a] ~= x[a]
    end
  end
  return moved and setmetatable(out, core.vec_metatable) or x
end

function gauge:position(i) return continued(self, i, self.model.domain) end

-- Displacement of sensor i since the gauge was placed.
function gauge:displacement(i) return self:position(i) - self.x0[i] end

-- Strain between sensors i and j: (L - L0) / L0 along the line joining them (tension positive).
function gauge:axial_strain(i, j)
  local L0 = (self.x0[j] - self.x0[i]):norm()
  local d = self.model.domain
  return ((continued(self, j, d) - continued(self, i, d)):norm() - L0) / L0
end

-- Mean strain along axis (1, 2, 3) of a grid gauge: between the first and last rows of
-- grains along that axis, averaged over the other two directions.
function gauge:grid_strain(axis)
  local n = assert(self.n, "gauge:grid_strain needs a gauge made by gauge.grid")
  assert(n[axis] >= 2, "gauge:grid_strain: the grid needs two rows along that axis")
  local function index(c) return 1 + c[1] + n[1] * (c[2] + n[2] * c[3]) end
  local sum, count = 0, 0
  local d = self.model.domain  -- (read once: each read builds a table)
  local other = {}
  for a = 1, 3 do if a ~= axis then other[#other + 1] = a end end
  for u = 0, n[other[1]] - 1 do
    for v = 0, n[other[2]] - 1 do
      local c1, c2 = {}, {}
      c1[other[1]], c1[other[2]], c1[axis] = u, v, 0
      c2[other[1]], c2[other[2]], c2[axis] = u, v, n[axis] - 1
      local i, j = index(c1), index(c2)
      local L0 = self.x0[j][axis] - self.x0[i][axis]
      sum = sum + ((continued(self, j, d)[axis] - continued(self, i, d)[axis]) - L0) / L0
      count = count + 1
    end
  end
  return sum / count
end

-- Volumetric strain of a grid gauge: the sum of the three axial strains (small strain).
function gauge:volumetric_strain()
  return self:grid_strain(1) + self:grid_strain(2) + self:grid_strain(3)
end

return gauge
