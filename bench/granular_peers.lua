-- Benchmark case 1 side by side (issue 7): frictional balls (radii 0.4-0.6 mm) settled in
-- a box, written once to a LAMMPS data file that every code reads; then `steps` steps of
-- Hooke contacts with tangential history and Coulomb friction under gravity, no damping,
-- the same fixed time step, in Talus, LAMMPS (pair gran/hooke/history, fix wall/gran),
-- LIGGGHTS (gran model hooke/stiffness), YADE (ViscElPhys without viscosity) and
-- ESyS-Particle (RotFrictionPrms), at 1 and 2 threads (MPI ranks for LAMMPS and
-- LIGGGHTS, OpenMP threads for YADE, MPI workers for ESyS). Prints particle-steps per
-- second, peak memory per particle, the ratio Talus/peer, and the physics check: the
-- centre-of-mass height and the kinetic energy after the run, which must agree within
-- the stated tolerances so that a faster number is never a different problem.
-- Each code runs `rounds` times at each thread count, interleaved (peers.rounds): the table
-- gives the median rate, and each ratio is the median of the ratios within a round.
--   talus run bench/granular_peers.lua [balls=50000] [steps=10000] [codes=talus,lammps,liggghts,yade,esys] [rounds=3]
local talus = require "talus"
local here = (debug.getinfo(1, "S").source:match("^@(.*)/[^/]*$") or ".")
local pile = dofile(here .. "/pile.lua")
local peers = dofile(here .. "/peers.lua")
local deck_text = peers.deck_text
local p = talus.param_table{ balls = 50000, steps = 10000, codes = "talus,lammps,liggghts,yade,esys", only = "", threads = 1, data = "",
                             dt = 1e-6, rounds = 3 }

local KN, KT, MU, RHO = 1e4, 1e4, 0.5, 2650

local peak_rss_kb = dofile(here .. "/memory.lua")

-- Centre-of-mass height and kinetic energy (translation and rotation) of state arrays.
local function summary(pos, rad, vel, spin)
  local M, zc, ke = 0, 0, 0
  for i = 1, #rad do
    local mass = RHO * 4 / 3 * math.pi * rad[i] ^ 3
    local inertia = 0.4 * mass * rad[i] ^ 2
    M, zc = M + mass, zc + mass * pos[3 * i]
    ke = ke + 0.5 * mass * (vel[3 * i - 2] ^ 2 + vel[3 * i - 1] ^ 2 + vel[3 * i] ^ 2)
      + 0.5 * inertia * (spin[3 * i - 2] ^ 2 + spin[3 * i - 1] ^ 2 + spin[3 * i] ^ 2)
  end
  return zc / M, ke
end

