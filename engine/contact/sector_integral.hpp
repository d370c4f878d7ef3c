#pragma once
// The normal force and first moment of a linear stress field over an annular sector: a
// flat-joint element (flatjoint.hpp), bonded (the whole sector) or not (only its
// compressed part).
namespace talus {

struct SectorIntegral {
  double force;       // integral of sigma dA
  double p1, p2;      // integral of sigma x dA, components along the two plane axes
};

// sigma(x) = kn (g + b.x) over the annular sector r1..r2, phi1..phi2 (polar coordinates in
// the plane, x = r (cos phi, sin phi)); with `compressed_only`, over the part where
// sigma < 0. In closed form for any cut of the sector by the zero line (to rounding, and
// to about 1e-11 of the element's scale where the line is nearly tangent to a circle).
SectorIntegral integrate_sector(double r1, double r2, double phi1, double phi2, double kn,
                                double g, double b1, double b2, bool compressed_only);

}  // namespace talus
