-- The thesis's rock: Bentheimer sandstone. Its lab properties (thesis Table 4-2), the
-- thesis's numerical FNL3D-A results at each coarsening factor (Table 4-6) and its
-- micro-properties (Appendix 1, Table A-2), and a builder for flat-jointed samples of it
-- from the built-in grain-size curve, used by the scenarios.
local psd = require "talus.psd"
local genesis = require "talus.genesis"
local options = require "talus.options"
local clock = require("talus.core").clock

local bentheimer = {}

-- Table 4-2 (compression positive; Pa, degrees).
bentheimer.lab = { ucs = 39.7e6, E = 14.85e9, nu = 0.24, cohesion = 9.24e6, T = 2.37e6, ucs_t = 16.8,
                   friction_angle = 39.2, E_confined = { [3.4e6] = 16.5e9, [6.8e6] = 18.4e9, [9.3e6] = 20.7e9 } }

-- Table 4-6, FNL3D-A at each CF: ucs, E, nu, T, phi (degrees), c. (The thesis's table
-- heads its last two columns "C, phi" but lists the friction angle first: 41.8 is phi.)
bentheimer.fnl3d_a_results = {
  [1.4] = { ucs = 44.48e6, E = 13.34e9, nu = 0.22, T = 2.17e6, friction_angle = 41.8, cohesion = 9.51e6 },
  [2] = { ucs = 41.65e6, E = 14.68e9, nu = 0.23, T = 2.21e6, friction_angle = 42.4, cohesion = 8.91e6 },
  [3] = { ucs = 39.3e6, E = 14.9e9, nu = 0.23, T = 2.34e6, friction_angle = 42.8, cohesion = 8.58e6 },
  [4] = { ucs = 37.03e6, E = 15.4e9, nu = 0.193, T = 2.36e6, friction_angle = 43.16, cohesion = 8.02e6 },
  [5] = { ucs = 32.9e6, E = 16.5e9, nu = 0.15, T = 2.44e6, friction_angle = 44.58, cohesion = 6.88e6 },
  [6] = { ucs = 31.64e6, E = 16.3e9, nu = 0.14, T = 2.47e6, friction_angle = 44.62, cohesion = 6.6e6 },
}

-- Table A-2, FNL3D-A: flat joints of 1 x 3 elements (the grains' linear group: emod
-- 15 GPa, kratio 2.5, friction 0.5). Installation gap: the thesis's text has "all of the
-- particles within 0.35 D_min are bonded" (0.07 CF mm, D_min = 0.2 CF mm), the table "Gap
-- 0.035*CF" (no unit; 0.35 R_min if in mm). bentheimer.bond takes the text's (measured at CF
-- 6 with FNL3D-A: UCS 29.7 MPa, initial E 13.6 GPa, nu 0.14 against the thesis's 31.6, 16.3,
-- 0.14; the table's read in mm gave 21.8, 10.8, 0.15; docs/lab.md).
bentheimer.fnl3d_a = { fj_emod = 15e9, fj_kratio = 2.5, fj_nr = 1, fj_nal = 3, fj_ten = 2.08e6, fj_coh = 24.1e6,
                       fj_fa = 0, fj_fric = 0.1 }
-- Table A-2's linear group: the grain-grain contacts that form after bonding ("Existing
-- Contacts: FJM, New Contacts: Linear Contact Model", thesis chapter 5). The table also lists
-- dp_nratio 0.7 next to these, with no group; left out here.
bentheimer.fnl3d_a_new_contacts = { model = "linear", emod = 15e9, kratio = 2.5, fric = 0.5 }

