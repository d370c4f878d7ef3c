#include "contact/sector_integral.hpp"

#include <algorithm>
#include <cmath>

#include "core/vec.hpp"

namespace talus {

namespace {

// Area moments of a plane region gathered from its boundary by Green's theorem:
// M0 = 1/2 (x dy - y dx), Mx = x^2/2 dy, My = -y^2/2 dx, Mxx = x^3/3 dy, Mxy = x^2 y/2 dy,
// Myy = -y^3/3 dx, each integrated along the boundary with the region on its left. Every
// piece adds its own share, so the compressed part of a sector needs no polygon
// bookkeeping: its boundary is the part of the sector's boundary where sigma < 0 plus
// the part of the zero line in the sector.
struct Moments : AreaMoments {
  // The straight piece p -> q: the integrands are cubic in its parameter, so two Gauss
  // points are exact.
  void segment(double px, double py, double qx, double qy) {
    const double ex = qx - px, ey = qy - py;
    constexpr double kOff = 0.28867513459481287;  // 1 / (2 sqrt 3)
    for (double t : {0.5 - kOff, 0.5 + kOff}) {
      const double x = px + t * ex, y = py + t * ey;
      m0 += 0.25 * (x * ey - y * ex);
      mx += 0.25 * x * x * ey;
      my -= 0.25 * y * y * ex;
      mxx += x * x * x * ey / 6;
      mxy += 0.25 * x * x * y * ey;
      myy -= y * y * y * ex / 6;
    }
  }