-- One Talus run in this process: prints a RESULT line.
if p.only == "talus" then
  local pos, rad, vel, spin = pile.read_data(p.data)
  local side = pile.side(#rad)
  local m = talus.model{ seed = 1, gravity = { 0, 0, -9.81 }, threads = p.threads, timestep = p.dt }
  m:wall_box{ name = "box", lo = { 0, 0, 0 }, hi = { side, side, 3 * side } }
  m:contact_model{ model = "linear", kn = KN, ks = KT, fric = MU }
  m:create_balls{ pos = pos, radius = rad, density = RHO, damp = 0 }
  m:set("vel", vel); m:set("spin", spin)
  local t0 = talus.clock()
  m:cycle(p.steps)
  local seconds = talus.clock() - t0
  local z, ke = summary(m:get("pos"), m:get("radius"), m:get("vel"), m:get("spin"))
  print(string.format("RESULT talus %d %d %.6g %.0f %.10g %.10g", p.threads, #rad, #rad * p.steps / seconds,
    1024 * peak_rss_kb() / #rad, z, ke))
  return
end

local function lammps_deck(path, data, side, steps, dt)
  local deck = table.concat({
    "# Benchmark case 1 for LAMMPS, written by bench/granular_peers.lua",
    "units si", "atom_style sphere", "boundary f f f", "newton off", "comm_modify vel yes",
    "read_data " .. data,
    "neighbor 2e-4 bin", "neigh_modify delay 0",
    string.format("pair_style gran/hooke/history %g %g 0 0 %g 0", KN, KT, MU), "pair_coeff * *",
    string.format("timestep %.17g", dt),
    "fix move all nve/sphere", "fix down all gravity 9.81 vector 0 0 -1",
    string.format("fix wx all wall/gran hooke/history %g %g 0 0 %g 0 xplane 0 %.17g", KN, KT, MU, side),
    string.format("fix wy all wall/gran hooke/history %g %g 0 0 %g 0 yplane 0 %.17g", KN, KT, MU, side),
    string.format("fix wz all wall/gran hooke/history %g %g 0 0 %g 0 zplane 0 %.17g", KN, KT, MU, 3 * side),
    "compute rot all erotate/sphere", "compute tr all ke", "compute com all com",
    "variable ke equal c_tr+c_rot", "variable zc equal c_com[3]",
    "thermo_style custom step v_zc v_ke", "thermo_modify format float %.10g", string.format("thermo %d", steps),
    string.format("run %d", steps),
  }, "\n") .. "\n"
  require("talus.files").write_atomic(path, deck, "bench")
end

-- LIGGGHTS (a LAMMPS derivative): the same problem with its hooke/stiffness model,
-- whose constants are per type pair, and one wall fix per plane.
local function liggghts_deck(path, data, side, steps, dt)
  local lines = {
    "# Benchmark case 1 for LIGGGHTS, written by bench/granular_peers.lua",
    "atom_style granular", "atom_modify map array", "boundary f f f", "newton off", "communicate single vel yes",
    "units si", "read_data " .. data, "neighbor 2e-4 bin", "neigh_modify delay 0",
    string.format("fix m1 all property/global kn peratomtypepair 1 %g", KN),
    string.format("fix m2 all property/global kt peratomtypepair 1 %g", KT),
    "fix m3 all property/global gamman peratomtypepair 1 0", "fix m4 all property/global gammat peratomtypepair 1 0",
    string.format("fix m5 all property/global coefficientFriction peratomtypepair 1 %g", MU),
    "pair_style gran model hooke/stiffness tangential history", "pair_coeff * *",
    string.format("timestep %.17g", dt), "fix down all gravity 9.81 vector 0 0 -1",
  }
  local planes = { { "xplane", 0 }, { "xplane", side }, { "yplane", 0 }, { "yplane", side }, { "zplane", 0 },
                   { "zplane", 3 * side } }
  for i, pl in ipairs(planes) do
    lines[#lines + 1] = string.format("fix w%d all wall/gran model hooke/stiffness tangential history primitive type 1 %s %.17g",
      i, pl[1], pl[2])
  end
  for _, l in ipairs{ "fix move all nve/sphere", "compute rot all erotate/sphere", "compute tr all ke",
                      "compute com all com", "variable ke equal c_tr+c_rot", "variable zc equal c_com[3]",
                      "thermo_style custom step v_zc v_ke", "thermo_modify format float %.10g",
                      string.format("thermo %d", steps), string.format("run %d", steps) } do
    lines[#lines + 1] = l
  end
  require("talus.files").write_atomic(path, table.concat(lines, "\n") .. "\n", "bench")
end

-- Python lines for the decks of the Python-driven peers: the data file read into
-- atoms[id] = [radius, [x, y, z], [vx, vy, vz, wx, wy, wz]].
local function python_read_data(data)
  return {
    "atoms, section = {}, None",
    "for line in open(" .. string.format("%q", data) .. "):",
    "    w = line.split()",
    "    if line.startswith('Atoms'): section = 'a'",
    "    elif line.startswith('Velocities'): section = 'v'",
    "    elif section and w:",
    "        i = int(w[0]); x = [float(t) for t in w[1:]]",
    "        if section == 'a': atoms[i] = [x[1] / 2, x[3:6], None]",
    "        else: atoms[i][2] = x",
  }
end

-- YADE (Python-driven): the same problem with its ViscElMat/ViscElPhys contacts, whose
-- material kn, ks are springs in series (each body 2 kn, so every pair, walls included, has
-- exactly kn; FrictMat's harmonic mean of E r cannot give walls and grains one kn), no
-- viscosity, Coulomb friction, walls as planes, no numerical damping. The deck reads the
-- shared data file itself and prints a RESULT line like Talus's.
local function yade_deck(path, data, side, steps, dt)
  local deck = deck_text({
    "# Benchmark case 1 for YADE, written by bench/granular_peers.lua",
    "import math, time",
    string.format("K, KT, MU, RHO, SIDE, STEPS = %.17g, %.17g, %.17g, %.17g, %.17g, %d", KN, KT, MU, RHO, side, steps),
    "mat = O.materials.append(ViscElMat(kn=2*K, ks=2*KT, cn=0, cs=0, frictionAngle=math.atan(MU), density=RHO))",
  }, python_read_data(data), {
    "for i in sorted(atoms):",
    "    r, p, v = atoms[i]",
    "    b = O.bodies[O.bodies.append(utils.sphere(p, r, material=mat))]",
    "    b.state.vel = Vector3(*v[0:3]); b.state.angVel = Vector3(*v[3:6])",
    "for axis, lo, hi in ((0, 0, SIDE), (1, 0, SIDE), (2, 0, 3 * SIDE)):",
    "    O.bodies.append(utils.wall(lo, axis=axis, sense=1, material=mat))",
    "    O.bodies.append(utils.wall(hi, axis=axis, sense=-1, material=mat))",
    "O.engines = [ForceResetter(), InsertionSortCollider([Bo1_Sphere_Aabb(), Bo1_Wall_Aabb()]),",
    "  InteractionLoop([Ig2_Sphere_Sphere_ScGeom(), Ig2_Wall_Sphere_ScGeom()], [Ip2_ViscElMat_ViscElMat_ViscElPhys()],",
    "                  [Law2_ScGeom_ViscElPhys_Basic()]),",
    "  NewtonIntegrator(damping=0, gravity=(0, 0, -9.81))]",
    string.format("O.dt = %.17g", dt),
    "t0 = time.time(); O.run(STEPS, True); seconds = time.time() - t0",
    "M = zc = ke = 0",
    "for b in O.bodies:",
    "    if not isinstance(b.shape, Sphere): continue",
    "    r = b.shape.radius; m = RHO * 4 / 3 * math.pi * r ** 3",
    "    M += m; zc += m * b.state.pos[2]",
    "    ke += 0.5 * m * b.state.vel.squaredNorm() + 0.5 * 0.4 * m * r * r * b.state.angVel.squaredNorm()",
    "print('RESULT yade %d %.6g %.10g %.10g' % (len(atoms), len(atoms) * STEPS / seconds, zc / M, ke))",
  })
  require("talus.files").write_atomic(path, deck, "bench")
end

-- ESyS-Particle: rotational spheres with RotFrictionPrms (unscaled spring constants kn,
-- ks, static = dynamic friction 0.5), the nearest it has to Hooke with history. Its walls
-- (NRotElasticWallPrms) differ: frictionless, and their stiffness grows with the ball
-- (normalK pi r, measured on single balls), so normalK = kn / (pi r_mean) gives kn at the
-- mean radius and +-20 % over the radii. A master process and `workers` MPI workers, the
-- domain cut along x between them.
local function esys_deck(path, data, side, steps, dt, workers)
  local deck = deck_text({
    "# Benchmark case 1 for ESyS-Particle, written by bench/granular_peers.lua",
    "import math, time",
    "from esys.lsm import *",
    "from esys.lsm.util import Vec3, BoundingBox",
    string.format("K, KT, MU, RHO, SIDE, STEPS, DT, WORKERS = %.17g, %.17g, %.17g, %.17g, %.17g, %d, %.17g, %d",
      KN, KT, MU, RHO, side, steps, dt, workers),
  }, python_read_data(data), {
    "rmax = max(a[0] for a in atoms.values()); rmean = sum(a[0] for a in atoms.values()) / len(atoms)",
    "sim = LsmMpi(numWorkerProcesses=WORKERS, mpiDimList=[WORKERS, 1, 1])",
    "sim.initNeighbourSearch(particleType='RotSphere', gridSpacing=2.5 * rmax, verletDist=2e-4)",
    "sim.setNumTimeSteps(STEPS)",
    "sim.setTimeStepSize(DT)",
    "sim.setSpatialDomain(BoundingBox(Vec3(-1e-3, -1e-3, -1e-3), Vec3(SIDE + 1e-3, SIDE + 1e-3, 3 * SIDE + 1e-3)))",
    "# one batch (createParticle per ball takes minutes for 50,000), then the density and velocities",
    "from esys.lsm.geometry import SimpleSphere",
    "sim.createParticles([SimpleSphere(id=i, centre=Vec3(*a[1]), radius=a[0]) for i, a in sorted(atoms.items())])",
    "sim.setParticleDensity(tag=0, mask=-1, Density=RHO)",
    "for i, a in atoms.items():",
    "    sim.setParticleVelocity(i, Vec3(*a[2][0:3])); sim.setParticleAngularVelocity(i, Vec3(*a[2][3:6]))",
    "sim.createInteractionGroup(GravityPrms(name='gravity', acceleration=Vec3(0, 0, -9.81)))",
    "sim.createInteractionGroup(RotFrictionPrms(name='friction', normalK=K, dynamicMu=MU, staticMu=MU, shearK=KT,",
    "                                           scaling=False))",
    "for name, posn, normal in (('x0', (0, 0, 0), (1, 0, 0)), ('x1', (SIDE, 0, 0), (-1, 0, 0)),",
    "                           ('y0', (0, 0, 0), (0, 1, 0)), ('y1', (0, SIDE, 0), (0, -1, 0)),",
    "                           ('z0', (0, 0, 0), (0, 0, 1)), ('z1', (0, 0, 3 * SIDE), (0, 0, -1))):",
    "    sim.createWall(name=name, posn=Vec3(*posn), normal=Vec3(*normal))",
    "    sim.createInteractionGroup(NRotElasticWallPrms(name=name + '-contact', wallName=name, normalK=K / (math.pi * rmean)))",
    "# step by step: run() ends the workers, so the state could not be read afterwards",
    "t0 = time.time()",
    "for _ in range(STEPS): sim.runTimeStep()",
    "seconds = time.time() - t0",
    "M = zc = ke = 0",
    "for b in sim.getParticleList():",
    "    r = b.getRadius(); m = b.getMass(); v = b.getVelocity(); w = b.getAngularVelocity()",
    "    assert abs(m / (RHO * 4 / 3 * math.pi * r ** 3) - 1) < 1e-9, 'mass %g of a ball of radius %g' % (m, r)",
    "    M += m; zc += m * b.getPosn()[2]",
    "    ke += 0.5 * m * (v[0] ** 2 + v[1] ** 2 + v[2] ** 2) + 0.5 * 0.4 * m * r * r * (w[0] ** 2 + w[1] ** 2 + w[2] ** 2)",
    "print('RESULT esys %d %.6g %.10g %.10g' % (len(atoms), len(atoms) * STEPS / seconds, zc / M, ke))",
    "sim.exit()",
  })
  require("talus.files").write_atomic(path, deck, "bench")
end

-- Runs a Python-driven peer's deck: rate, bytes per particle, COM z, KE.
local function run_deck(code, command, processes, n)
  local rate, bytes, v = peers.run_deck(code, command, processes, n)
  return rate, bytes, v[1], v[2]
end

-- Runs a LAMMPS-family code (`exe`: lmp or liggghts) on `threads` MPI ranks; both print
-- their loop time and the thermo line of the last step.
local function run_mpi(exe, deck, threads, n, steps)
  local cmd = string.format("env OMP_NUM_THREADS=1 mpirun --allow-run-as-root --oversubscribe -np %d %s -log none -in %s 2>&1",
    threads, exe, deck)
  local out = io.popen("/usr/bin/time -f 'MAXRSS %M' " .. cmd .. " 2>&1"):read("a")
  local loop = tonumber(out:match("Loop time of (%S+)"))
  if not loop then error("bench: " .. exe .. " failed:\n" .. out) end
  local last
  for line in out:gmatch("[^\n]+") do
    local s, z, ke = line:match("^%s*(%d+)%s+(%S+)%s+(%S+)%s*$")
    if s and tonumber(s) == steps then last = { tonumber(z), tonumber(ke) } end
  end
  local rss = tonumber(out:match("MAXRSS (%d+)")) or 0
  -- time reports the largest rank's resident set; each rank holds its share of the balls
  return n * steps / loop, 1024 * rss * threads / n, last[1], last[2]
end

local has = peers.has

-- The comparison
os.execute("mkdir -p bench/results")
local data = string.format("bench/results/granular_%d.data", p.balls)
if not io.open(data) then
  print("building the shared starting state: " .. data)
  pile.make_data(data, p.balls)
end
local n = #select(2, pile.read_data(data))
local side = pile.side(n)
local function run(code, threads)
  if code == "talus" then
    local rate, bytes, v = peers.run_talus(talus.executable, "bench/granular_peers.lua",
      string.format("data=%s steps=%d dt=%.17g", data, p.steps, p.dt), threads)
    return rate, bytes, { v[1], v[2] }
  elseif code == "lammps" or code == "liggghts" then
    local exe = code == "lammps" and "lmp" or "liggghts"
    if not has(exe) then error("bench: " .. exe .. " not found (make bench installs it)") end
    local deck = "bench/results/granular_" .. code .. ".in"
    local write = code == "lammps" and lammps_deck or liggghts_deck
    write(deck, data, side, p.steps, p.dt)
    local rate, bytes, z, ke = run_mpi(exe, deck, threads, n, p.steps)
    return rate, bytes, { z, ke }
  elseif code == "yade" then
    if not has("yade") then error("bench: yade not found (make bench installs it)") end
    local deck = "bench/results/granular_yade.py"
    yade_deck(deck, data, side, p.steps, p.dt)
    -- YADE: OpenMP threads in one process
    local rate, bytes, z, ke = run_deck("yade", string.format("yade -n -j %d -x %s", threads, deck), 1, n)
    return rate, bytes, { z, ke }
  elseif code == "esys" then
    if not has("esysparticle") then error("bench: esysparticle not found (make bench installs esys-particle)") end
    local deck = "bench/results/granular_esys.py"
    esys_deck(deck, data, side, p.steps, p.dt, threads)
    -- ESyS-Particle: a master and `threads` MPI workers
    local rate, bytes, z, ke = run_deck("esys", string.format(
      "mpirun --allow-run-as-root --oversubscribe --mca mpi_yield_when_idle 1 -np %d esysparticle %s", threads + 1, deck),
      threads + 1, n)
    return rate, bytes, { z, ke }
  end
  error("bench: unknown code '" .. code .. "' (talus, lammps, liggghts, yade, esys)")
end
local rows = peers.rounds(p.rounds, p.codes, run, function(row, rate, bytes, v)
  print(string.format("%-7s threads %d  %.3g particle-steps/s  %.0f B/particle  COM z %.6g m  KE %.4g J", row.code,
    row.threads, rate, bytes, v[1], v[2]))
end)
for _, r in ipairs(rows) do r.z, r.ke = r.values[1], r.values[2] end
peers.print_rates(rows, p.rounds)
-- ratios and the physics check against Talus at the same thread count
local z0, ke0 = summary(pile.read_data(data))
print(string.format("start: COM z %.6g m, KE %.4g J", z0, ke0))
local ok = true
for _, r in ipairs(rows) do
  if r.code ~= "talus" then
    for _, t in ipairs(rows) do
      if t.code == "talus" and t.threads == r.threads then
        local dz = math.abs(t.z - r.z) / math.abs(z0)
        local dke = math.abs(t.ke - r.ke) / math.max(t.ke, r.ke, 1e-300)
        local agree = dz < 1e-3 and dke < 0.2
        ok = ok and agree
        print(string.format("Talus/%s at %d: %.2f x; COM z differs by %.2g (tolerance 1e-3), KE by %.2g (0.2): %s",
          r.code, r.threads, peers.ratio(t, r), dz, dke, agree and "same physics" or "PHYSICS DIFFERS"))
      end
    end
  end
end
local date, commit, machine = peers.stamp()
local lines = { "date,commit,machine,code,case,threads,balls,steps,rounds,particle_steps_per_s,"
                .. "best_particle_steps_per_s,peak_bytes_per_particle,com_z,ke" }
for _, r in ipairs(rows) do
  lines[#lines + 1] = string.format("%s,%s,%s,%s,granular,%d,%d,%d,%d,%.6g,%.6g,%.0f,%.10g,%.10g", date, commit, machine,
    r.code, r.threads, n, p.steps, p.rounds, r.rate, r.best, r.bytes, r.z, r.ke)
end
local path = peers.results_path("granular-peers-" .. n)
require("talus.files").write_atomic(path, table.concat(lines, "\n") .. "\n", "bench")
print("results: " .. path)
if not ok then error("bench: the codes do not compute the same physics", 0) end