-- Packs a Bentheimer sample in model `model` (the first half of bentheimer.sample): vessel
-- (the options of genesis.vessel without model and modulus), cf, pressure (1e5), emod and
-- kratio of the packing (15e9, 2.5), log, fire_dt (genesis.pack's). Returns the pack result
-- (with .time) and the vessel.
local PACK_OPTIONS = { "model", "vessel", "cf", "pressure", "emod", "kratio", "log", "fire_dt" }
function bentheimer.pack(t)
  local fn = "bentheimer.pack"
  options.check(t, fn, PACK_OPTIONS)
  local m, cf = options.need(t, "model", fn), options.need(t, "cf", fn)
  local emod = t.emod or 15e9
  local vo = { model = m, modulus = emod }
  for k, v in pairs(options.need(t, "vessel", fn)) do vo[k] = v end
  local v = genesis.vessel(vo)
  local curve = psd.bentheimer():coarsen(cf)
  local say = t.log and print or function() end
  say(string.format("CF %g: expecting about %d grains", cf,
    math.floor(curve:expected_count(v.volume, psd.bentheimer_packed_porosity) + 0.5)))
  local t0 = clock()
  local pack = genesis.pack{ model = m, vessel = v, psd = curve, pressure = t.pressure or 1e5, emod = emod,
                             kratio = t.kratio or 2.5, min_contacts = 3, log = t.log, fire_dt = t.fire_dt }
  pack.time = clock() - t0
  say(string.format("packed %d grains to %.4g Pa (%s, %d scalings) in %.1f s; porosity %.3f, coordination %.2f",
    pack.balls, pack.pressure, pack.converged and "converged" or "NOT converged", pack.iterations, pack.time,
    pack.porosity, pack.coordination))
  return pack, v
end

-- Bonds a packed Bentheimer sample with FNL3D-A's flat joints (the second half of
-- bentheimer.sample): model, vessel (from bentheimer.pack, or genesis.vessel_in for a
-- restored copy), cf and pressure (recorded), gap_ratio (0.7, times the smallest grain
-- radius: 0.35 D_min, 0.07 CF mm for the Bentheimer curve), slit (0), scatter (0:
-- FNL3D-A's strengths are uniform; the thesis's samples C and D have +-20 % on fj_ten and
-- fj_coh: scatter = 0.2), bond (properties replacing FNL3D-A's), new_contacts (the model of contacts
-- that form later: FNL3D-A's linear group), record (more metadata), log. Returns the
-- finalise result (with .time).
local BOND_OPTIONS = { "model", "vessel", "cf", "pressure", "gap_ratio", "slit", "scatter", "bond", "new_contacts",
                       "record", "log" }
function bentheimer.bond(t)
  local fn = "bentheimer.bond"
  options.check(t, fn, BOND_OPTIONS)
  local m, v, cf = options.need(t, "model", fn), options.need(t, "vessel", fn), options.need(t, "cf", fn)
  local bond = { model = "flatjoint" }
  for k, x in pairs(bentheimer.fnl3d_a) do bond[k] = x end
  for k, x in pairs(t.bond or {}) do bond[k] = x end
  local s = t.scatter or 0
  local record = { sample = "Bentheimer", ["sample.cf"] = cf, ["sample.pressure"] = t.pressure or 1e5 }
  for k, x in pairs(t.record or {}) do record[k] = x end
  local t0 = clock()
  local fin = genesis.finalise{ model = m, vessel = v, gap_ratio = t.gap_ratio or 0.7, slit = t.slit or 0, bond = bond,
    scatter = s > 0 and { { property = "fj_ten", uniform = s }, { property = "fj_coh", uniform = s } } or nil,
    new_contacts = t.new_contacts or bentheimer.fnl3d_a_new_contacts, record = record }
  fin.time = clock() - t0
  if t.log then print(string.format("bonded %d joints (%d slit) in %.1f s", fin.bonded, fin.slit, fin.time)) end
  return fin
end

-- Builds a flat-jointed Bentheimer sample: bentheimer.pack, then bentheimer.bond, with the
-- options of both. Returns the pack and finalise results.
function bentheimer.sample(t)
  local fn = "bentheimer.sample"
  local all, seen = {}, {}
  for _, list in ipairs{ PACK_OPTIONS, BOND_OPTIONS } do
    for _, k in ipairs(list) do
      if not seen[k] then seen[k], all[#all + 1] = true, k end
    end
  end
  options.check(t, fn, all)
  local pack, v = bentheimer.pack{ model = t.model, vessel = t.vessel, cf = t.cf, pressure = t.pressure, emod = t.emod,
                                   kratio = t.kratio, log = t.log, fire_dt = t.fire_dt }
  local fin = bentheimer.bond{ model = t.model, vessel = v, cf = t.cf, pressure = t.pressure, gap_ratio = t.gap_ratio,
                               slit = t.slit, scatter = t.scatter, bond = t.bond, new_contacts = t.new_contacts,
                               record = t.record, log = t.log }
  return pack, fin
end

return bentheimer
