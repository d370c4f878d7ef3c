-- Lab-test analysis on synthetic data with known answers.
local talus = require "talus"
local test = require "talus.test"
local lab = talus.lab

test.case("Brazilian strength 2P/(pi D t)", function()
  test.near(lab.brazilian_strength(10e3, 0.05, 0.025), 2 * 10e3 / (math.pi * 0.05 * 0.025), 1e-15)
  test.raises(function() lab.brazilian_strength(1, 0, 1) end, "D > 0")
end)

test.case("Mohr-Coulomb fit recovers cohesion and friction angle exactly", function()
  local c, phi = 12e6, math.rad(35)
  local k = (1 + math.sin(phi)) / (1 - math.sin(phi))
  local q = 2 * c * math.cos(phi) / (1 - math.sin(phi))
  local pts = {}
  for _, s3 in ipairs{ 0, 3.4e6, 6.8e6, 9.3e6 } do pts[#pts + 1] = { s3, q + k * s3 } end
  local f = lab.fit_mohr_coulomb(pts)
  test.near(f.cohesion, c, 1e-12)
  test.near(f.friction_angle, 35, 1e-12)
  test.near(f.ucs, q, 1e-12)
  test.near(f.r2, 1, 1e-12)
  test.raises(function() lab.fit_mohr_coulomb{ {0, 1}, {1, 1.5} } end, "not above 1")
end)

test.case("Hoek-Brown fit recovers m_i and the UCS exactly", function()
  local sc, m = 50e6, 14
  local pts = {}
  for _, s3 in ipairs{ 0, 2e6, 5e6, 10e6 } do pts[#pts + 1] = { s3, s3 + sc * math.sqrt(m * s3 / sc + 1) } end
  local f = lab.fit_hoek_brown(pts)
  test.near(f.m_i, m, 1e-10)
  test.near(f.ucs, sc, 1e-12)
end)

test.case("modulus and Poisson's ratio from a synthetic curve", function()
  -- linear to 60 % of the peak with E = 20 GPa and nu = 0.25, then softening curvature
  local E, nu, peak = 20e9, 0.25, 60e6
  local strain, stress, lateral = {}, {}, {}
  for i = 0, 200 do
    local e = i * 2e-5
    local s = e * E
    if s > 0.6 * peak then s = 0.6 * peak + (peak - 0.6 * peak) * (1 - math.exp(-(s - 0.6 * peak) / (0.4 * peak))) end
    strain[#strain + 1], stress[#stress + 1], lateral[#lateral + 1] = e, s, -nu * e
  end
  local r = lab.modulus(strain, stress)
  test.near(r.tangent, E, 1e-9, "tangent at 50 %")
  test.near(r.secant, E, 1e-9, "secant in the linear part")
  test.near(lab.poisson(strain, lateral, stress), nu, 1e-9)
end)
