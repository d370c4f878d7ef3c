#pragma once
// Crack records: one per bond (or flat-joint element) failure, kept by the model in the
// order they happened, for counting, plotting and ParaView output (as small discs).
#include <cstdint>

#include "contact/model_api.hpp"

namespace talus {

struct Crack {
  enum Mode : std::uint8_t { Tension = 1, Shear = 2 };
  double time = 0;
  std::uint64_t step = 0;
  Vec3 pos = Vec3::Zero();     // where the bond broke
  Vec3 normal = Vec3::UnitX(); // contact normal: the crack disc lies in the contact plane
  double size = 0;             // disc radius (bond radius, or element size)
  std::uint8_t mode = Tension;
  ContactType type = ContactType::BallBall;
  BallId ball1 = 0;
  std::uint64_t piece2 = 0;    // a ball id, or facet_key(wall, facet)
  std::int32_t element = -1;   // flat-joint element, -1 for a whole bond
  std::uint8_t model = 0;      // index into contact_models()
  double energy = 0;           // strain energy released
};

}  // namespace talus
