-- The pile of benchmark case 1, shared by bench/run.lua, bench/granular_peers.lua and
-- bench/scaling.lua (bench/bonded_peers.lua reads its data files with pile.read_data):
-- n frictional balls (radii uniform in 0.4-0.6 mm, density 2650) dropped from a grid
-- into a box (solid fraction 0.45 of its lower third), settled with damping (pile.settle
-- returns the box side: the box is side x side x 3 side); and the data file that carries
-- it to every code.
local pile = {}

function pile.side(n) return (n * (4 / 3 * math.pi * 0.5e-3 ^ 3) / 0.45) ^ (1 / 3) end

function pile.settle(m, n)
  local side = pile.side(n)
  m:wall_box{ name = "box", lo = { 0, 0, 0 }, hi = { side, side, 3 * side } }
  m:contact_model{ model = "linear", kn = 1e4, ks = 1e4, fric = 0.5, dp_nratio = 0.1 }
  local per = math.floor(side / 1.25e-3)
  local pos, rad = {}, {}
  local k = 0
  while #rad < n do
    for j = 0, per - 1 do for i = 0, per - 1 do
      if #rad < n then
        pos[#pos + 1] = (i + 0.5) * side / per; pos[#pos + 1] = (j + 0.5) * side / per
        pos[#pos + 1] = (k + 0.5) * 1.25e-3
        rad[#rad + 1] = m:random(0.4e-3, 0.6e-3)
      end
    end end
    k = k + 1
  end
  m:create_balls{ pos = pos, radius = rad, density = 2650, damp = 0.3 }
  m:solve{ ratio = 1e-2, max_ratio = 1, steps = 20000 }
  return side
end

-- The data file: LAMMPS's atom_style sphere (id type diameter density x y z), with
-- velocities and spins, all in SI units.
function pile.write_data(path, m, side)
  local pos, rad, vel, spin = m:get("pos"), m:get("radius"), m:get("vel"), m:get("spin")
  local lines = { "Talus benchmark case 1: settled frictional balls", "", string.format("%d atoms", #rad), "1 atom types",
    string.format("%.17g %.17g xlo xhi", -1e-3, side + 1e-3), string.format("%.17g %.17g ylo yhi", -1e-3, side + 1e-3),
    string.format("%.17g %.17g zlo zhi", -1e-3, 3 * side + 1e-3), "", "Atoms # sphere", "" }
  for i = 1, #rad do
    lines[#lines + 1] = string.format("%d 1 %.17g %.17g %.17g %.17g %.17g", i, 2 * rad[i], 2650, pos[3 * i - 2],
      pos[3 * i - 1], pos[3 * i])
  end
  lines[#lines + 1] = ""
  lines[#lines + 1] = "Velocities"
  lines[#lines + 1] = ""
  for i = 1, #rad do
    lines[#lines + 1] = string.format("%d %.17g %.17g %.17g %.17g %.17g %.17g", i, vel[3 * i - 2], vel[3 * i - 1],
      vel[3 * i], spin[3 * i - 2], spin[3 * i - 1], spin[3 * i])
  end
  require("talus.files").write_atomic(path, table.concat(lines, "\n") .. "\n", "bench")
end

-- Reads a data file (this one, or case 2's, whose Bonds section is counted): positions,
-- radii, velocities, spins (empty without a Velocities section) and the bond count.
function pile.read_data(path)
  local f = assert(io.open(path))
  local section, pos, rad, vel, spin, bonds = nil, {}, {}, {}, {}, 0
  for line in f:lines() do
    if line:match("^Atoms") then section = "atoms"
    elseif line:match("^Velocities") then section = "vel"
    elseif line:match("^Bonds") then section = "bonds"
    elseif section == "bonds" then
      if line:match("%S") then bonds = bonds + 1 end
    elseif section and line:match("%S") then
      local v = {}
      for x in line:gmatch("%S+") do v[#v + 1] = tonumber(x) end
      local i = math.tointeger(v[1])
      if section == "atoms" then
        rad[i] = v[3] / 2
        pos[3 * i - 2], pos[3 * i - 1], pos[3 * i] = v[5], v[6], v[7]
      else
        vel[3 * i - 2], vel[3 * i - 1], vel[3 * i] = v[2], v[3], v[4]
        spin[3 * i - 2], spin[3 * i - 1], spin[3 * i] = v[5], v[6], v[7]
      end
    end
  end
  f:close()
  return pos, rad, vel, spin, bonds
end

-- The shared starting state: pile.settle's pile of n balls, written to `path`.
function pile.make_data(path, n)
  local m = require("talus").model{ seed = 1, gravity = { 0, 0, -9.81 } }
  pile.write_data(path, m, pile.settle(m, n))
end

return pile
