// Bonds at the model level: installing and removing them at selected contacts, strength
// scatter drawn from the model's generator, and turning the failures the force laws
// report into crack records, bond-break events and released energy.
#include <algorithm>
#include <cmath>

#include "core/det_sum.hpp"
#include "core/error.hpp"
#include "core/model.hpp"
#include "core/random.hpp"

namespace talus {

namespace {

// Whether contact c is selected: its gap in the interval and its balls in the range.
bool selected(const Model& m, const ContactCommon& c, const BondSelection& sel) {
  if (sel.type >= 0 && int(c.type) != sel.type) return false;
  if (c.gap < sel.gap_lo || c.gap > sel.gap_hi) return false;
  if (!sel.range) return true;
  if (!sel.range->contains_ball(m.balls, m.balls.slot(c.id1))) return false;
  return c.type != ContactType::BallBall || sel.range->contains_ball(m.balls, m.balls.slot(BallId(c.piece2)));
}

}  // namespace

std::size_t Model::bond(const BondSelection& sel) {
  if (!(sel.gap_lo <= sel.gap_hi)) throw Error("bond: the gap interval is empty");
  // Contacts and their gaps must be current.
  if (!forces_valid_) update_forces();
  std::size_t n = 0;
  for (auto& g : groups_) {
    if (!g->can_bond()) continue;
    for (std::uint32_t i = 0; i < g->size(); ++i)
      if (selected(*this, g->common[i], sel)) g->bond(i), ++n;
  }
  forces_valid_ = false;
  return n;
}

std::size_t Model::unbond(const BondSelection& sel) {
  std::size_t n = 0;
  for (auto& g : groups_) {
    if (!g->can_bond()) continue;
    for (std::uint32_t i = 0; i < g->size(); ++i) {
      const ContactCommon& c = g->common[i];
      if (!selected(*this, c, sel)) continue;
      g->unbond(i), ++n;
      // the narrow phase must ask the group again (see BallBallPairs::persistent)
      auto& cached = c.type == ContactType::BallBall ? bb_.persistent : bf_.persistent;
      if (c.pair < cached.size()) cached[c.pair] = 0;
    }
  }
  forces_valid_ = false;
  return n;
}

std::size_t Model::scatter(std::string_view model, std::string_view field, const Scatter& d,
                           const Range* range) {
  const std::uint8_t mi = model_index(model);
  const std::size_t k = field_index(mi, field);
  const FieldInfo& f = contact_models()[mi].fields[k];
  const std::string obj = "scatter of " + std::string(model) + "." + std::string(field);
  if (!f.property || f.kind != FieldKind::Real)
    throw Error(obj + ": only real-valued properties can be scattered");
  if (d.kind == Scatter::Uniform) require_range(obj, "fraction", d.width, 0, 1);
  else require_nonnegative(obj, "standard deviation", d.width);
  auto& G = *groups_[mi];
  // A fixed order (type, ball, piece), independent of storage order.
  std::vector<std::uint32_t> order;
  BondSelection sel;
  sel.gap_hi = kInf;
  sel.range = range;
  for (std::uint32_t i = 0; i < G.size(); ++i)
    if (selected(*this, G.common[i], sel)) order.push_back(i);
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    const ContactCommon &x = G.common[a], &y = G.common[b];
    return std::tie(x.type, x.id1, x.piece2) < std::tie(y.type, y.id1, y.piece2);
  });
  // (a property a contact reads from others, the flat joint's fj_kn under fj_emod, would
  // scatter its stored 0: refused before any contact changes)
  for (std::uint32_t i : order)
    if (G.get_derived(i, k, balls)[0] != G.get(i, k)[0])
      throw Error(obj + ": the contacts' " + std::string(field) + " follows from their other properties (" +
                  (model == "flatjoint" ? "fj_emod" : "see the model") + "): scatter those instead");
  for (std::uint32_t i : order) {
    const double v0 = G.get(i, k)[0];
    double v = v0;
    if (d.kind == Scatter::Uniform) {
      v = v0 * (1 + d.width * (2 * uniform01(rng) - 1));
    } else {
      int tries = 0;
      do {
        // Box-Muller with two draws of 53 bits.
        const double u1 = 1 - uniform01(rng), u2 = uniform01(rng);
        v = v0 + d.width * std::sqrt(-2 * std::log(u1)) * std::cos(2 * kPi * u2);
        if (++tries > 1000) throw Error(obj + ": could not draw a non-negative value (mean " + format_value(v0) + ")");
      } while (v < 0);
    }
    v = std::clamp(v, f.lo, f.hi);
    G.set(i, k, Vec3(v, 0, 0));
  }
  return order.size();
}

void Model::collect_breaks() {
  for (std::uint8_t g = 0; g < groups_.size(); ++g) {
    const auto& G = *groups_[g];
    for (const BondBreak& b : G.breaks) {
      const ContactCommon& c = G.common[b.contact];
      Crack k;
      k.time = time_;
      k.step = step_;
      k.pos = b.point;
      k.normal = c.normal;
      k.size = b.size;
      k.mode = b.mode;
      k.type = c.type;
      k.ball1 = c.id1;
      k.piece2 = c.piece2;
      k.element = b.element;
      k.model = g;
      k.energy = b.energy;
      events_.push_back({ContactEvent::BondBroken, c.type, c.id1, c.piece2, g, std::uint32_t(cracks.size())});
      cracks.push_back(k);
      if (energy_tracking) energy_.bond_break += b.energy;
    }
  }
}

}  // namespace talus
