#pragma once
// The normal force and first moment of a linear stress field over an annular sector: a
// flat-joint element (flatjoint.hpp), bonded (the whole sector) or not (only its
// compressed part).
namespace talus {

struct SectorIntegral {
  double force;       // integral of sigma dA
  double p1, p2;      // integral of sigma x dA, components along the two plane axes
};

// Area moments of a plane region: the integrals of 1, x, y, x^2, xy and y^2 over it.
struct AreaMoments {
  double m0 = 0, mx = 0, my = 0, mxx = 0, mxy = 0, myy = 0;
};

// The moments of the annular sector r1..r2, phi1..phi1 + dphi, in closed form.
AreaMoments sector_moments(double r1, double r2, double phi1, double dphi);

// sigma(x) = kn (g + b.x) over a region with moments M: F = kn (g A + b.Q),
// P = kn (g Q + S b).
inline SectorIntegral linear_field(const AreaMoments& M, double kn, double g, double b1, double b2) {
  return {kn * (g * M.m0 + b1 * M.mx + b2 * M.my), kn * (g * M.mx + b1 * M.mxx + b2 * M.mxy),
          kn * (g * M.my + b1 * M.mxy + b2 * M.myy)};
}

// sigma(x) = kn (g + b.x) over the annular sector r1..r2, phi1..phi2 (polar coordinates in
// the plane, x = r (cos phi, sin phi)); with `compressed_only`, over the part where
// sigma < 0. In closed form for any cut of the sector by the zero line (to rounding, and
// to about 1e-11 of the element's scale where the line is nearly tangent to a circle).
SectorIntegral integrate_sector(double r1, double r2, double phi1, double phi2, double kn,
                                double g, double b1, double b2, bool compressed_only);

}  // namespace talus
