-- Writes docs/lua-reference.md, the reference of every Lua function, object, method and
-- property, from the declarations the C++ bindings export as require("talus")._docs, plus
-- the parts of the library written in Lua (listed below, and checked to be complete).
--
--   talus run stdlib/talus/docgen.lua out=docs/lua-reference.md     write the reference
--   talus run stdlib/talus/docgen.lua check=docs/lua-reference.md   fail if it is stale
--   talus run stdlib/talus/docgen.lua                               print it
--
-- As a module (require "talus.docgen") it returns { generate = function() -> text }.
local talus = require "talus"
local test = require "talus.test"

local docs = talus._docs
local REGEN = "build/talus run stdlib/talus/docgen.lua out=docs/lua-reference.md"

-- ---------------------------------------------------------------- the Lua-side library
-- What stdlib/talus/init.lua and test.lua define; not in _docs because it is not C++.
local stdlib = {
  { name = "vec", signature = "talus.vec(x, y, z) -> vec  or  talus.vec{x, y, z} -> vec",
    doc = "A vector: a table {x, y, z} with v.x, v.y, v.z, arithmetic and the methods below. "
      .. "Every vector the engine returns is one; any table {x, y, z} is accepted as input." },
  { name = "out", signature = "talus.out([name]) -> path",
    doc = "The path of a file in the output directory (talus.out_dir), which is created if missing; "
      .. "without a name, the directory itself." },
  { name = "param_table", signature = "talus.param_table{name = default, ...} -> table",
    doc = "The scenario's parameters: each default, replaced by name=value from the command line "
      .. "(of the same type; a number given for a text parameter is taken as its text, so threads=2 where the default is \"1,2\"). A command-line name that is not in the table is an error listing the known ones." },
  { name = "help", signature = "talus.help([x])",
    doc = "Prints help: with no argument, everything there is; with an object, function, contact model name "
      .. "(\"linear\"), property (\"ball.radius\", \"linear.kn\") or method (\"model.cycle\"), its entry." },
  { name = "help_text", signature = "talus.help_text([x]) -> string", doc = "The text talus.help prints." },
  { name = "repr", signature = "talus.repr(value) -> string",
    doc = "A readable one-line form of any value (tables shown to three levels, ten items each); the REPL prints with it." },
  { name = "gauge", signature = "talus.gauge.sensors(m, {point, ...} [, range]) / talus.gauge.grid(m, lo, hi, {nx, ny, nz} [, range])",
    doc = "Sensor balls and gauge grains: the balls nearest to points or to a regular grid. On the result g: "
      .. "g:ball(i), g:position(i) (in a periodic domain the image nearest its start), g:displacement(i) (since "
      .. "placing), g:axial_strain(i, j) ((L - L0)/L0, tension positive), "
      .. "and for grids g:grid_strain(axis) (first to last row along axis 1, 2 or 3, averaged) and "
      .. "g:volumetric_strain(). g:state() is the gauge as plain numbers (ids, initial positions) for a checkpoint; "
      .. "talus.gauge.from_state(m, state) makes the same gauge on m (a restored copy)." },
  { name = "genesis", signature = "talus.genesis.vessel{model, shape, ...} / talus.genesis.pack{model, vessel, psd, pressure, ...} / talus.genesis.pressure(m, vessel) / talus.genesis.vessel_in(m, vessel)",
    doc = "Material genesis by grain scaling: a vessel of frictionless walls (shape \"cylinder\": radius, height, base; "
      .. "\"box\": lo, hi; \"hollow_cylinder\": inner_radius, outer_radius, height; modulus gives the wall contact "
      .. "stiffness; or \"periodic\": lo, hi, no walls, the model's domain becomes a periodic cell and the region the "
      .. "whole cell), then pack: a cloud at cloud_porosity (0.35) drawn by volume from psd:sample_volume, frictionless "
      .. "rearrangement, and uniform radius scaling (Newton steps with the affine pressure stiffness, at most 3 %) "
      .. "until the isotropic pressure in the vessel's measurement region is within tolerance (0.05) of pressure and the "
      .. "mean force ratio below ratio (1e-3); each equilibrium is an m:solve with method (\"fire\", its time step growing to "
      .. "fire_dt, 2, times the automatic one; or \"damping\" with damp 0.7) capped at max_steps (1000 per mean grain diameter across the vessel, at least 20000), with "
      .. "density_scaling (true: while packing, each grain's density is "
      .. "rho (r_max / r)^2, so all share the largest grain's time step; restored afterwards); optional removal of floaters (min_contacts); log (true: a line per equilibrium). Returns {balls, pressure, "
      .. "converged, iterations, scale, porosity, coordination, steps, history}. "
      .. "talus.genesis.finalise{model, vessel, bond = {model = ..., properties}, gap | gap_ratio, slit, gapped, "
      .. "gapped_gap, scatter = {{property, uniform | sd}, ...}, new_contacts = {model = ..., properties}, release = true, "
      .. "record = {...}} installs the bond "
      .. "model at grain-grain contacts within the installation gap, draws slit and gapped fractions from the model's "
      .. "generator, scatters strengths, gives grain-grain contacts that form later new_contacts' model (default: the "
      .. "bond model, unbonded), releases the vessel, re-equilibrates (until the mean force ratio is below "
      .. "ratio, 1e-4, or the stress in the vessel's region has settled below settled (1e-3) times the packing "
      .. "pressure; at most steps, 50000) and records the recipe with m:meta; returns {contacts, bonded, slit, gapped, installation_gap, equilibrium}. "
      .. "vessel_in(m, vessel) is the vessel as it is in m, a copy of its model restored from a checkpoint (same "
      .. "geometry and region, m's walls of group \"vessel\"), so a packing saved once can be finalised again." },
  { name = "lab", signature = "talus.lab.brazilian_strength(P, D, t) / fit_mohr_coulomb({{s3, s1}, ...}) / "
      .. "fit_hoek_brown({{s3, s1}, ...}) / modulus(strain, stress [, {at, width}]) / poisson(axial, lateral, stress) / line_fit(xs, ys)",
    doc = "Lab-test analysis, compression positive: the Brazilian strength 2P/(pi D t); the Mohr-Coulomb envelope "
      .. "from peak stresses (line s1 = q + k s3: phi = asin((k-1)/(k+1)), c = q (1 - sin phi)/(2 cos phi); returns "
      .. "cohesion, friction_angle in degrees, ucs, slope, r2); Hoek-Brown m_i for intact rock ((s1 - s3)^2 linear "
      .. "in s3; returns m_i, ucs, r2); Young's modulus as the tangent around 50 % of the peak and the secant to it "
      .. "(returns tangent, secant, peak, peak_strain); Poisson's ratio as minus the slope of lateral against axial "
      .. "strain over the same window." },
  { name = "lab tests", signature = "talus.lab.ucs{model, [platen = {emod}], ...} / talus.lab.triaxial{model, confining, [platen], ...} / "
      .. "talus.lab.envelope{model, confining = {...}, [platen], ...} / "
      .. "talus.lab.brazilian{model, [platen], ...} / "
      .. "talus.lab.direct_tension{model, ...} / talus.lab.quasi_static{model, run, rate}",
    doc = "Virtual lab tests on the balls of group (\"grains\"), compression positive except direct tension. The "
      .. "platens' contacts are linear and frictionless, of modulus platen.emod (default: the sample's bond modulus "
      .. "as genesis records it, m:meta genesis.bond.fj_emod or pb_emod; kratio, fric). ucs: "
      .. "platens tangent to the farthest grains along z, closing at rate (axial strain per second, 0.1) after a "
      .. "ramp, records every `every` (20) steps, stops after the peak below stop (0.7) times it or at max_strain "
      .. "(0.05); E and nu are slopes over window ({0.4, 0.6}: between these fractions of the peak); "
      .. "returns {ucs, E, E_secant, nu, peak_strain, modulus = {sphere, gauge, platen}, poisson = {sphere, "
      .. "gauge}, window, cracks = {total, tension, shear}, curve, stopped, steps, area, files}. triaxial: a membrane of fine "
      .. "balls (membrane = {radius, emod}) pushed towards the axis with confining times each ball's share of the "
      .. "lateral area (or confinement = \"walls\": rigid servo walls, walls = {count, emod}), platens servoed to a "
      .. "hydrostatic state (settle_steps, 20000), then axial loading as ucs; "
      .. "adds confining, deviator_peak, confining_measured, settled. ucs, triaxial (with the membrane), brazilian and "
      .. "direct_tension take checkpoint = path and checkpoint_every (seconds, 600): resumable from the last save; "
      .. "talus.lab.kept(path, run) keeps run()'s result in a file and reads it back on a later call. envelope{model | sample, confining = {...}, "
      .. "platen, tension, checkpoint = prefix}: UCS and confined tests from one stored sample, Mohr-Coulomb and Hoek-Brown fits, UCS/T. "
      .. "brazilian: a disc (disc_axis "
      .. "\"z\") squeezed along axis (\"x\"); returns {strength = 2P/(pi D t), peak_load, diameter, thickness, "
      .. "cracks, curve}. The post-peak stop waits for min_cracks (1) cracks; progress = n prints every n records. direct_tension: grip layers (grip thick, 1.5 grain diameters) pulled apart; the stress of a "
      .. "central measurement sphere; returns {strength, cracks, curve}. With out = prefix each writes prefix.csv, "
      .. "prefix.png (gnuplot) and prefix.txt. quasi_static reruns run(model, rate) at half the rate from a "
      .. "checkpoint of the sample and returns {peak, peak_half, change, passed} (change < tolerance, 0.02)." },
  { name = "bentheimer", signature = "talus.bentheimer.sample{model, cf, vessel = {...} [, pressure, emod, kratio, gap_ratio, "
      .. "slit, scatter, bond, new_contacts, record, log, fire_dt]} -> pack, finalise / .pack{model, cf, vessel [, pressure, emod, "
      .. "kratio, log, fire_dt]} -> pack, vessel / .bond{model, vessel, cf [, pressure, gap_ratio, slit, scatter, bond, "
      .. "new_contacts, record, log]} -> finalise / .lab / .fnl3d_a / .fnl3d_a_new_contacts / .fnl3d_a_results[cf]",
    doc = "The thesis's rock: lab values (Table 4-2), the thesis's FNL3D-A results per coarsening factor (Table 4-6) "
      .. "and flat-joint micro-properties (Table A-2); sample builds a flat-jointed sample from the built-in "
      .. "Bentheimer curve by grain scaling and finalise (bond replaces FNL3D-A properties; contacts that form "
      .. "later get new_contacts, by default the table's linear group); pack and bond are its two halves, so a "
      .. "calibration packs once and bonds a restored copy per trial (genesis.vessel_in)." },
  { name = "calibrate", signature = "talus.calibrate.run{params = {{name, lo, hi, start}, ...}, targets = {macro = value}, "
      .. "evaluate = function(params) -> macros [, weights, stages, cache, method, rtol, max_evals, xtol, ftol, log]} / "
      .. "talus.calibrate.sweep(values, run) / talus.calibrate.extrapolate(rows [, at = 1])",
    doc = "Calibration (thesis 4.3.3): finds micro-properties whose macro-properties (from evaluate) meet the targets, "
      .. "stage by stage (each stage {params, targets} moves only its parameters, from where the last left them), by "
      .. "secant least squares on the weighted log(macro / target) (method = 'least_squares', the default: a stage "
      .. "ends when its targets are met to rtol) or by bounded Nelder-Mead on the weighted sum of squared relative "
      .. "misfits ('nelder_mead'); every trial is cached in the cache file "
      .. "(written atomically after each), so a stopped calibration run again replays its trials from the cache "
      .. "and goes on. Returns {params, macros, misfit, runs, cached, stages}. sweep runs run(v) for each value and "
      .. "returns {{v, macros}, ...}; extrapolate fits each macro-property linearly in v and returns {macro = {value "
      .. "at `at`, slope, r2}} (the thesis's extrapolation to CF 1). See [calibration.md](calibration.md)." },
  { name = "optimize", signature = "talus.optimize.nelder_mead(f, start, lo, hi [, {step, xtol, ftol, max_evals}]) -> {x, f, evals, converged} / "
      .. "talus.optimize.least_squares(residuals, start, lo, hi [, {rtol, xtol, max_evals, fd_step, max_step, jacobian}]) -> "
      .. "{x, f, r, evals, converged, jacobian}",
    doc = "Bounded minimisation without derivatives, deterministic (the same function gives the same trial points). "
      .. "nelder_mead minimises f(x) (x a list of numbers) within lo <= x <= hi: Nelder-Mead in variables mapped onto "
      .. "the bounds by x = lo + (hi - lo)(1 + sin y)/2. least_squares minimises the sum of squares of the list "
      .. "residuals(x) within 0 < lo <= x <= hi: Levenberg-Marquardt in log x with a forward-difference Jacobian "
      .. "(fd_step in log x, 0.1, less where a bound leaves less room) kept up to date by Broyden's update, one "
      .. "evaluation per iteration; a coordinate on a bound the descent pushes against is held there; stops when every "
      .. "|r_i| <= rtol (1e-3) or no step within the bounds moves any log x_i by xtol (1e-6) (converged), when a "
      .. "damped step cannot move or the linear solve fails (not converged), or after max_evals (50); steps of at most "
      .. "max_step in log x (log 2); jacobian (d r_i / d log x_j) starts it, nil columns found by differences, and the "
      .. "returned one has nil in columns never measured. x is the best point tried. See [calibration.md](calibration.md)." },
  { name = "psd", signature = "talus.psd.curve{...} / .bins{...} / .from_csv(path) / .lognormal{...} / .bentheimer([opts])",
    doc = "Particle-size distributions (cumulative volume passing against diameter): coarsening, replacing or "
      .. "dropping fines, sampling by volume, expected grain counts; see [talus.psd](#particle-size-distributions-taluspsd)." },
}
local stdlib_values = {
  { name = "params", doc = "The name=value pairs of `talus run FILE name=value ...`: numbers, true/false or strings." },
  { name = "script", doc = "The path of the running script (\"\" in the REPL)." },
  { name = "out_dir", doc = "The output directory: `--out DIR`, default \"out\". Assign to it to change where talus.out points." },
  { name = "executable", doc = "The path of the running talus command." },
}
local vec_ops = {
  { "v.x, v.y, v.z", "The components (also v[1], v[2], v[3])." },
  { "v + w, v - w, -v", "Sum, difference, negation." },
  { "v * s, s * v, v * w", "Scaling by a number; with two vectors, the component-wise product." },
  { "v / s", "Division by a number." },
  { "v == w", "Component-wise equality." },
  { "v:norm()", "Length." },
  { "v:dot(w)", "Dot product." },
  { "v:cross(w)", "Cross product (a vector)." },
  { "v:unit()", "v divided by its length." },
  { "tostring(v)", "\"{x, y, z}\" with 6 significant digits." },
}
local test_functions = {
  { name = "case", signature = "test.case(name, function() ... end)",
    doc = "Declares a test case; `talus test FILE` runs each and prints ok or FAIL with the message." },
  { name = "near", signature = "test.near(a, b [, tol = 1e-9, what])",
    doc = "Fails unless |a - b| <= tol * |b| (absolute when b is 0)." },
  { name = "equal", signature = "test.equal(a, b [, what])", doc = "Fails unless a == b." },
  { name = "is_true", signature = "test.is_true(v [, what])", doc = "Fails unless v is true (not nil or false)." },
  { name = "raises", signature = "test.raises(function() ... end, text) -> message",
    doc = "Fails unless the function raises an error whose message contains text (plain)." },
  { name = "out_dir", signature = "test.out_dir(tag) -> path",
    doc = "A directory for a test's files: $TALUS_TEST_OUT/tag (make test points it into the build tree), else "
      .. "a fresh name under the system's temporary directory; created if missing." },
  { name = "run_file", signature = "test.run_file(path) -> passed, failed",
    doc = "Runs a test file's cases (what `talus test` does for each file)." },
}
-- talus.psd (stdlib/talus/psd.lua): its functions, values and the methods of a PSD.
local psd_functions = {
  { name = "curve", signature = "talus.psd.curve{diameters = {d1, ..., dm}, passing = {P1, ..., Pm}} -> psd",
    doc = "A measured cumulative curve: diameters in metres, ascending (two equal ones make a step: grains of that one "
      .. "size), cumulative percent passing by volume (= mass), 0..100, non-decreasing. Between points the curve is "
      .. "linear in log(d). It is taken between its end points: passing is rescaled so the first point is 0 % and the "
      .. "last 100 %. Bad input is an error naming the entry (\"passing[3] = 120 is outside 0..100\")." },
  { name = "bins", signature = "talus.psd.bins{diameters = {d0, d1, ..., dn}, fractions = {f1, ..., fn}} -> psd",
    doc = "Size bins: bin i holds the volume fraction f_i between d_{i-1} and d_i, spread uniformly in log(d); the "
      .. "fractions are normalised (any non-negative numbers)." },
  { name = "from_csv", signature = "talus.psd.from_csv(path) -> psd",
    doc = "A curve from a file of two columns, diameter_m and passing_percent (comma, semicolon, tab or space "
      .. "separated; one header line, blank lines and # comments allowed). Errors name the file and line." },
  { name = "lognormal", signature = "talus.psd.lognormal{median, sigma, d_min, d_max [, points = 64]} -> psd",
    doc = "A volume log-normal in diameter (ln d normal with mean ln(median) and standard deviation sigma), "
      .. "truncated to [d_min, d_max], renormalised and tabulated at `points` diameters evenly spaced in log(d)." },
  { name = "bentheimer", signature = "talus.psd.bentheimer([{replace_fines = true}]) -> psd",
    doc = "The built-in Bentheimer sandstone curve: lognormal{median = 0.252 mm, sigma = 0.16, d_min = 18 um, "
      .. "d_max = 500 um} with its finest 8 % (the grains below 0.2 mm) replaced by 0.2 mm grains, as the thesis did; "
      .. "{replace_fines = false} gives the curve before the replacement. Packed, it fills the 1.5 in x 3 in core "
      .. "with the grains of the thesis's Table 4-5 (258,000 at CF 3, 33,000 at CF 6, to within 2.3 %); "
      .. "docs/genesis.md says how it was made." },
  { name = "is_psd", signature = "talus.psd.is_psd(x) -> boolean", doc = "Whether x is a PSD." },
}
local psd_values = {
  { name = "bentheimer_packed_porosity", doc = "0.38: the porosity at which expected_count of bentheimer() predicts the grains of a sample packed by genesis.pack (cloud porosity 0.35, floaters removed), and the thesis's Table 4-5 (the rock itself: 0.21-0.23, Al-Yaseri et al. 2014)." },
}
local psd_internal = { _methods = "the method table of PSD objects" }
local psd_methods = {
  { name = "coarsen", signature = "psd:coarsen(cf) -> psd",
    doc = "Every diameter multiplied by the coarsening factor cf > 0: the same shape, mean sizes times cf, counts times cf^-3." },
  { name = "replace_fines", signature = "psd:replace_fines(fraction, diameter) -> psd",
    doc = "The finest `fraction` (0..1) of the volume replaced by the same volume of grains of one diameter "
      .. "(thesis: replace_fines(0.08, 0.2e-3)); the rest of the curve is unchanged." },
  { name = "drop_fines", signature = "psd:drop_fines(fraction) -> psd",
    doc = "The finest `fraction` of the volume removed and the rest renormalised (the common practice of ignoring the finest 5 %)." },
  { name = "passing", signature = "psd:passing(d [, weight = \"volume\"]) -> fraction",
    doc = "The fraction (0..1) of the volume in grains of diameter <= d, linear in log(d) between points; "
      .. "with weight \"number\", the fraction of the number of grains." },
  { name = "quantile", signature = "psd:quantile(p) -> d",
    doc = "The inverse of passing by volume: the smallest diameter with passing(d) >= p, p in [0, 1]." },
  { name = "d50", signature = "psd:d50() -> d", doc = "The median diameter by volume, quantile(0.5)." },
  { name = "range", signature = "psd:range() -> d_min, d_max", doc = "The finest and coarsest diameters." },
  { name = "points", signature = "psd:points() -> diameters, passing",
    doc = "Copies of the curve's points: diameters in metres and cumulative percent passing." },
  { name = "mean_volume", signature = "psd:mean_volume() -> m^3",
    doc = "The expected volume of one grain: the mean of the number distribution (number density = volume density / d^3)." },
  { name = "mean_diameter", signature = "psd:mean_diameter([weight = \"number\"]) -> d",
    doc = "The mean diameter over grains (\"number\") or over volume (\"volume\")." },
  { name = "expected_count", signature = "psd:expected_count(vessel_volume, porosity) -> count",
    doc = "(1 - porosity) * vessel_volume / mean_volume(): the number of grains a vessel will hold, known before generating." },
  { name = "sample", signature = "psd:sample(n, uniform) -> {r1, ..., rn}",
    doc = "n radii drawn from the number distribution; uniform() returns numbers in [0, 1), e.g. function() return m:random() end." },
  { name = "sample_volume", signature = "psd:sample_volume(volume, uniform [, max_count = 2e7]) -> radii, total_volume",
    doc = "Radii drawn one at a time from the number distribution until their sphere volume reaches `volume` (m^3 of "
      .. "solid), so the volume follows the curve (as PFC's ball distribute does); the same uniform sequence gives the "
      .. "same radii. An error when more than max_count grains would be needed (a units check)." },
  { name = "write_csv", signature = "psd:write_csv(path) -> path",
    doc = "Writes the points as diameter_m,passing_percent with a header, which from_csv reads back exactly." },
  { name = "describe", signature = "psd:describe() -> string",
    doc = "A one-line summary: range, steps, d10, d50, d90, mean diameters and mean grain volume (also tostring(psd))." },
}

