// Force computation: each model's force law over its contacts, then a gather per ball
// over its own pair lists in a fixed order (no atomics: same bits for any thread count).
// Results stay with the contacts, where each thread writes only its own block.
#include "core/det_sum.hpp"
#include "core/model.hpp"

namespace talus {

void Model::compute_forces(double dt, bool stiffness) {
  ForceContext ctx{balls, walls, bb_, bf_, dt, energy_tracking, stiffness, domain.cell()};
  for (auto& g : groups_) g->compute(ctx);
  collect_breaks();
  if (energy_tracking) {
    for (auto& g : groups_) {
      energy_.slip += det_sum<double>(g->size(), [&](std::size_t i) { return g->de_slip[i]; });
      energy_.dashpot += det_sum<double>(g->size(), [&](std::size_t i) { return g->de_dashpot[i]; });
    }
  }
}

// The gather waits on the contacts its balls share with their partners (anywhere in the
// arrays) once those no longer fit in the caches: it then starts the loads of the
// contacts of the ball kGatherAhead balls ahead. Below kPrefetchBytes of contact data
// that is only extra work. Measured 2026-12-21 (interleaved, medians, one / two
// threads), prefetching against not: the CF 6 core (17.8 MB) +11 / +9 %, its UCS test
// +6 % (two threads), case 2 (28 MB) +6 / +6 %; case 1 (4.4 MB) stays below. (At 64 MiB
// before: the CF 3 core, 170 MB, gather over force loop 0.41 -> 0.26.)
constexpr std::size_t kGatherAhead = 4;
constexpr std::size_t kPrefetchBytes = std::size_t(8) << 20;

void Model::gather(bool stiffness) {
  const std::size_t n = balls.size();
  std::size_t bytes = 0;
  for (const auto& g : groups_) bytes += g->size() * (sizeof(ContactCommon) + (stiffness ? sizeof(ContactStiffness) : 0));
  const bool prefetch = bytes > kPrefetchBytes;
  double least = kInf;  // (a minimum: the same for any order, so for any thread count)
  const bool any_pebbles = stiffness && !clumps.empty();
#pragma omp parallel for schedule(static) reduction(min : least)
  for (std::size_t s = 0; s < n; ++s) {
    if (prefetch && s + kGatherAhead < n) {
      for_each_listed_contact(std::uint32_t(s + kGatherAhead), [&](std::uint8_t g, std::uint32_t c, bool) {
        const ContactGroupBase& G = *groups_[g];
        const char* cc = reinterpret_cast<const char*>(&G.common[c]);
        __builtin_prefetch(cc);
        __builtin_prefetch(cc + sizeof(ContactCommon) - 1);
        if (stiffness) __builtin_prefetch(&G.stiffness[c]);
        asm volatile("");  // (a loop of prefetches alone counts as no work: GCC would drop it)
      });
    }
    Vec3 F = Vec3::Zero(), M = Vec3::Zero();
    double kt = 0, kr = 0;
    const double r = balls.radius[s];
    // A free ball turns against its contacts' shear springs alone. A pebble's clump turns
    // about its own centre, off the normal, where the normal springs add torque: the
    // pebble keeps all of k_tran (safe, as before the shear share).
    const bool pebble = any_pebbles && balls.clump[s] >= 0;
    for_each_listed_contact(std::uint32_t(s), [&](std::uint8_t g, std::uint32_t c, bool second) {
      const ContactGroupBase& G = *groups_[g];
      const ContactCommon& cc = G.common[c];
      const Vec3& f = cc.force;
      const Vec3 arm = contact_arm(cc, r, second);
      if (second) {
        F += f;
        M += arm.cross(f) + cc.moment;
      } else {
        F -= f;
        M -= arm.cross(f) + cc.moment;
      }
      if (stiffness) {
        const ContactStiffness& k = G.stiffness[c];
        kt += k.tran;
        kr += (pebble ? double(k.tran) : k.shear()) * arm.squaredNorm() + k.rot();
      }
    });
    balls.force[s] = F;
    balls.moment[s] = M;
    if (stiffness) least = std::min(least, balls.least_m_over_k(s, kt, kr));
  }
  if (stiffness) least_m_over_k_ = least;
  for (auto& w : walls) w.force.setZero(), w.moment.setZero(), w.stiffness = 0;
  for (std::size_t p = 0; p < bf_.size(); ++p) {
    if (bf_.contact[p] == kNoContact) continue;
    Wall& w = walls[bf_.wall[p]];
    const ContactGroupBase& G = *groups_[bf_.model[p]];
    const std::uint32_t c = std::uint32_t(bf_.contact[p]);
    const ContactCommon& cc = G.common[c];
    w.force += cc.force;
    const std::uint32_t s = bf_.ball[p];
    w.moment += (contact_point(cc, balls.pos[s], balls.radius[s]) - w.pivot).cross(cc.force) + cc.moment;
    w.stiffness += G.stiffness[c].tran;
  }
}

}  // namespace talus
