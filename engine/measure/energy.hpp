#pragma once
// Energy bookkeeping (when Model::energy_tracking is on): what is stored now and what has
// been done or dissipated so far, so that conservation can be checked:
//   kinetic + strain = kinetic0 + strain0 + body_work + boundary_work
//                      - local_damping - slip - dashpot - bond_break.
namespace talus {

struct Energy {
  double body_work = 0;      // work of gravity and applied loads on the balls
  double boundary_work = 0;  // work of moving walls on the balls
  double local_damping = 0;  // dissipated by local damping
  double slip = 0;           // dissipated by frictional slip
  double dashpot = 0;        // dissipated by dashpots
  double bond_break = 0;     // strain energy released by bonds that failed
};

}  // namespace talus