  // The arc of radius rho about the origin from angle u to v (counter-clockwise when
  // v > u), in closed form.
  void arc(double rho, double u, double v) {
    const double su = std::sin(u), cu = std::cos(u), sv = std::sin(v), cv = std::cos(v);
    const double r2 = rho * rho, r3 = r2 * rho, r4 = r2 * r2;
    // antiderivatives of cos^3, sin^3, cos^4, sin^4 and cos^3 sin
    auto c3 = [](double s) { return s - s * s * s / 3; };
    auto s3 = [](double c) { return -c + c * c * c / 3; };
    auto c4 = [](double t, double s, double c) { return 3 * t / 8 + s * c / 2 + s * c * (c * c - s * s) / 8; };
    auto s4 = [](double t, double s, double c) { return 3 * t / 8 - s * c / 2 + s * c * (c * c - s * s) / 8; };
    auto c3s = [](double c) { return -c * c * c * c / 4; };
    m0 += 0.5 * r2 * (v - u);
    mx += 0.5 * r3 * (c3(sv) - c3(su));
    my += 0.5 * r3 * (s3(cv) - s3(cu));
    mxx += r4 / 3 * (c4(v, sv, cv) - c4(u, su, cu));
    mxy += 0.5 * r4 * (c3s(cv) - c3s(cu));
    myy += r4 / 3 * (s4(v, sv, cv) - s4(u, su, cu));
  }
};

// The compressed part of the circle of radius rho within [phi1, phi2] (sigma < 0 where
// g + rho beta cos(t - phib) < 0), added counter-clockwise or, with `backwards`, clockwise.
void compressed_arc(Moments& M, double rho, double phi1, double phi2, double g, double beta, double phib,
                    bool backwards) {
  auto add = [&](double lo, double hi) {
    if (hi <= lo) return;
    if (backwards) M.arc(rho, hi, lo);
    else M.arc(rho, lo, hi);
  };
  const double br = beta * rho;
  if (br <= 0) {
    if (g < 0) add(phi1, phi2);
    return;
  }
  const double c = -g / br;  // compressed where cos(t - phib) < c
  if (c > 1) return add(phi1, phi2);
  if (c <= -1) return;
  const double a = std::acos(c), s = phib + a, e = phib + 2 * kPi - a;
  for (int k = -2; k <= 2; ++k) add(std::max(phi1, s + 2 * kPi * k), std::min(phi2, e + 2 * kPi * k));
}

// A radial side of the sector at angle phi (unit vector u) and where the zero line
// crosses it: rho = -g / (b.u). The side's piece and the zero line's clip both read this
// one number, so the two agree on where the line meets the side, however nearly
// parallel they are.
struct Side {
  double ux, uy, bu;
  Side(double phi, double b1, double b2) : ux(std::cos(phi)), uy(std::sin(phi)), bu(b1 * ux + b2 * uy) {}
};

// The compressed part of a side, from radius `from` to `to`.
void compressed_side(Moments& M, const Side& S, double from, double to, double g) {
  double lo = std::min(from, to), hi = std::max(from, to);
  if (S.bu == 0) {
    if (g >= 0) return;  // (g = 0: the side lies on the zero line, which zero_line adds)
  } else if (S.bu > 0) {
    hi = std::min(hi, -g / S.bu);  // compressed for rho < -g / bu
  } else {
    lo = std::max(lo, -g / S.bu);
  }
  if (hi <= lo) return;
  if (from < to) M.segment(lo * S.ux, lo * S.uy, hi * S.ux, hi * S.uy);
  else M.segment(hi * S.ux, hi * S.uy, lo * S.ux, lo * S.uy);
}

// The part of the zero line g + b.x = 0 inside the sector, traversed with the compressed
// side on its left: x0 + s d with d = (-b2, b1)/beta and x0 = -(g/beta) b/beta. `sides`
// (null for a full ring) are the wedge's sides at phi1 and phi2, angle at most pi.
void zero_line(Moments& M, double r1, double r2, const Side* sides, double g, double b1, double b2, double beta) {
  const double e1 = b1 / beta, e2 = b2 / beta, dx = -e2, dy = e1, x0 = -(g / beta) * e1, y0 = -(g / beta) * e2;
  const double rho0_2 = x0 * x0 + y0 * y0;
  if (rho0_2 >= r2 * r2) return;
  const double s2 = std::sqrt(r2 * r2 - rho0_2), s1 = r1 > 0 && r1 * r1 > rho0_2 ? std::sqrt(r1 * r1 - rho0_2) : 0;
  double lo = -s2, hi = s2;
  for (int k = 0; sides && k < 2; ++k) {
    // inside the wedge: past the side at phi1 counter-clockwise, before the side at phi2
    const Side& S = sides[k];
    const double sgn = k == 0 ? 1 : -1;
    if (S.bu != 0) {
      const double at = (-g / S.bu) * (S.ux * dx + S.uy * dy);  // where the line crosses the side's line
      if (sgn * S.bu > 0) lo = std::max(lo, at);
      else hi = std::min(hi, at);
    } else {
      // parallel to the side: inside or outside as a whole; on it (g = 0) it stands for
      // the side when the sector beside it is compressed
      const double cr = S.ux * b2 - S.uy * b1;
      if (!(g != 0 ? sgn * -g * cr > 0 : sgn * cr < 0)) hi = lo;
    }
  }
  auto add = [&](double a, double b) {
    if (b > a) M.segment(x0 + a * dx, y0 + a * dy, x0 + b * dx, y0 + b * dy);
  };
  if (s1 > 0) {  // the line crosses the hole: two pieces
    add(lo, std::min(hi, -s1));
    add(std::max(lo, s1), hi);
  } else {
    add(lo, hi);
  }
}

// Moments of the compressed part of an annular sector of angle at most pi, or of the
// full ring.
void compressed_part(Moments& M, double r1, double r2, double phi1, double phi2, double g, double b1, double b2) {
  const double beta = std::hypot(b1, b2), phib = std::atan2(b2, b1);
  const bool ring = phi2 - phi1 >= 2 * kPi;
  compressed_arc(M, r2, phi1, phi2, g, beta, phib, false);
  if (r1 > 0) compressed_arc(M, r1, phi1, phi2, g, beta, phib, true);
  const Side sides[2] = {Side(phi1, b1, b2), Side(phi2, b1, b2)};
  if (!ring) {
    compressed_side(M, sides[1], r2, r1, g);  // inwards
    compressed_side(M, sides[0], r1, r2, g);  // outwards
  }
  if (beta > 0) zero_line(M, r1, r2, ring ? nullptr : sides, g, b1, b2, beta);
}

}  // namespace

AreaMoments sector_moments(double r1, double r2, double phi1, double dphi) {
  const double phi2 = phi1 + dphi;
  const double c1 = std::cos(phi1), s1 = std::sin(phi1), c2 = std::cos(phi2), s2 = std::sin(phi2);
  const double q = (r2 * r2 * r2 - r1 * r1 * r1) / 3, w = (r2 * r2 * r2 * r2 - r1 * r1 * r1 * r1) / 4;
  AreaMoments M;
  M.m0 = 0.5 * dphi * (r2 * r2 - r1 * r1);
  M.mx = q * (s2 - s1), M.my = q * (c1 - c2);
  M.mxx = w * (0.5 * dphi + 0.5 * (s2 * c2 - s1 * c1));
  M.myy = w * (0.5 * dphi - 0.5 * (s2 * c2 - s1 * c1));
  M.mxy = w * 0.5 * (s2 * s2 - s1 * s1);
  return M;
}

SectorIntegral integrate_sector(double r1, double r2, double phi1, double phi2, double kn, double g,
                                double b1, double b2, bool compressed_only) {
  const double beta = std::hypot(b1, b2);
  if (compressed_only && g - beta * r2 >= 0) return {0, 0, 0};  // open everywhere
  if (!compressed_only || g + beta * r2 <= 0)  // closed everywhere (or bonded)
    return linear_field(sector_moments(r1, r2, phi1, phi2 - phi1), kn, g, b1, b2);
  // Partly open: the zero line crosses the sector's disc. A sector wider than pi is
  // split in two, so that each wedge is convex (the zero line meets it in one piece).
  Moments M;
  const double span = phi2 - phi1;
  if (span > kPi && span < 2 * kPi) {
    const double mid = phi1 + 0.5 * span;
    compressed_part(M, r1, r2, phi1, mid, g, b1, b2);
    compressed_part(M, r1, r2, mid, phi2, g, b1, b2);
  } else {
    compressed_part(M, r1, r2, phi1, phi2, g, b1, b2);
  }
  return linear_field(M, kn, g, b1, b2);
}

}  // namespace talus
