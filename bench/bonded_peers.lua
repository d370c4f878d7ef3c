-- Benchmark case 2 side by side (issue 7): a bonded cylinder compressed between platens,
-- in Talus (linearpbond), YADE (CohFrictPhys with moments) and ESyS-Particle (RotBond), at
-- 1 and 2 threads (OpenMP threads for YADE, MPI workers for ESyS). The sample is an FCC
-- lattice of equal balls (radius 0.5 mm) cut to a cylinder of height twice its diameter,
-- every touching pair bonded by an elastic, unbreakable beam with the same normal, shear,
-- bending and twisting stiffness in every code (a parallel bond with pb_kn = 1e12 Pa/m,
-- pb_ks = 4e11 Pa/m, radius multiplier 1). Why a lattice: touching bonds are force-free
-- at the start whatever each code takes as the bond's rest length, and equal radii make
-- each code's stiffness formula map exactly, so the codes solve the same problem and the
-- run checks it (platen forces and kinetic energy must agree). Two frictionless platens
-- (linear, the bond's normal stiffness per contact) close at 0.01 m/s each, no gravity,
-- no damping, a fixed time step of 1e-7 s. docs/performance.md says what differs.
-- Each code runs `rounds` times at each thread count, interleaved (peers.rounds): the table
-- gives the median rate, and each ratio is the median of the ratios within a round.
--   talus run bench/bonded_peers.lua [balls=50000] [steps=10000] [codes=talus,yade,esys] [rounds=3]
local talus = require "talus"
local here = (debug.getinfo(1, "S").source:match("^@(.*)/[^/]*$") or ".")
local peers = dofile(here .. "/peers.lua")
local pile = dofile(here .. "/pile.lua")
local peak_rss_kb = dofile(here .. "/memory.lua")
local p = talus.param_table{ balls = 50000, steps = 10000, codes = "talus,yade,esys", only = "", threads = 1,
                             data = "", rounds = 3 }
if math.type(p.steps) ~= "integer" or p.steps < 1 then error("bench: steps must be a whole number >= 1", 0) end

local R, RHO, DT, V = 0.5e-3, 2650, 1e-7, 0.01
local PB_KN, PB_KS = 1e12, 4e11                      -- per area (Pa/m)
local AREA, I = math.pi * R ^ 2, math.pi * R ^ 4 / 4  -- bond area and moment of area (J = 2 I)
local KN, KS, KB, KT = PB_KN * AREA, PB_KS * AREA, PB_KN * I, PB_KS * 2 * I

-- The sample: FCC sites (a/2)(i, j, k) with i + j + k even (a = 2 sqrt(2) R, so nearest
-- neighbours touch) of a cylinder of radius Rc and height 2 Rc, Rc chosen for about n
-- balls (FCC solid fraction 0.7405); bonds between the 12 nearest neighbours, found by their integer offsets.
local function make_data(path, n)
  local h = math.sqrt(2) * R                        -- a / 2
  local rc = R + (n * (4 / 3) * R ^ 3 / (2 * 0.7405)) ^ (1 / 3)  -- centres fill a cylinder R smaller
  local span, layers = math.floor((rc - R) / h), math.floor((2 * rc - 2 * R) / h)
  local sites, index = {}, {}
  local function key(i, j, k) return (i + span) + (2 * span + 1) * ((j + span) + (2 * span + 1) * k) end
  for k = 0, layers do for j = -span, span do for i = -span, span do
    if (i + j + k) % 2 == 0 and (i * h) ^ 2 + (j * h) ^ 2 <= (rc - R) ^ 2 then
      sites[#sites + 1] = { i, j, k }
      index[key(i, j, k)] = #sites
    end
  end end end
  local lines = { "Talus benchmark case 2: bonded FCC cylinder", "", string.format("%d atoms", #sites), "BONDS",
    "1 atom types",
    string.format("%.17g %.17g xlo xhi", -rc, rc), string.format("%.17g %.17g ylo yhi", -rc, rc),
    string.format("%.17g %.17g zlo zhi", -R, layers * h + R), "", "Atoms # sphere", "" }
  for s, q in ipairs(sites) do
    lines[#lines + 1] = string.format("%d 1 %.17g %.17g %.17g %.17g %.17g", s, 2 * R, RHO, q[1] * h, q[2] * h, q[3] * h)
  end
  lines[#lines + 1] = ""; lines[#lines + 1] = "Bonds"; lines[#lines + 1] = ""
  local nb = 0
  local offsets = {}
  for _, d in ipairs{ { 1, 1, 0 }, { 1, -1, 0 }, { 1, 0, 1 }, { 1, 0, -1 }, { 0, 1, 1 }, { 0, 1, -1 } } do
    offsets[#offsets + 1] = d
    offsets[#offsets + 1] = { -d[1], -d[2], -d[3] }
  end
  for s, q in ipairs(sites) do
    for _, d in ipairs(offsets) do
      local i, j, k = q[1] + d[1], q[2] + d[2], q[3] + d[3]
      local t = k >= 0 and k <= layers and math.abs(i) <= span and math.abs(j) <= span and index[key(i, j, k)]
      if t and t > s then
        nb = nb + 1
        lines[#lines + 1] = string.format("%d 1 %d %d", nb, s, t)
      end
    end
  end
  lines[4] = string.format("%d bonds", nb)
  require("talus.files").write_atomic(path, table.concat(lines, "\n") .. "\n", "bench")
end

-- the data file's positions, radii and bond count (case 1's reader)
local function read_data(path)
  local pos, rad, _, _, bonds = pile.read_data(path)
  return pos, rad, bonds
end

-- One Talus run in this process: prints a RESULT line.
if p.only == "talus" then
  local pos, rad, nb = read_data(p.data)
  local zmin, zmax, far = math.huge, -math.huge, 0
  for i = 1, #rad do
    zmin, zmax = math.min(zmin, pos[3 * i]), math.max(zmax, pos[3 * i])
    far = math.max(far, math.abs(pos[3 * i - 2]), math.abs(pos[3 * i - 1]))
  end
  local m = talus.model{ seed = 1, timestep = DT, threads = p.threads }
  m:create_balls{ pos = pos, radius = rad, density = RHO, damp = 0 }
  -- the bond alone: no linear part (kn = ks = 0), so compression and tension see the same beam
  m:contact_rule{ name = "bond", type = "ball-ball", model = "linearpbond", gap = 1e-9 * R, kn = 0, ks = 0,
                  pb_kn = PB_KN, pb_ks = PB_KS, pb_ten = 1e30, pb_coh = 1e30 }
  m:contact_rule{ name = "platen", type = "ball-facet", model = "linear", kn = KN, ks = 0, fric = 0 }
  local size = 4 * (far + R)
  local bottom = m:wall_plane{ name = "bottom", normal = { 0, 0, 1 }, size = size, origin = { 0, 0, zmin - R } }
  local top = m:wall_plane{ name = "top", normal = { 0, 0, -1 }, size = size, origin = { 0, 0, zmax + R } }
  m:update_forces()
  local bonded = m:bond{ gap = { -math.huge, 1e-9 * R }, type = "ball-ball" }
  if bonded ~= nb then error(string.format("bench: Talus bonded %d pairs, the file lists %d", bonded, nb)) end
  bottom.velocity, top.velocity = { 0, 0, V }, { 0, 0, -V }
  -- Talus moves a wall before the step's forces, the peers after theirs: the same motion,
  -- but the platen forces a peer reports last are those of Talus one step earlier
  local t0 = talus.clock()
  m:cycle(p.steps - 1)
  local f_top, f_bottom = math.abs(top.force[3]), math.abs(bottom.force[3])
  m:cycle(1)
  local seconds = talus.clock() - t0
  -- (and the forces of the last step: how much one step changes them, the physics check's scale)
  print(string.format("RESULT talus %d %d %.6g %.0f %.10g %.10g %.10g %.10g %.10g", p.threads, #rad,
    #rad * p.steps / seconds, 1024 * peak_rss_kb() / #rad, f_top, f_bottom, m.energy.kinetic,
    math.abs(top.force[3]), math.abs(bottom.force[3])))
  return
end

-- The Python lines that read the data file into atoms[id] = (radius, density, (x, y, z))
-- and bonds = [(i, j), ...], and check that the balls are equal (the stiffness mappings
-- below rely on it).
local function python_read(data, steps)
  return {
    "import math, time",
    string.format("DATA, STEPS, DT, V = %q, %d, %.17g, %.17g", data, steps, DT, V),
    string.format("KN, KS, KB, KT = %.17g, %.17g, %.17g, %.17g", KN, KS, KB, KT),
    "atoms, bonds, section = {}, [], None",
    "for line in open(DATA):",
    "    w = line.split()",
    "    if line.startswith('Atoms'): section = 'a'",
    "    elif line.startswith('Bonds'): section = 'b'",
    "    elif section == 'a' and w: atoms[int(w[0])] = (float(w[2]) / 2, float(w[3]), tuple(float(t) for t in w[4:7]))",
    "    elif section == 'b' and w: bonds.append((int(w[2]), int(w[3])))",
    "R = atoms[min(atoms)][0]; RHO = atoms[min(atoms)][1]",
    "assert all(abs(a[0] / R - 1) < 1e-12 and a[1] == RHO for a in atoms.values()), 'the mappings assume equal balls'",
  }
end

-- YADE: CohFrictMat/CohFrictPhys with the moment law. For equal radii r its formulas
-- (Ip2_CohFrictMat_CohFrictMat_CohFrictPhys) give kn = E r, ks = poisson E r,
-- kr = r^2 ks alphaKr, ktw = r^2 ks alphaKtw; cohesion 1e30 and not fragile: unbreakable.
-- Bonds are created for exactly the listed pairs (createInteraction with cohesion on new
-- contacts, switched off before the run). Platens are walls moving at +-V; a wall-sphere
-- contact takes the sphere's radius for both sides, so the platen material with the same
-- young gives kn = Kn, and poisson 0 no shear.
local function yade_deck(path, data, steps)
  local deck = peers.deck_text({ "# Benchmark case 2 for YADE, written by bench/bonded_peers.lua" },
    python_read(data, steps), {
    "grain = O.materials.append(CohFrictMat(young=KN / R, poisson=KS / KN, frictionAngle=0, density=RHO,",
    "    isCohesive=True, momentRotationLaw=True, alphaKr=KB / (R * R * KS), alphaKtw=KT / (R * R * KS),",
    "    etaRoll=-1, etaTwist=-1, normalCohesion=1e30, shearCohesion=1e30, fragile=False))",
    "platen = O.materials.append(CohFrictMat(young=KN / R, poisson=0, frictionAngle=0, density=RHO, isCohesive=False,",
    "    momentRotationLaw=False))",
    "ids = {i: O.bodies.append(utils.sphere(atoms[i][2], atoms[i][0], material=grain)) for i in sorted(atoms)}",
    "zmin = min(a[2][2] for a in atoms.values()); zmax = max(a[2][2] for a in atoms.values())",
    "bot = O.bodies.append(utils.wall(zmin - R, axis=2, sense=1, material=platen))",
    "top = O.bodies.append(utils.wall(zmax + R, axis=2, sense=-1, material=platen))",
    "O.bodies[bot].state.vel = Vector3(0, 0, V); O.bodies[top].state.vel = Vector3(0, 0, -V)",
    "ip2 = Ip2_CohFrictMat_CohFrictMat_CohFrictPhys(setCohesionOnNewContacts=True)",
    "O.engines = [ForceResetter(), InsertionSortCollider([Bo1_Sphere_Aabb(), Bo1_Wall_Aabb()]),",
    "  InteractionLoop([Ig2_Sphere_Sphere_ScGeom6D(), Ig2_Wall_Sphere_ScGeom()], [ip2],",
    "    [Law2_ScGeom6D_CohFrictPhys_CohesionMoment(useIncrementalForm=False, always_use_moment_law=False),",
    "     Law2_ScGeom_FrictPhys_CundallStrack()]),",
    "  NewtonIntegrator(damping=0, gravity=(0, 0, 0))]",
    "O.dt = DT",
    "for i, j in bonds: utils.createInteraction(ids[i], ids[j])",
    "ip2.setCohesionOnNewContacts = False",
    "cohesive = sum(1 for I in O.interactions if isinstance(I.phys, CohFrictPhys) and not I.phys.cohesionBroken)",
    "assert cohesive == len(bonds), 'cohesive interactions %d, bonds %d' % (cohesive, len(bonds))",
    "t0 = time.time(); O.run(STEPS, True); seconds = time.time() - t0",
    "ke = 0",
    "for i in ids.values():",
    "    b = O.bodies[i]; m = b.state.mass",
    "    ke += 0.5 * m * b.state.vel.squaredNorm() + 0.5 * 0.4 * m * R * R * b.state.angVel.squaredNorm()",
    "print('RESULT yade %d %.6g %.10g %.10g %.10g' % (len(atoms), len(atoms) * STEPS / seconds,",
    "    abs(O.forces.f(top)[2]), abs(O.forces.f(bot)[2]), ke))",
  })
  require("talus.files").write_atomic(path, deck, "bench")
end

-- ESyS-Particle: RotSphere particles with RotBondPrms, scaling off (the constants are the
-- springs themselves: normalK, shearK, torsionK; its bending moment is half bendingK times
-- the bending angle, hence 2 Kb), connections for exactly the listed pairs; platens are
-- walls moved by V dt after each step (its wall stiffness is normalK times 3.141592654 r,
-- divided out). A master and `workers` MPI workers, the domain cut along z.
local function esys_deck(path, data, steps, workers)
  local deck = peers.deck_text({
    "# Benchmark case 2 for ESyS-Particle, written by bench/bonded_peers.lua",
    "from esys.lsm import *",
    "from esys.lsm.util import Vec3, BoundingBox",
    "from esys.lsm.geometry import SimpleSphere, TaggedIdConnection",
  }, python_read(data, steps), {
    string.format("WORKERS = %d", workers),
    "lo = [min(a[2][d] for a in atoms.values()) - R for d in range(3)]",
    "hi = [max(a[2][d] for a in atoms.values()) + R for d in range(3)]",
    "sim = LsmMpi(numWorkerProcesses=WORKERS, mpiDimList=[1, 1, WORKERS])",
    "sim.initNeighbourSearch(particleType='RotSphere', gridSpacing=2.5 * R, verletDist=0.2 * R)",
    "sim.setNumTimeSteps(STEPS)",
    "sim.setTimeStepSize(DT)",
    "sim.setSpatialDomain(BoundingBox(Vec3(*[x - 4 * R for x in lo]), Vec3(*[x + 4 * R for x in hi])))",
    "sim.createParticles([SimpleSphere(id=i, centre=Vec3(*a[2]), radius=a[0]) for i, a in sorted(atoms.items())])",
    "sim.setParticleDensity(tag=0, mask=-1, Density=RHO)",
    "sim.createConnections([TaggedIdConnection(i, j, 1) for i, j in bonds])",
    "sim.createInteractionGroup(RotBondPrms(name='bonds', normalK=KN, shearK=KS, torsionK=KT, bendingK=2 * KB,",
    "    normalBrkForce=1e30, shearBrkForce=1e30, torsionBrkForce=1e30, bendingBrkForce=1e30, tag=1, scaling=False))",
    "for name, z, n in (('bottom', lo[2], 1.0), ('top', hi[2], -1.0)):",
    "    sim.createWall(name=name, posn=Vec3(0, 0, z), normal=Vec3(0, 0, n))",
    "    sim.createInteractionGroup(NRotElasticWallPrms(name=name + '-contact', wallName=name,",
    "                                                   normalK=KN / (3.141592654 * R)))",
    "up, down = Vec3(0, 0, V * DT), Vec3(0, 0, -V * DT)",
    "t0 = time.time()",
    "for _ in range(STEPS):",
    "    sim.runTimeStep(); sim.moveWallBy('bottom', up); sim.moveWallBy('top', down)",
    "seconds = time.time() - t0",
    "ke = 0",
    "for b in sim.getParticleList():",
    "    m = b.getMass(); v = b.getVelocity(); w = b.getAngularVelocity()",
    "    ke += 0.5 * m * (v[0] ** 2 + v[1] ** 2 + v[2] ** 2) + 0.5 * 0.4 * m * R * R * (w[0] ** 2 + w[1] ** 2 + w[2] ** 2)",
    "print('RESULT esys %d %.6g %.10g %.10g %.10g' % (len(atoms), len(atoms) * STEPS / seconds,",
    "    abs(sim.getWallForce('top')[2]), abs(sim.getWallForce('bottom')[2]), ke))",
    "sim.exit()",
  })
  require("talus.files").write_atomic(path, deck, "bench")
end

-- The comparison
os.execute("mkdir -p bench/results")
local data = p.data ~= "" and p.data or string.format("bench/results/bonded_%d.data", p.balls)
local existing = io.open(data)
if existing then
  existing:close()
else
  print("building the shared sample: " .. data)
  make_data(data, p.balls)
end
local _, rad, nb = read_data(data)
local n = #rad
print(string.format("%d balls, %d bonds, %d steps", n, nb, p.steps))
local function run(code, threads)
  if code == "talus" then
    return peers.run_talus(talus.executable, "bench/bonded_peers.lua", string.format("data=%s steps=%d", data, p.steps),
      threads)
  elseif code == "yade" then
    if not peers.has("yade") then error("bench: yade not found (make bench installs it)") end
    local deck = "bench/results/bonded_yade.py"
    yade_deck(deck, data, p.steps)
    return peers.run_deck("yade", string.format("yade -n -j %d -x %s", threads, deck), 1, n)
  elseif code == "esys" then
    if not peers.has("esysparticle") then error("bench: esysparticle not found (make bench installs esys-particle)") end
    local deck = "bench/results/bonded_esys.py"
    esys_deck(deck, data, p.steps, threads)
    return peers.run_deck("esys", string.format(
      "mpirun --allow-run-as-root --oversubscribe --mca mpi_yield_when_idle 1 -np %d esysparticle %s", threads + 1,
      deck), threads + 1, n)
  end
  error("bench: unknown code '" .. code .. "' (talus, yade, esys)")
end
local rows = peers.rounds(p.rounds, p.codes, run, function(row, rate, bytes, v)
  print(string.format("%-6s threads %d  %.3g particle-steps/s  %.0f B/particle  platens %.8g / %.8g N  KE %.6g J",
    row.code, row.threads, rate, bytes, v[1], v[2], v[3]))
end)
for _, r in ipairs(rows) do r.top, r.bottom, r.ke = r.values[1], r.values[2], r.values[3] end
-- The platen forces must agree within what one step of loading changes them (where in its
-- step a code applies a wall's motion is a fraction of a step: ESyS's own two platens
-- differ by 2e-4 after 400 steps, 1/400 of the force being one step's growth), and at
-- least to 1e-4 (about one step's change after 10,000 steps).
local function force_tolerance(t)
  return math.max(1e-4, math.abs(t.values[4] - t.top) / t.top, math.abs(t.values[5] - t.bottom) / t.bottom)
end
peers.print_rates(rows, p.rounds)
-- ratios and the physics check against Talus at the same thread count
local ok = true
for _, r in ipairs(rows) do
  if r.code ~= "talus" then
    for _, t in ipairs(rows) do
      if t.code == "talus" and t.threads == r.threads then
        local df = math.max(math.abs(t.top - r.top) / t.top, math.abs(t.bottom - r.bottom) / t.bottom)
        local dke = math.abs(t.ke - r.ke) / math.max(t.ke, r.ke, 1e-300)
        local tol = force_tolerance(t)
        local agree = df < tol and dke < 1e-2
        ok = ok and agree
        print(string.format("Talus/%s at %d: %.2f x; platen forces differ by %.2g (tolerance %.2g, one step's change), "
          .. "KE by %.2g (1e-2): %s", r.code, r.threads, peers.ratio(t, r), df, tol, dke,
          agree and "same physics" or "PHYSICS DIFFERS"))
      end
    end
  end
end
local date, commit, machine = peers.stamp()
local lines = { "date,commit,machine,code,case,threads,balls,bonds,steps,rounds,particle_steps_per_s,"
                .. "best_particle_steps_per_s,peak_bytes_per_particle,platen_top_n,platen_bottom_n,ke" }
for _, r in ipairs(rows) do
  lines[#lines + 1] = string.format("%s,%s,%s,%s,bonded,%d,%d,%d,%d,%d,%.6g,%.6g,%.0f,%.10g,%.10g,%.10g", date, commit,
    machine, r.code, r.threads, n, nb, p.steps, p.rounds, r.rate, r.best, r.bytes, r.top, r.bottom, r.ke)
end
local path = peers.results_path("bonded-peers-" .. n)
require("talus.files").write_atomic(path, table.concat(lines, "\n") .. "\n", "bench")
print("results: " .. path)
if not ok then error("bench: the codes do not compute the same physics", 0) end
