#pragma once
// A layer of balls pushed towards an axis with a pressure: the flexible membrane of the
// confined test (thesis 4.3.1; stdlib/talus/lab/membrane.lua lays the balls out). Every
// step, before the forces, each ball of the group gets the applied force
//   F = -stress * arc * share * r_hat,
// r_hat the unit vector from the axis to the ball, perpendicular to the axis, and share
// the part of the ball's row [a - height/2, a + height/2] (a its position along the axis)
// that lies between the pivots of two walls (the platens, whose gap shrinks as the
// sample is loaded; with no walls, the whole row). The force replaces the ball's applied
// force. Engine side, so a membrane of thousands of balls costs no Lua call per step.
#include "core/groups.hpp"
#include "core/vec.hpp"

namespace talus {

struct PressureLayer {
  GroupMask group = 0;
  Vec3 point = Vec3::Zero();  // a point on the axis
  Vec3 axis = Vec3::UnitZ();  // unit
  double stress = 0;          // Pa, pushing towards the axis
  double arc = 0;             // m: each ball's share of the circumference
  double height = 0;          // m: the height of a row
  WallId lo_wall = 0, hi_wall = 0;  // 0: no wall bounds the loaded height
  int id = 0;
};

}  // namespace talus
