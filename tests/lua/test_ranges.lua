-- Ranges on a 5 x 5 x 5 lattice of balls at integer points, where every count is known:
-- the shapes, groups, set algebra and predicates, and the bulk commands over ranges.
local talus = require "talus"
local test = require "talus.test"
local range = talus.range

local N = 5  -- lattice points 0..4 on each axis

-- The lattice, created in one call; returns the model and the point of each id.
local function lattice(radius)
  local m = talus.model{}
  local pos = {}
  for i = 0, N - 1 do
    for j = 0, N - 1 do
      for k = 0, N - 1 do
        pos[#pos + 1], pos[#pos + 2], pos[#pos + 3] = i, j, k
      end
    end
  end
  local ids = m:create_balls{pos = pos, radius = radius or 0.3}
  local point = {}
  for n, id in ipairs(ids) do point[id] = {pos[3 * n - 2], pos[3 * n - 1], pos[3 * n]} end
  return m, point, ids
end

-- Number of lattice points for which pred(x, y, z) holds, by enumeration.
local function expected(pred)
  local n = 0
  for i = 0, N - 1 do
    for j = 0, N - 1 do
      for k = 0, N - 1 do
        if pred(i, j, k) then n = n + 1 end
      end
    end
  end
  return n
end

-- Analytical membership of the shapes used below (no boundary passes through a point).
local function in_box(x, y, z) return x > 0.5 and x < 2.5 and y > 0.5 and y < 3.5 and z > 0.5 and z < 4.5 end
local function in_sphere(x, y, z) return (x - 2) ^ 2 + (y - 2) ^ 2 + (z - 2) ^ 2 < 1.5 ^ 2 end
local function in_cyl(x, y, z) return (x - 2) ^ 2 + (y - 2) ^ 2 < 1.2 ^ 2 end
local function in_half(x, y, z) return z > 2.5 end

local box = range.box{lo = {0.5, 0.5, 0.5}, hi = {2.5, 3.5, 4.5}}
local sphere = range.sphere{center = {2, 2, 2}, radius = 1.5}
local cyl = range.cylinder{base = {2, 2, -1}, top = {2, 2, 5}, radius = 1.2}
local half = range.halfspace{point = {0, 0, 2.5}, normal = {0, 0, 1}}

test.case("shapes: box, sphere, cylinder and halfspace count the right balls", function()
  local m = lattice()
  test.equal(m:count(), 125, "all balls")
  test.equal(m:count(box), 2 * 3 * 4, "box: x in {1, 2}, y in {1, 2, 3}, z in {1..4}")
  test.equal(m:count(sphere), 1 + 6 + 12, "sphere: the centre, 6 faces and 12 edge neighbours")
  test.equal(m:count(cyl), 5 * 5, "cylinder: 5 columns of 5")
  test.equal(m:count(half), 2 * 25, "halfspace: two layers")
  test.equal(m:count(range.halfspace{point = {0, 0, 2.5}, normal = {0, 0, -1}}), 3 * 25, "the other side")
  for _, c in ipairs{{box, in_box}, {sphere, in_sphere}, {cyl, in_cyl}, {half, in_half}} do
    test.equal(m:count(c[1]), expected(c[2]), tostring(c[1]))
  end
  -- A tilted halfspace: x + y + z > 6.5.
  local tilted = range.halfspace{point = {6.5, 0, 0}, normal = {1, 1, 1}}
  test.equal(m:count(tilted), expected(function(x, y, z) return x + y + z > 6.5 end), "tilted halfspace")
  -- A cylinder along a diagonal of the xy-plane, shorter than the lattice.
  local diag = range.cylinder{base = {0, 0, 2}, top = {3, 3, 2}, radius = 0.5}
  test.equal(m:count(diag), 4, "points (0,0,2) .. (3,3,2) on the axis")
end)

test.case("algebra: union, intersection, complement and nesting", function()
  local m = lattice()
  local function both(x, y, z) return in_box(x, y, z) and in_sphere(x, y, z) end
  test.equal(m:count(box + sphere), expected(function(...) return in_box(...) or in_sphere(...) end), "union (+)")
  test.equal(m:count(box * sphere), expected(both), "intersection (*)")
  test.equal(m:count(-box), 125 - 24, "complement (-)")
  test.equal(m:count(range.union(box, sphere, half)),
    expected(function(...) return in_box(...) or in_sphere(...) or in_half(...) end), "union of three")
  test.equal(m:count(range.intersection(box, sphere, cyl)),
    expected(function(...) return both(...) and in_cyl(...) end), "intersection of three")
  test.equal(m:count(range.complement(half)), 75, "range.complement")
  -- Inclusion-exclusion and De Morgan, as exact identities of counts.
  test.equal(m:count(box + sphere) + m:count(box * sphere), m:count(box) + m:count(sphere), "inclusion-exclusion")
  test.equal(m:count(-(box + sphere)), m:count(-box * -sphere), "De Morgan")
  local nested = (box + half) * -(sphere * cyl)
  test.equal(m:count(nested), expected(function(...)
    return (in_box(...) or in_half(...)) and not (in_sphere(...) and in_cyl(...))
  end), "nested expression")
end)

test.case("groups (a name or range.group) and predicates", function()
  local m, point = lattice()
  test.equal(m:group("core", sphere), 19, "m:group returns the count")
  test.equal(m:count("core"), 19, "group name as a range")
  test.equal(m:count(range.group("core")), 19, "range.group")
  test.equal(m:count("never_used"), 0, "an unused group is empty")
  test.equal(m:count(-range.group("never_used")), 125, "its complement is everything")
  test.equal(m:group("top", half), 50)
  test.equal(m:count(range.group("core") * range.group("top")), expected(function(...)
    return in_sphere(...) and in_half(...) end), "intersection of groups")
  test.equal(m:group("core", half, false), expected(in_half), "taking balls out returns the range count")
  test.equal(m:count("core"), expected(function(...) return in_sphere(...) and not in_half(...) end), "after removal")
  local calls = 0
  local even = range.predicate(function(b) calls = calls + 1; return b.id % 2 == 0 end)
  test.equal(m:count(even), 62, "predicate: even ids")
  test.equal(calls, 125, "called once per ball")
  local high = range.predicate(function(b) return b.pos.z > 3.5 end)
  test.equal(m:count(high * box), expected(function(x, y, z) return in_box(x, y, z) and z > 3.5 end), "predicate * box")
  test.equal(m:count(-high), 100, "complement of a predicate")
  for b in m:balls("core") do
    local p = point[b.id]
    test.is_true(in_sphere(p[1], p[2], p[3]) and not in_half(p[1], p[2], p[3]), "iterated ball in the group")
    test.is_true(b:in_group("core"), "in_group")
  end
  test.raises(function() m:count(5) end, "expected a range (or a group name), got number")
  test.raises(function() m:count(range.predicate(function() error("bad predicate") end)) end, "bad predicate")
end)

test.case("bulk commands over ranges: set, get, fix, delete_balls", function()
  local m, point = lattice()
  m.gravity = {0, 0, -9.81}
  m.timestep = 1e-3
  test.equal(m:set("vel", {1, 2, 3}, box), 24, "set returns the count")
  local v, ids = m:get("vel", box), m:ids(box)
  test.equal(#v, 3 * 24, "3 numbers per ball")
  test.equal(#ids, 24)
  for k, id in ipairs(ids) do
    local p = point[id]
    test.is_true(in_box(p[1], p[2], p[3]), "id in the box")
    test.equal(v[3 * k - 2], 1); test.equal(v[3 * k - 1], 2); test.equal(v[3 * k], 3)
  end
  local vall = m:get("vel")
  local moving = 0
  for k = 1, #vall, 3 do if vall[k] ~= 0 then moving = moving + 1 end end
  test.equal(moving, 24, "only the box balls got the velocity")
  -- Radii in bulk, one per ball; mass follows.
  local r = {}
  for k = 1, 19 do r[k] = 0.1 + 0.01 * k end
  test.equal(m:set("radius", r, sphere), 19)
  local masses, sids = m:get("mass", sphere), m:ids(sphere)
  for k = 1, 19 do
    test.near(masses[k], 2650 * 4 / 3 * math.pi * r[k] ^ 3, 1e-12, "mass from the new radius")
    test.near(m:find_ball(sids[k]).radius, r[k], 0, "radius by handle")
  end
  test.raises(function() m:set("radius", {1, 2}, sphere) end, "has 2 numbers for 19 balls")
  test.raises(function() m:set("mass", 1, sphere) end, "read-only")
  -- Fixed vertical velocity: those balls do not fall; the others fall freely.
  test.equal(m:fix("vz", half), 50, "fix returns the count")
  m:cycle(100)
  local z, zids = m:get("pos"), m:ids()
  local t = m.time
  for k, id in ipairs(zids) do
    local p = point[id]
    local vz0 = in_box(p[1], p[2], p[3]) and 3 or 0
    local want = in_half(p[1], p[2], p[3]) and p[3] + vz0 * t or nil
    if want then
      test.near(z[3 * k], want, 1e-12, "fixed vz: height of ball " .. id)
    else
      test.is_true(z[3 * k] < p[3] + vz0 * t - 0.4 * 9.81 * t * t, "free ball " .. id .. " fell")
    end
  end
  for b in m:balls(half) do test.equal(b.fixed, "vz", "fixity of ball " .. b.id) end
  test.equal(m:free("vz", half * box), expected(function(...) return in_half(...) and in_box(...) end), "free")
  for b in m:balls(half * box) do test.equal(b.fixed, "", "freed ball " .. b.id) end
  for b in m:balls(-half) do test.equal(b.fixed, "", "ball " .. b.id .. " was never fixed") end
  -- Delete a range: counts, handles and ids.
  local doomed = m:ids(half)
  local h = m:find_ball(doomed[1])
  test.equal(m:delete_balls(half), 50, "delete_balls returns the count")
  test.equal(m:count(), 75)
  test.equal(m:count(half), 0, "none left in the halfspace")
  test.is_true(not h:exists(), "handle of a deleted ball")
  for _, id in ipairs(doomed) do test.equal(m:find_ball(id), nil, "deleted id " .. id) end
  test.equal(m:count(box), expected(function(...) return in_box(...) and not in_half(...) end), "the rest stays")
  test.raises(function() m:delete_balls() end, "give a range")
  test.equal(m:count(), 75, "nothing deleted without a range")
end)

test.case("create_balls: bulk creation, per-ball values, and one bad value creates nothing", function()
  local m = talus.model{}
  local ids = m:create_balls{pos = {0, 0, 0, 1, 0, 0, 2, 0, 0}, radius = {0.1, 0.2, 0.3}, density = 1000, group = "row"}
  test.equal(#ids, 3, "ids returned")
  test.equal(m:count("row"), 3, "in the group")
  for k, id in ipairs(ids) do
    local b = m:find_ball(id)
    test.near(b.radius, 0.1 * k, 1e-15, "radius")
    test.near(b.mass, 1000 * 4 / 3 * math.pi * (0.1 * k) ^ 3, 1e-12, "mass")
    test.equal(b.pos.x, k - 1.0, "position")
  end
  test.is_true(ids[1] < ids[2] and ids[2] < ids[3], "increasing ids")
  test.raises(function() m:create_balls{pos = {5, 0, 0, 6, 0, 0, 7, 0, 0}, radius = {0.1, -0.2, 0.3}} end,
    "ball 2: invalid radius -0.2")
  test.equal(m.ball_count, 3, "a bad radius creates no ball")
  test.raises(function() m:create_balls{pos = {5, 0, 0, 6, 0}, radius = 0.1} end, "not a multiple of 3")
  test.raises(function() m:create_balls{pos = {5, 0, 0, 6, 0, 0}, radius = {0.1}} end, "has 1 values for 2 balls")
  test.raises(function() m:create_balls{pos = {5, 0, 0}, radius = 0.1, density = 0} end, "invalid density 0")
  test.raises(function() m:create_balls{pos = {5, 0, 0 / 0}, radius = 0.1} end, "expected a finite number")
  test.equal(m.ball_count, 3, "failed calls create nothing")
  -- A big one: 1000 balls in one call, then every one is found.
  local pos = {}
  for k = 0, 999 do pos[#pos + 1], pos[#pos + 2], pos[#pos + 3] = k % 10, (k // 10) % 10, k // 100 + 10 end
  local many = m:create_balls{pos = pos, radius = 0.25}
  test.equal(#many, 1000)
  test.equal(m:count(range.box{lo = {-0.5, -0.5, 9.5}, hi = {9.5, 9.5, 19.5}}), 1000, "all in their box")
end)
