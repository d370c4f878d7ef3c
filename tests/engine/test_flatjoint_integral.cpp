// The flat joint's element integral: the compressed part of a linear stress field over an
// annular sector, against closed forms for the disc, a brute-force sum over the sector
// and exact additivity over layouts.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>

#include "contact/sector_integral.hpp"
#include "core/vec.hpp"

using namespace talus;

namespace {

// Closed form over the disc of radius R for sigma = kn (g + beta x1), compressed part
// (sigma < 0, i.e. x1 < c = -g/beta for beta > 0): F = kn int (g + beta x) 2 sqrt(R^2 - x^2) dx
// and P1 = kn int x (g + beta x) 2 sqrt(R^2 - x^2) dx from -R to c.
struct Disc {
  double F, P1;
};
Disc disc_closed_form(double R, double kn, double g, double beta) {
  const double c = std::clamp(-g / beta, -R, R);
  auto S0 = [&](double x) { return x * std::sqrt(R * R - x * x) + R * R * std::asin(x / R); };
  auto S1 = [&](double x) { return -(2.0 / 3.0) * std::pow(R * R - x * x, 1.5); };
  // int 2 x^2 sqrt(R^2 - x^2) dx = (x (2x^2 - R^2) sqrt(R^2 - x^2) + R^4 asin(x/R)) / 4
  auto S2 = [&](double x) {
    return (x * (2 * x * x - R * R) * std::sqrt(R * R - x * x) + R * R * R * R * std::asin(x / R)) / 4;
  };
  return {kn * (g * (S0(c) - S0(-R)) + beta * (S1(c) - S1(-R))),
          kn * (g * (S1(c) - S1(-R)) + beta * (S2(c) - S2(-R)))};
}

// Midpoint sum over an n x n polar grid of the sector, of the compressed part of sigma.
SectorIntegral brute_force(double r1, double r2, double phi1, double phi2, double kn, double g, double b1,
                           double b2, int n) {
  SectorIntegral s{0, 0, 0};
  const double dr = (r2 - r1) / n, dp = (phi2 - phi1) / n;
  for (int j = 0; j < n; ++j) {
    const double phi = phi1 + (j + 0.5) * dp, c = std::cos(phi), sn = std::sin(phi);
    for (int i = 0; i < n; ++i) {
      const double r = r1 + (i + 0.5) * dr, x = r * c, y = r * sn;
      const double sigma = std::min(0.0, kn * (g + b1 * x + b2 * y)), dA = r * dr * dp;
      s.force += sigma * dA;
      s.p1 += sigma * x * dA;
      s.p2 += sigma * y * dA;
    }
  }
  return s;
}

}  // namespace

TEST_CASE("flat-joint element integral: partly open sectors match a brute-force sum") {
  // The zero line cuts the sectors in every way: through both arcs, through an arc and a
  // side, through the hole of an annulus, across a half disc, through the whole ring.
  const double R = 0.01, kn = 1e12;
  struct Case {
    double r1, r2, phi1, phi2, g, b1, b2;
  };
  const Case cases[] = {
      {0, R, 0, 2 * kPi / 3, 1e-7, -4e-5, -3e-5},          // a third of a disc
      {0, R, 2 * kPi / 3, 4 * kPi / 3, -1e-7, 6e-5, 2e-5},  // another third: the line misses it
      {R / 3, 2 * R / 3, 0, kPi / 2, 2e-8, -5e-5, 1e-5},    // an annular quarter
      {R / 2, R, 0, 2 * kPi, 1e-8, 0, 5e-5},                // a ring, the line through its hole
      {R / 2, R, 0, 2 * kPi, -3.5e-7, 5e-5, 0},             // a ring, the line through its band
      {0, R, 0, kPi, 1e-7, 2e-5, -6e-5},                    // a half disc
      {0.8 * R, R, kPi / 4, kPi / 3, 4.5e-7, -5e-5, -3e-5}, // a small outer element
      {R / 4, R, 0.3, 0.3 + 1.5 * kPi, -1e-7, 3e-5, 4e-5},  // wider than pi: split in two
  };
  for (const Case& c : cases) {
    CAPTURE(c.r1);
    CAPTURE(c.phi1);
    CAPTURE(c.g);
    const auto I = integrate_sector(c.r1, c.r2, c.phi1, c.phi2, kn, c.g, c.b1, c.b2, true);
    const auto B = brute_force(c.r1, c.r2, c.phi1, c.phi2, kn, c.g, c.b1, c.b2, 3000);
    // the whole sector's closed integral sets the scale of the check
    const auto W = integrate_sector(c.r1, c.r2, c.phi1, c.phi2, kn, std::abs(c.g) + 1e-6, 0, 0, false);
    const double rm = c.r2;
    CHECK(std::abs(I.force) > 1e-3 * std::abs(W.force));  // not empty
    // (the sum's own error, n = 3000: up to 6.5e-9 of the scale)
    CHECK(std::abs(I.force - B.force) < 2e-8 * std::abs(W.force));
    CHECK(std::abs(I.p1 - B.p1) < 2e-8 * std::abs(W.force) * rm);
    CHECK(std::abs(I.p2 - B.p2) < 2e-8 * std::abs(W.force) * rm);
  }
}

