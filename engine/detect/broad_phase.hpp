#pragma once
// Broad phase: a hierarchy of hashed cell grids, one level per factor of two in radius,
// so detection stays efficient when ball sizes differ by 10 or more. Within a level the
// cell size is the level's largest diameter plus the reach margin; a ball finds larger
// partners by probing the 27 cells around it in each coarser level.
#include <array>
#include <cstdint>
#include <vector>

#include "core/balls.hpp"
#include "core/periodic.hpp"
#include "core/wall.hpp"
#include "detect/pairs.hpp"
#include "detect/rebuild_reference.hpp"

namespace talus {

class BroadPhase {
 public:
  // Finds every pair of balls with |x_a - x_b| <= R_a + R_b + margin, as slots (a, b)
  // with id[a] < id[b], in an order that depends only on the input.
  // Along the cell's periodic axes distances are to the nearest image, and the grid wraps.
  void build(const Balls& balls, const RebuildReference& pos, double margin, const PeriodicCell& cell = {});
  // Moves the pairs into out (an empty set: its a and b), each thread's part freed as it
  // is copied: never the pairs twice over beside the pair arrays.
  void take_pairs(BallBallPairs& out);

  // Ball-facet candidates (ball slot, wall index, facet) within R + margin, sorted.
  std::vector<std::array<std::uint32_t, 3>> facet_pairs(const Balls& balls,
                                                        const RebuildReference& pos,
                                                        const std::vector<Wall>& walls,
                                                        double margin) const;

 private:
  struct Level {
    double h = 0, rmax = 0;
    // Periodic axes: cells per cell length (0 along the other axes) and their size, at
    // least h, so that a whole number of cells spans the length.
    std::array<std::int64_t, 3> cells{};
    Vec3 lo = Vec3::Zero(), size = Vec3::Zero();
    // Grid coordinate of x along an axis, and the neighbour at offset o of coordinate c.
    std::int64_t coord(double x, int axis) const;
    std::int64_t offset(std::int64_t c, int o, int axis) const;
    std::vector<std::uint32_t> balls;          // sorted by cell
    std::vector<std::uint64_t> cell_key;       // unique cells
    std::vector<std::uint32_t> cell_start;     // into balls, size cells + 1
    std::vector<std::uint32_t> table;          // open-addressing hash: cell index + 1
    std::uint64_t mask = 0;
    int shift = 60;
    // Index of the cell with this key, or -1.
    std::int64_t find(std::uint64_t key) const;
    // Balls of the cell with this key, as [begin, end) into `balls`.
    std::pair<std::uint32_t, std::uint32_t> cell(std::uint64_t key) const;
    // Balls of the cells with keys first, first + 1 and first + 2 (one row along z), as
    // one [begin, end) into `balls`.
    std::pair<std::uint32_t, std::uint32_t> row(std::uint64_t first) const;
  };
  static std::uint64_t key_of(std::int64_t i, std::int64_t j, std::int64_t k);
  std::vector<Level> levels_;
  std::vector<std::uint8_t> level_of_;
  std::vector<std::vector<std::array<std::uint32_t, 2>>> pairs_;  // per thread, in ball order
  double margin_ = 0;
};

}  // namespace talus