-- Fields of the talus table that are plumbing, not API.
local internal = {
  _docs = "the declarations this page is generated from",
  vec_metatable = "the metatable of vectors",
  range_metatable = "the metatable of ranges",
}

-- Every field of the talus and talus.test tables must be documented somewhere here.
local function check_complete()
  local known = { range = true }
  for _, f in ipairs(docs.functions) do known[f.name] = true end
  for _, f in ipairs(stdlib) do known[f.name] = true end
  for _, f in ipairs(stdlib_values) do known[f.name] = true end
  for k in pairs(internal) do known[k] = true end
  local missing = {}
  for k in pairs(talus) do
    if not known[k] then missing[#missing + 1] = "talus." .. tostring(k) end
  end
  local pknown = {}
  for _, f in ipairs(psd_functions) do pknown[f.name] = true end
  for _, f in ipairs(psd_values) do pknown[f.name] = true end
  for k in pairs(psd_internal) do pknown[k] = true end
  for k in pairs(talus.psd) do
    if not pknown[k] then missing[#missing + 1] = "talus.psd." .. tostring(k) end
  end
  local mknown = {}
  for _, f in ipairs(psd_methods) do mknown[f.name] = true end
  for k in pairs(talus.psd._methods) do
    if not mknown[k] and not tostring(k):match("^__") then missing[#missing + 1] = "psd:" .. tostring(k) end
  end
  local tknown = { _cases = true }
  for _, f in ipairs(test_functions) do tknown[f.name] = true end
  for k in pairs(test) do
    if not tknown[k] then missing[#missing + 1] = "test." .. tostring(k) end
  end
  if #missing > 0 then
    table.sort(missing)
    error("docgen: " .. table.concat(missing, ", ") .. " not documented: add an entry to the lists in "
      .. "stdlib/talus/docgen.lua (functions written in C++ are documented in their binding table)", 0)
  end
end

-- ---------------------------------------------------------------- Markdown
local function cell(s) return (tostring(s):gsub("|", "\\|"):gsub("\n", " ")) end
local function num(x)
  if x == math.huge then return "inf" elseif x == -math.huge then return "-inf" end
  return string.format("%g", x)
end

local function generate()
  check_complete()
  local out = {}
  local function w(s) out[#out + 1] = s or "" end
  local function entry(signature, doc) w("- `" .. signature .. "`  \n  " .. doc) end

  w("# Lua reference")
  w()
  w("Generated by `" .. REGEN .. "` from the declarations in the C++")
  w("bindings (`lua/bind_*.cpp`) and the Lua library (`stdlib/talus/`); do not edit by hand")
  w("(`make test` fails while it is out of date). [getting-started.md](getting-started.md) is the")
  w("tutorial and [lua.md](lua.md) the guide; in the REPL, `help(x)` prints the entry of x.")
  w()
  w("Every script starts with `local talus = require \"talus\"`. Units are SI. In signatures,")
  w("`[...]` marks optional arguments or options (with their defaults), `m` is a model, and")
  w("`f{...}` is Lua's call with one table argument (options by name).")
  w()
  w("- [Module functions](#module-functions)")
  w("- [Vectors](#vectors)")
  w("- [Ranges](#ranges)")
  local tnames = {}
  for _, t in ipairs(docs.types) do tnames[#tnames + 1] = "[" .. t.name .. "](#" .. t.name .. ")" end
  w("- [Objects](#objects): " .. table.concat(tnames, ", "))
  w("- [Contact models](#contact-models)")
  w("- [Particle-size distributions: talus.psd](#particle-size-distributions-taluspsd)")
  w("- [Tests: talus.test](#tests-talustest)")
  w()

  w("## Module functions")
  w()
  for _, f in ipairs(docs.functions) do entry(f.signature, f.doc) end
  for _, f in ipairs(stdlib) do entry(f.signature, f.doc) end
  w()
  w("Values of the run:")
  w()
  for _, v in ipairs(stdlib_values) do entry("talus." .. v.name, v.doc) end
  w()

  w("## Vectors")
  w()
  w("`talus.vec(x, y, z)` makes one; positions, velocities and forces read from the engine are")
  w("vectors. Wherever a vector is expected, a plain table `{x, y, z}` will do.")
  w()
  w("| expression | value |")
  w("|---|---|")
  for _, op in ipairs(vec_ops) do w("| `" .. cell(op[1]) .. "` | " .. cell(op[2]) .. " |") end
  w()

  w("## Ranges")
  w()
  w("A range selects balls by the position of their centre, by group or by a Lua test. Methods")
  w("that take `[range]` accept a range, a group name (a string), or nothing (every ball).")
  w()
  for _, f in ipairs(docs.range) do entry(f.signature, f.doc) end
  w()

  w("## Objects")
  w()
  w("Objects are handles: a ball, wall or contact handle names its object by id, so it stays")
  w("valid while the model changes, and using it after the object was deleted is an error.")
  w("Read a property with `obj.name`, set a writable one with `obj.name = value`, call a method")
  w("with `obj:name(...)`. A misspelt name is an error with close matches.")
  for _, t in ipairs(docs.types) do
    w()
    w("### " .. t.name)
    w()
    w(t.doc)
    if #t.properties > 0 then
      w()
      w("| property | unit | access | meaning |")
      w("|---|---|---|---|")
      for _, p in ipairs(t.properties) do
        w(string.format("| `%s` | %s | %s | %s |", cell(p.name), cell(p.unit), cell(p.access), cell(p.doc)))
      end
    end
    if t.name == "snapshots" and #t.properties == 0 then  -- not declared in the bindings (yet)
      w()
      w("| property | unit | access | meaning |")
      w("|---|---|---|---|")
      w("| `count` | - | read-only | Number of snapshots written. |")
      w("| `xdmf` | - | read-only | Path of the .xdmf index to open in ParaView. |")
    end
    if t.name == "contact" then
      w()
      w("The contact model's own fields (below, and in [contact-models.md](contact-models.md)) read")
      w("by name too, e.g. `c.kn` or `c.fn`; its properties can be set (`c.fric = 0.3`), checked")
      w("against their range.")
    end
    if #t.methods > 0 then
      w()
      w("Methods:")
      w()
      for _, m in ipairs(t.methods) do entry(m.signature, m.doc) end
    end
  end
  w()

  w("## Contact models")
  w()
  w("Properties are set with `m:contact_model{model = name, <property> = value, ...}` (the")
  w("default for new contacts) or `m:contact_rule{...}` (by group); a property left out takes")
  w("its default or is inherited from the pieces' attributes. State variables are read-only.")
  w("[contact-models.md](contact-models.md) gives the inheritance rules; `help(\"linear\")` prints")
  w("a model's fields in the REPL.")
  for _, cm in ipairs(docs.contact_models) do
    w()
    w("### `" .. cm.name .. "`")
    w()
    w(cm.doc)
    w()
    w("| field | unit | kind | access | default | range | meaning |")
    w("|---|---|---|---|---|---|---|")
    for _, f in ipairs(cm.fields) do
      local kind = f.kind == "integer" and "whole number" or f.kind
      local access, def, range = "read-only state", "", ""
      if f.property then
        access, def, range = "property", num(f.default), "[" .. num(f.lo) .. ", " .. num(f.hi) .. "]"
      end
      w(string.format("| `%s` | %s | %s | %s | %s | %s | %s |", cell(f.name), cell(f.unit), kind, access,
        def, range, cell(f.doc)))
    end
  end
  w()

  w("## Particle-size distributions: talus.psd")
  w()
  w("A PSD is a cumulative curve of volume passing against diameter (metres), linear in log(d)")
  w("between its points; every method returns a new PSD. [genesis.md](genesis.md) explains them")
  w("with examples and how the Bentheimer curve was made.")
  w()
  for _, f in ipairs(psd_functions) do entry(f.signature, f.doc) end
  for _, v in ipairs(psd_values) do entry("talus.psd." .. v.name, v.doc) end
  w()
  w("Methods of a PSD:")
  w()
  for _, f in ipairs(psd_methods) do entry(f.signature, f.doc) end
  w()

  w("## Tests: talus.test")
  w()
  w("`local test = require \"talus.test\"` in a file run by `talus test FILE...`.")
  w()
  for _, f in ipairs(test_functions) do entry(f.signature, f.doc) end
  return table.concat(out, "\n") .. "\n"
end

-- ---------------------------------------------------------------- files
local function read(path)
  local f = io.open(path, "rb")
  if not f then return nil end
  local s = f:read("a")
  f:close()
  return s
end

local function write_atomic(path, text) require("talus.files").write_atomic(path, text, "docgen") end

local function first_difference(a, b)
  local n = 1
  for i = 1, math.min(#a, #b) do
    local ca = a:sub(i, i)
    if ca ~= b:sub(i, i) then return n end
    if ca == "\n" then n = n + 1 end
  end
  return n
end

local function main(params)
  for k in pairs(params) do
    if k ~= "out" and k ~= "check" then
      error("docgen: unknown parameter '" .. tostring(k) .. "' (use out=PATH or check=PATH)", 0)
    end
  end
  if params.out and params.check then error("docgen: give out=PATH or check=PATH, not both", 0) end
  local text = generate()
  if params.check then
    local path = tostring(params.check)
    local old = read(path)
    if old == nil then
      error(path .. " is missing; generate it with " .. REGEN, 0)
    elseif old ~= text then
      error(string.format("%s is out of date; regenerate with %s (first difference at line %d)",
        path, REGEN, first_difference(old, text)), 0)
    end
    print(path .. " is up to date")
  elseif params.out then
    write_atomic(tostring(params.out), text)
    print("wrote " .. tostring(params.out))
  else
    io.write(text)
  end
end

local args = ...
if type(args) == "table" then main(args) end
return { generate = generate }