TEST_CASE("flat-joint element integral: a partly open disc matches the closed form to 1e-12") {
  // (the spec asks for 1e-6)
  const double R = 0.01, kn = 1e12;
  for (double g : {0.0, -3e-7, 2e-7, 6e-7}) {
    CAPTURE(g);
    const double beta = 1e-4;  // sigma changes sign at x1 = -g/beta, inside the disc
    const auto I = integrate_sector(0, R, 0, 2 * kPi, kn, g, beta, 0, true);
    const Disc d = disc_closed_form(R, kn, g, beta);
    CHECK(I.force == doctest::Approx(d.F).epsilon(1e-12).scale(0));
    CHECK(I.p1 == doctest::Approx(d.P1).epsilon(1e-12).scale(0));
    CHECK(std::abs(I.p2) < 1e-12 * std::abs(d.P1));  // symmetric about the x1 axis
  }
}

TEST_CASE("flat-joint element integral: elements add up to the disc for any layout") {
  const double R = 0.01, kn = 1e12, g = 1.5e-7, b1 = -6e-5, b2 = 8e-5;
  for (bool clip : {false, true}) {
    const auto whole = integrate_sector(0, R, 0, 2 * kPi, kn, g, b1, b2, clip);
    for (auto [nr, nal] : {std::pair{1, 1}, {3, 1}, {1, 2}, {1, 3}, {2, 4}, {1, 7}, {10, 5}}) {
      CAPTURE(nr);
      CAPTURE(nal);
      double F = 0, p1 = 0, p2 = 0;
      for (int i = 0; i < nr; ++i)
        for (int j = 0; j < nal; ++j) {
          const auto e = integrate_sector(R * i / nr, R * (i + 1) / nr, 2 * kPi * j / nal, 2 * kPi * (j + 1) / nal,
                                          kn, g, b1, b2, clip);
          F += e.force;
          p1 += e.p1;
          p2 += e.p2;
        }
      CHECK(F == doctest::Approx(whole.force).epsilon(1e-12).scale(0));
      CHECK(p1 == doctest::Approx(whole.p1).epsilon(1e-12).scale(0));
      CHECK(p2 == doctest::Approx(whole.p2).epsilon(1e-12).scale(0));
    }
  }
  // unclipped: the linear field integrates exactly: F = kn g pi R^2, P = kn b pi R^4 / 4
  const auto full = integrate_sector(0, R, 0, 2 * kPi, kn, g, b1, b2, false);
  CHECK(full.force == doctest::Approx(kn * g * kPi * R * R).epsilon(1e-12).scale(0));
  CHECK(full.p1 == doctest::Approx(kn * b1 * kPi * std::pow(R, 4) / 4).epsilon(1e-12).scale(0));
}

TEST_CASE("flat-joint element integral: a zero line along a side (g = 0, b normal to the side)") {
  // Bent about an axis that lies along a side of a 1 x 3 layout (the thesis's): within a
  // few ulps of the side's normal the side and the zero line must agree on whether they
  // cross, or a whole side's share is lost. The three elements add up to the half disc:
  // F = -kn beta (2/3) R^3, P = kn b pi R^4 / 8.
  const double R = 0.01, kn = 1e12, beta = 1e-4;
  for (int side = 0; side < 3; ++side) {
    for (int ulp = -3; ulp <= 3; ++ulp) {
      CAPTURE(side);
      CAPTURE(ulp);
      double angle = 2 * kPi * side / 3 + kPi / 2;  // normal to the side at 2 pi side / 3
      for (int k = 0; k < std::abs(ulp); ++k) angle = std::nextafter(angle, ulp > 0 ? 10.0 : -10.0);
      for (double sign : {1.0, -1.0}) {
        const double b1 = sign * beta * std::cos(angle), b2 = sign * beta * std::sin(angle);
        double F = 0, p1 = 0, p2 = 0;
        for (int j = 0; j < 3; ++j) {
          const auto e = integrate_sector(0, R, 2 * kPi * j / 3, 2 * kPi * (j + 1) / 3, kn, 0, b1, b2, true);
          CHECK(e.force <= 1e-12 * kn * beta * R * R * R);  // never tension
          F += e.force;
          p1 += e.p1;
          p2 += e.p2;
        }
        const double scale = kn * beta * R * R * R;
        CHECK(std::abs(F + kn * beta * 2.0 / 3.0 * R * R * R) < 1e-12 * scale);
        CHECK(std::abs(p1 - kn * b1 * kPi * std::pow(R, 4) / 8) < 1e-12 * scale * R);
        CHECK(std::abs(p2 - kn * b2 * kPi * std::pow(R, 4) / 8) < 1e-12 * scale * R);
      }
    }
  }
  // an element open everywhere (sigma >= 0 on it, the line along its side) carries nothing
  const auto open = integrate_sector(0, R, 4 * kPi / 3, 2 * kPi, kn, 0, 8.660254037844384e-05, -5.000000000000005e-05, true);
  CHECK(std::abs(open.force) < 1e-12 * kn * beta * R * R * R);
}
