#pragma once
// Candidate pairs found by the broad phase (pieces within reach, skin included) and the
// contact each holds. Gathering forces per ball over these lists in a fixed order keeps
// results bit-identical for any thread count.
#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

#include "core/vec.hpp"

namespace talus {

inline constexpr std::int32_t kNoContact = -1;

// Ball-ball candidates: slots a, b with id[a] < id[b] (piece 1 is the lower id), sorted by
// a and then by id[b] once listed (BallPairLists).
struct BallBallPairs {
  std::vector<std::uint32_t> a, b;
  std::vector<std::int32_t> contact;  // index in its model's group, or kNoContact
  std::vector<std::uint8_t> model;    // the group, when contact >= 0
  std::vector<std::uint16_t> rule;    // assignment rule matching the pair
  // 1: its contact was persistent (a bond) at the last force computation, so the narrow
  // phase keeps it without reading the contact's state; 0: ask the contact's group.
  std::vector<std::uint8_t> persistent;
  std::size_t size() const { return a.size(); }
  // On an empty set: n pairs, their slots to be filled in; the other columns come once the
  // set is final (columns()), so that they do not grow beside it while bonds are added back.
  void resize(std::size_t n) {
    a.reserve(n), b.reserve(n);  // (exactly n: resize alone may double the capacity)
    a.resize(n);
    b.resize(n);
  }
  // Appends pairs (slots a, b), each array growing to the exact size: the bonds a restore
  // adds back, out of the detection's reach, are a fifth of the CF 3 core's pairs.
  void append(const std::vector<std::array<std::uint32_t, 2>>& ab) {
    const std::size_t n = size() + ab.size();
    a.reserve(n), b.reserve(n);
    for (const auto& [x, y] : ab) a.push_back(x), b.push_back(y);
  }
  // The columns of a final set (from empty: exactly its size): no contact yet.
  void columns() {
    const std::size_t n = size();
    contact.assign(n, kNoContact), model.assign(n, 0), rule.assign(n, 0), persistent.assign(n, 0);
  }
};

// Ball-facet candidates. The narrow phase keeps at most one contact per facet and drops
// a facet's edge or vertex contact when a neighbouring facet sharing that feature is
// closer (or as close, with a lower index), so a shared edge or vertex gives one contact.
struct BallFacetPairs {
  std::vector<std::uint32_t> ball, wall, facet;  // wall: index into the model's walls
  std::vector<std::int32_t> contact;
  std::vector<std::uint8_t> model;
  std::vector<std::uint16_t> rule;
  std::vector<std::uint8_t> persistent;  // as for ball-ball pairs
  std::vector<Vec3> closest;    // closest point on the facet
  std::size_t size() const { return ball.size(); }
  // Adds pairs (ball slot, wall, facet) with no contact yet, each after the pairs of its
  // ball already there: the pairs stay sorted by ball slot.
  void insert(std::vector<std::array<std::uint32_t, 3>> add) {
    if (add.empty()) return;
    std::sort(add.begin(), add.end());
    BallFacetPairs out;
    out.resize(size() + add.size());
    std::size_t i = 0, j = 0;
    for (std::size_t k = 0; k < out.size(); ++k) {
      const bool old = j == add.size() || (i < size() && ball[i] <= add[j][0]);
      if (old) {
        out.ball[k] = ball[i], out.wall[k] = wall[i], out.facet[k] = facet[i], out.closest[k] = closest[i];
        ++i;
      } else {
        out.ball[k] = add[j][0], out.wall[k] = add[j][1], out.facet[k] = add[j][2];
        ++j;
      }
    }
    *this = std::move(out);
  }
  void resize(std::size_t n) {
    ball.resize(n);
    wall.resize(n);
    facet.resize(n);
    contact.assign(n, kNoContact);
    model.assign(n, 0);
    rule.assign(n, 0);
    persistent.assign(n, 0);
    closest.assign(n, Vec3::Zero());
  }
};

// Per-ball lists (CSR) of the pairs a ball takes part in. Ball-ball: the pairs where the
// ball in slot s is piece 1 are the range [first[s], first[s + 1]) of the (sorted) pair
// arrays, in partner id order; those where it is piece 2, whose partners have the lower
// ids, are listed in `second`, [second_start[s], second_start[s + 1]), in partner id
// order too. The two in turn give a ball's pairs by partner id, as force sums take them
// (one entry a pair where a list of both would take two: 18 B per grain of the CF 3
// core). Ball-facet: by (wall id, facet).
struct BallPairLists {
  std::vector<std::uint32_t> first;
  std::vector<std::uint32_t> second_start, second;
  std::vector<std::uint32_t> bf_start, bf;
};

}  // namespace talus
