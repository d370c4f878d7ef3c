#include "detect/broad_phase.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "detect/triangle.hpp"

namespace talus {

namespace {
constexpr int kMaxLevels = 8;
constexpr std::uint64_t kEmpty = 0;

// Fibonacci hashing: the high bits of the product mix every bit of the key (the low
// bits of a product would depend on the key's low bits, i.e. on z alone).
std::uint64_t hash64(std::uint64_t k, int shift) { return (k * 0x9E3779B97F4A7C15ull) >> shift; }

std::int64_t cell_coord(double x, double h) { return std::int64_t(std::floor(x / h)); }

// Runs body(lo, hi, out) on contiguous chunks, one per thread: the parts, in chunk order,
// are the same for any thread count.
template <class T, class F>
std::vector<std::vector<T>> chunks(std::size_t n, F&& body) {
  const int nt = omp_get_max_threads();
  std::vector<std::vector<T>> parts(nt);
#pragma omp parallel num_threads(nt)
  {
    const int t = omp_get_thread_num(), nth = omp_get_num_threads();
    body(n * t / nth, n * (t + 1) / nth, parts[t]);
  }
  return parts;
}
// The same, concatenated.
template <class T, class F>
std::vector<T> chunked(std::size_t n, F&& body) {
  const std::vector<std::vector<T>> parts = chunks<T>(n, body);
  std::vector<T> out;
  std::size_t total = 0;
  for (auto& p : parts) total += p.size();
  out.reserve(total);
  for (auto& p : parts) out.insert(out.end(), p.begin(), p.end());
  return out;
}
}  // namespace

std::uint64_t BroadPhase::key_of(std::int64_t i, std::int64_t j, std::int64_t k) {
  // 21 bits per axis; coordinates far apart may alias, which only adds candidates that
  // the exact distance test then rejects.
  const std::uint64_t m = (1u << 21) - 1;
  return ((std::uint64_t(i) & m) << 42) | ((std::uint64_t(j) & m) << 21) | (std::uint64_t(k) & m);
}

std::int64_t BroadPhase::Level::coord(double x, int axis) const {
  if (cells[axis] == 0) return cell_coord(x, h);
  const std::int64_t c = std::int64_t(std::floor((x - lo[axis]) / size[axis])) % cells[axis];
  return c < 0 ? c + cells[axis] : c;
}

std::int64_t BroadPhase::Level::offset(std::int64_t c, int o, int axis) const {
  c += o;
  if (cells[axis] == 0) return c;
  c %= cells[axis];
  return c < 0 ? c + cells[axis] : c;
}

std::int64_t BroadPhase::Level::find(std::uint64_t key) const {
  if (table.empty()) return -1;
  for (std::uint64_t h = hash64(key, shift);; h = (h + 1) & mask) {
    const std::uint32_t e = table[h];
    if (e == kEmpty) return -1;
    if (cell_key[e - 1] == key) return std::int64_t(e - 1);
  }
}

std::pair<std::uint32_t, std::uint32_t> BroadPhase::Level::cell(std::uint64_t key) const {
  const std::int64_t c = find(key);
  return c < 0 ? std::pair<std::uint32_t, std::uint32_t>{0, 0} : std::pair{cell_start[c], cell_start[c + 1]};
}

std::pair<std::uint32_t, std::uint32_t> BroadPhase::Level::row(std::uint64_t first) const {
  // The cells that exist are neighbours in the sorted cell list: the middle one, or else
  // the ends, located by hash, the rest by stepping along the list.
  const std::uint64_t last = first + 2;
  std::int64_t c = find(first + 1);
  std::int64_t lo = c, hi = c;
  if (c < 0) {
    lo = find(first), hi = find(last);
    if (lo < 0 && hi < 0) return {0, 0};
    if (lo < 0) lo = hi;
    if (hi < 0) hi = lo;
  } else {
    if (lo > 0 && cell_key[lo - 1] == first) --lo;
    if (hi + 1 < std::int64_t(cell_key.size()) && cell_key[hi + 1] == last) ++hi;
  }
  return {cell_start[lo], cell_start[hi + 1]};
}

void BroadPhase::build(const Balls& balls, const RebuildReference& pos, double margin,
                       const PeriodicCell& cell) {
  margin_ = margin;
  const std::size_t n = balls.size();
  pairs_.clear();
  levels_.clear();
  level_of_.assign(n, 0);
  if (n == 0) return;
  const double rmax = *std::max_element(balls.radius.begin(), balls.radius.end());
  for (std::size_t s = 0; s < n; ++s) {
    const int l = int(std::floor(std::log2(rmax / balls.radius[s])));
    level_of_[s] = std::uint8_t(std::clamp(l, 0, kMaxLevels - 1));
  }
  levels_.resize(kMaxLevels);
  for (std::size_t s = 0; s < n; ++s) {
    Level& L = levels_[level_of_[s]];
    L.rmax = std::max(L.rmax, balls.radius[s]);
    L.balls.push_back(std::uint32_t(s));
  }
  for (Level& L : levels_) {
    if (L.balls.empty()) continue;
    L.h = 2 * L.rmax + margin;
    L.lo = cell.lo;
    for (int k = 0; k < 3; ++k) {
      if (cell.length[k] == 0) continue;
      // Three cells at least: the 27 around a ball are then distinct, and no pair is
      // within reach through two images.
      L.cells[k] = std::int64_t(std::floor(cell.length[k] / L.h));
      if (L.cells[k] < 3)
        throw Error("periodic domain: its length along " + std::string(1, "xyz"[k]) + " (" +
                    format_value(cell.length[k]) + " m) must be at least 3 times the largest diameter plus the "
                    "detection reach, " + format_value(L.h) + " m (diameter " + format_value(2 * L.rmax) +
                    " m, reach " + format_value(margin) + " m)");
      L.size[k] = cell.length[k] / double(L.cells[k]);
    }
    std::vector<std::pair<std::uint64_t, std::uint32_t>> keyed(L.balls.size());
    for (std::size_t i = 0; i < L.balls.size(); ++i) {
      const Vec3& x = pos[L.balls[i]];
      keyed[i] = {key_of(L.coord(x.x(), 0), L.coord(x.y(), 1), L.coord(x.z(), 2)), L.balls[i]};
    }
    std::sort(keyed.begin(), keyed.end());
    L.cell_key.clear();
    L.cell_start.clear();
    for (std::size_t i = 0; i < keyed.size(); ++i) {
      L.balls[i] = keyed[i].second;
      if (i == 0 || keyed[i].first != keyed[i - 1].first) {
        L.cell_key.push_back(keyed[i].first);
        L.cell_start.push_back(std::uint32_t(i));
      }
    }
    L.cell_start.push_back(std::uint32_t(keyed.size()));
    std::size_t cap = 16;
    int bits = 4;
    while (cap < 2 * L.cell_key.size()) cap *= 2, ++bits;
    L.mask = cap - 1;
    L.shift = 64 - bits;
    L.table.assign(cap, kEmpty);
    for (std::size_t c = 0; c < L.cell_key.size(); ++c) {
      std::uint64_t h = hash64(L.cell_key[c], L.shift);
      while (L.table[h] != kEmpty) h = (h + 1) & L.mask;
      L.table[h] = std::uint32_t(c + 1);
    }
  }

  pairs_ = chunks<std::array<std::uint32_t, 2>>(
      n, [&](std::size_t lo, std::size_t hi, std::vector<std::array<std::uint32_t, 2>>& out) {
        std::vector<std::uint32_t> found;
        for (std::size_t s = lo; s < hi; ++s) {
          found.clear();
          const Vec3& x = pos[s];
          const double ri = balls.radius[s];
          const int li = level_of_[s];
          for (int l = 0; l <= li; ++l) {
            const Level& L = levels_[l];
            if (L.balls.empty()) continue;
            const std::int64_t ci = L.coord(x.x(), 0), cj = L.coord(x.y(), 1), ck = L.coord(x.z(), 2);
            auto visit = [&](std::pair<std::uint32_t, std::uint32_t> range) {
              for (std::uint32_t q = range.first; q < range.second; ++q) {
                const std::uint32_t t = L.balls[q];
                // Same level: report once, from the lower slot. Coarser level: always
                // from the finer ball (the coarse one does not probe finer levels).
                if (l == li && t <= s) continue;
                const double reach = ri + balls.radius[t] + margin;
                if (cell.nearest(pos[t] - x).squaredNorm() <= reach * reach) found.push_back(t);
              }
            };
            // The 27 cells around, as 9 rows along z. (Their keys are distinct: offsets of
            // at most 2 never alias in 21 bits.)
            for (int di = -1; di <= 1; ++di)
              for (int dj = -1; dj <= 1; ++dj) {
                const std::int64_t i = L.offset(ci, di, 0), j = L.offset(cj, dj, 1);
                const std::uint64_t k0 = key_of(i, j, L.offset(ck, -1, 2)), k1 = key_of(i, j, ck),
                                    k2 = key_of(i, j, L.offset(ck, 1, 2));
                if (k1 == k0 + 1 && k2 == k1 + 1) {
                  visit(L.row(k0));
                } else {  // the row wraps in z's 21 bits, or through a periodic face
                  visit(L.cell(k0)), visit(L.cell(k1)), visit(L.cell(k2));
                }
              }
          }
          std::sort(found.begin(), found.end());
          for (std::uint32_t t : found) {
            const bool lower = balls.id[s] < balls.id[t];
            out.push_back({lower ? std::uint32_t(s) : t, lower ? t : std::uint32_t(s)});
          }
        }
      });
}

std::vector<std::array<std::uint32_t, 3>> BroadPhase::facet_pairs(
    const Balls& balls, const RebuildReference& pos, const std::vector<Wall>& walls,
    double margin) const {
  std::vector<std::array<std::uint32_t, 2>> facets;  // (wall, facet)
  for (std::size_t w = 0; w < walls.size(); ++w)
    for (std::size_t f = 0; f < walls[w].facet_count(); ++f)
      facets.push_back({std::uint32_t(w), std::uint32_t(f)});
  auto out = chunked<std::array<std::uint32_t, 3>>(
      facets.size(),
      [&](std::size_t lo, std::size_t hi, std::vector<std::array<std::uint32_t, 3>>& res) {
        for (std::size_t q = lo; q < hi; ++q) {
          const Wall& W = walls[facets[q][0]];
          const std::uint32_t f = facets[q][1];
          const Vec3 &a = W.vertex(f, 0), &b = W.vertex(f, 1), &c = W.vertex(f, 2);
          const Vec3 blo = a.cwiseMin(b).cwiseMin(c), bhi = a.cwiseMax(b).cwiseMax(c);
          // No point of the triangle is nearer than its plane: a cheap test that rejects
          // many balls of the facet's box before the closest point is worked out (a
          // third of the cost of a cylindrical vessel's facet search). Not for a nearly
          // degenerate facet, whose computed normal is mostly rounding; elsewhere the
          // slack covers the dot product's rounding, which grows with the distance from a.
          const Vec3 n = (b - a).cross(c - a);
          const bool plane_test = n.squaredNorm() > 1e-12 * (b - a).squaredNorm() * (c - a).squaredNorm();
          const double n2 = n.squaredNorm() * (1 + 1e-9);
          auto test = [&](std::uint32_t s) {
            const double reach = balls.radius[s] + margin, h = n.dot(pos[s] - a);
            if (plane_test && h * h > (reach * reach + 1e-20 * (pos[s] - a).squaredNorm()) * n2) return;
            const Vec3 p = closest_on_triangle(pos[s], a, b, c).p;
            if ((p - pos[s]).squaredNorm() <= reach * reach)
              res.push_back({s, facets[q][0], f});
          };
          for (const Level& L : levels_) {
            if (L.balls.empty()) continue;
            const double e = L.rmax + margin;
            std::int64_t lo3[3], hi3[3];
            double cells = 1;
            // (along a periodic axis the facet's box in unwrapped cells, wrapped per cell
            // below; walls themselves are not periodic)
            for (int d = 0; d < 3; ++d) {
              const double h = L.cells[d] ? L.size[d] : L.h, o = L.cells[d] ? L.lo[d] : 0;
              lo3[d] = cell_coord(blo[d] - e - o, h);
              hi3[d] = cell_coord(bhi[d] + e - o, h);
              cells *= double(hi3[d] - lo3[d] + 1);
            }
            if (cells > double(L.balls.size()) || cells > double(1u << 30)) {
              for (std::uint32_t s : L.balls) test(s);  // cheaper than probing the cells
              continue;
            }
            for (std::int64_t i = lo3[0]; i <= hi3[0]; ++i)
              for (std::int64_t j = lo3[1]; j <= hi3[1]; ++j)
                for (std::int64_t k = lo3[2]; k <= hi3[2]; ++k) {
                  auto [bb, be] = L.cell(key_of(L.offset(i, 0, 0), L.offset(j, 0, 1), L.offset(k, 0, 2)));
                  for (std::uint32_t t = bb; t < be; ++t) test(L.balls[t]);
                }
          }
        }
      });
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

void BroadPhase::take_pairs(BallBallPairs& out) {
  std::size_t total = 0;
  for (const auto& part : pairs_) total += part.size();
  out.resize(total);
  std::size_t p = 0;
  for (auto& part : pairs_) {
    for (const auto& [a, b] : part) out.a[p] = a, out.b[p] = b, ++p;
    part = std::vector<std::array<std::uint32_t, 2>>();
  }
  pairs_.clear();
}

}  // namespace talus
