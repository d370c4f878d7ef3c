// Contact detection for the model: when to rebuild the candidate lists, how contacts
// keep their history across rebuilds, and the per-step narrow phase that creates and
// deletes contacts.
#include <omp.h>
#ifdef __GLIBC__
#include <malloc.h>
#endif

#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/error.hpp"
#include "core/model.hpp"
#include "detect/triangle.hpp"

namespace talus {

namespace {

// Runs body(lo, hi, t) on contiguous chunks, one per thread; per-thread outputs indexed
// by t concatenated in order give the same result for any thread count.
template <class F>
int run_chunks(std::size_t n, F&& body) {
  const int nt = omp_get_max_threads();
#pragma omp parallel num_threads(nt)
  {
    const int t = omp_get_thread_num(), nth = omp_get_num_threads();
    body(n * t / nth, n * (t + 1) / nth, t);
  }
  return nt;
}

std::uint64_t spread_bits(std::uint64_t v) {  // 21 bits -> every third bit
  v &= 0x1fffff;
  v = (v | v << 32) & 0x1f00000000ffffull;
  v = (v | v << 16) & 0x1f0000ff0000ffull;
  v = (v | v << 8) & 0x100f00f00f00f00full;
  v = (v | v << 4) & 0x10c30c30c30c30c3ull;
  v = (v | v << 2) & 0x1249249249249249ull;
  return v;
}

bool facets_share_vertex(const Wall& w, std::uint32_t f, std::uint32_t g) {
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (w.facets[f][i] == w.facets[g][j]) return true;
  return false;
}

}  // namespace

bool Model::rebuild_needed() const {
  if (need_rebuild_ || ref_pos_.size() != balls.size()) return true;
  const double half = 0.5 * skin_;
  double ball_max = 0;
  const std::size_t n = balls.size();
  // A ball that went through a periodic face moved little with respect to the other
  // balls, but a whole cell length with respect to the walls, which are not periodic.
  const PeriodicCell cell = domain.cell();
  double ball_raw = 0;
#pragma omp parallel for reduction(max : ball_max, ball_raw)
  for (std::size_t s = 0; s < n; ++s) {
    const Vec3 d = balls.pos[s] - ref_pos_[s];
    ball_max = std::max(ball_max, cell.nearest(d).squaredNorm());
    ball_raw = std::max(ball_raw, d.squaredNorm());
  }
  ball_max = std::sqrt(ball_max);
  ball_raw = std::sqrt(ball_raw);
  const double wall_max =
      wall_travel_.empty() ? 0.0 : *std::max_element(wall_travel_.begin(), wall_travel_.end());
  return ball_max > half || (!walls.empty() && ball_raw + wall_max > skin_);
}

void Model::reorder_balls() {
  const std::size_t n = balls.size();
  if (n < 2) return;
  Vec3 lo = balls.pos[0], hi = balls.pos[0];
  for (const auto& p : balls.pos) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  const Vec3 span = (hi - lo).cwiseMax(Vec3::Constant(1e-300));
  std::vector<std::pair<std::uint64_t, std::uint32_t>> code(n);
  for (std::size_t s = 0; s < n; ++s) {
    const Vec3 q = ((balls.pos[s] - lo).cwiseQuotient(span) * 2097151.0);
    code[s] = {spread_bits(std::uint64_t(q.x())) | spread_bits(std::uint64_t(q.y())) << 1 |
                   spread_bits(std::uint64_t(q.z())) << 2,
               std::uint32_t(s)};
  }
  std::sort(code.begin(), code.end());
  std::vector<std::uint32_t> order(n);
  for (std::size_t k = 0; k < n; ++k) order[k] = code[k].second;
  balls.permute(order);
}

void Model::rebuild(bool restoring, bool keep_order) {
  // (cleared at the end: a broad phase that throws, a periodic cell grown too small,
  // leaves the pairs freed below, and the next step must rebuild again)
  need_rebuild_ = true;
  if (skin_ <= 0) {
    if (skin > 0) {
      skin_ = skin;
    } else if (balls.size() > 0) {
      double sum = 0;
      for (double r : balls.radius) sum += r;
      skin_ = 0.2 * sum / double(balls.size());
    } else {
      skin_ = 0;
    }
  }
  if (!restoring && reorder_every > 0 && rebuilds_ > 0 && rebuilds_ % reorder_every == 0)
    reorder_balls();
  // The lists are built at the reference positions: a new reference (the positions,
  // rounded), or restoring, the saved one, so that they are the ones the saved run had
  // (with balls added since the saved run's last rebuild, the current positions: a
  // rebuild is pending then).
  if (!restoring) ref_pos_.set(balls.pos);
  const double margin = skin_ + assignment.max_gap() + 2 * ref_pos_.rounding();
  {
    // The broad phase's grids and pairs live only while the pairs are moved out (between
    // rebuilds they would cost some 50 B a grain in a bonded sample). The old pairs and
    // lists go first: contacts find their new pairs by their pieces' ids, and kept they
    // would sit beside the broad phase (the rebuild's peak: 70 B per grain above the
    // model's on the CF 3 core, now 3).
    bb_ = BallBallPairs(), bf_ = BallFacetPairs(), lists_ = BallPairLists();
    BroadPhase broad;
    broad.build(balls, ref_pos_, margin, domain.cell());
    broad.take_pairs(bb_);
    bf_.insert(broad.facet_pairs(balls, ref_pos_, walls, margin));
  }
  map_contacts_to_pairs(!keep_order);
  match_rules();
  if (!restoring) {
    std::fill(wall_travel_.begin(), wall_travel_.end(), 0.0);
    ++rebuilds_;
  }
  need_rebuild_ = false;
}

// Sorts the ball-ball pairs by piece 1 and then piece 2's id (before any contact is
// mapped to them: only a and b hold anything) and lists them per ball (BallPairLists);
// ball-facet pairs by (wall id, facet). Force sums then do not depend on storage order.
static void build_lists(const Balls& balls, const std::vector<Wall>& walls, BallBallPairs& bb,
                        const BallFacetPairs& bf, BallPairLists& L) {
  const std::size_t n = balls.size(), np = bb.size();
  L.first.assign(n + 1, 0);
  for (std::size_t p = 0; p < np; ++p) ++L.first[bb.a[p] + 1];
  std::partial_sum(L.first.begin(), L.first.end(), L.first.begin());
  // In place, by piece 1: each swap puts a pair into the next free place of its ball's
  // range (no copy of the columns at the rebuild's peak), then each range by partner id.
  std::vector<std::uint32_t> next(L.first.begin(), L.first.end() - 1);
  for (std::uint32_t s = 0; s < n; ++s)
    while (next[s] < L.first[s + 1]) {
      const std::uint32_t p = next[s], d = bb.a[p];
      if (d == s) {
        ++next[s];
        continue;
      }
      const std::uint32_t q = next[d]++;
      std::swap(bb.a[p], bb.a[q]);
      std::swap(bb.b[p], bb.b[q]);
    }
  const auto& id = balls.id;
#pragma omp parallel for schedule(static)
  for (std::size_t s = 0; s < n; ++s)
    std::sort(bb.b.begin() + L.first[s], bb.b.begin() + L.first[s + 1],
              [&](std::uint32_t x, std::uint32_t y) { return id[x] < id[y]; });
  L.second_start.assign(n + 1, 0);
  for (std::size_t p = 0; p < np; ++p) ++L.second_start[bb.b[p] + 1];
  std::partial_sum(L.second_start.begin(), L.second_start.end(), L.second_start.begin());
  L.second.resize(np);
  next.assign(L.second_start.begin(), L.second_start.end() - 1);
  for (std::uint32_t p = 0; p < np; ++p) L.second[next[bb.b[p]]++] = p;
  L.bf_start.assign(n + 1, 0);
  for (std::size_t p = 0; p < bf.size(); ++p) ++L.bf_start[bf.ball[p] + 1];
  std::partial_sum(L.bf_start.begin(), L.bf_start.end(), L.bf_start.begin());
  L.bf.resize(bf.size());
  std::iota(L.bf.begin(), L.bf.end(), 0u);  // bf pairs are sorted by ball slot already
#pragma omp parallel for schedule(static)
  for (std::size_t s = 0; s < n; ++s) {
    std::sort(L.second.begin() + L.second_start[s], L.second.begin() + L.second_start[s + 1],
              [&](std::uint32_t x, std::uint32_t y) { return id[bb.a[x]] < id[bb.a[y]]; });
    std::sort(L.bf.begin() + L.bf_start[s], L.bf.begin() + L.bf_start[s + 1],
              [&](std::uint32_t x, std::uint32_t y) {
                const WallId wx = walls[bf.wall[x]].id, wy = walls[bf.wall[y]].id;
                return wx != wy ? wx < wy : bf.facet[x] < bf.facet[y];
              });
  }
}

void Model::map_contacts_to_pairs(bool sort) {
  auto find_pair = [&](const ContactCommon& c) -> std::int64_t {
    const auto sa = balls.find(c.id1);
    if (!sa) return -1;
    if (c.type == ContactType::BallBall) {
      if (!balls.find(c.piece2)) return -1;
      // (piece 2 has the higher id: among the pairs of piece 1's range)
      auto b = bb_.b.begin() + lists_.first[*sa], e = bb_.b.begin() + lists_.first[*sa + 1];
      auto it = std::lower_bound(b, e, c.piece2, [&](std::uint32_t t, std::uint64_t id) { return balls.id[t] < id; });
      return it != e && balls.id[*it] == c.piece2 ? std::int64_t(it - bb_.b.begin()) : -1;
    }
    const WallId wid = key_wall(c.piece2);
    const std::uint32_t facet = key_facet(c.piece2);
    for (std::uint32_t k = lists_.bf_start[*sa]; k < lists_.bf_start[*sa + 1]; ++k) {
      const std::uint32_t p = lists_.bf[k];
      if (walls[bf_.wall[p]].id == wid && bf_.facet[p] == facet) return p;
    }
    return -1;
  };

  for (int pass = 0; pass < 2; ++pass) {
    build_lists(balls, walls, bb_, bf_, lists_);
    // Contacts whose pieces are out of reach: persistent ones (bonds) get their pair
    // added back; the others are gone.
    bool added = false;
    std::vector<std::array<std::uint32_t, 2>> kept;         // ball-ball pairs added back
    std::vector<std::array<std::uint32_t, 3>> kept_facets;  // ball-facet ones (ball, wall, facet)
    for (std::uint8_t g = 0; g < groups_.size(); ++g) {
      auto& G = *groups_[g];
      for (std::size_t i = G.size(); i-- > 0;) {
        const ContactCommon& c = G.common[i];
        if (find_pair(c) >= 0) continue;
        const auto sa = balls.find(c.id1);
        const bool pieces_exist =
            sa && (c.type == ContactType::BallBall ? balls.exists(c.piece2)
                                                    : key_wall(c.piece2) < wall_slot_.size() &&
                                                          wall_slot_[key_wall(c.piece2)] != 0xffffffffu);
        if (pass == 0 && pieces_exist && G.persistent(std::uint32_t(i))) {
          if (c.type == ContactType::BallBall) {
            kept.push_back({*sa, balls.slot(c.piece2)});
          } else {
            // (inserted after the scan: an insertion now would move the pairs the lists
            // of this pass point at, and the contacts still to look up would miss theirs)
            kept_facets.push_back({*sa, std::uint32_t(wall_index(key_wall(c.piece2))), key_facet(c.piece2)});
          }
          added = true;
        } else if (pass == 1 || !G.persistent(std::uint32_t(i)) || !pieces_exist) {
          events_.push_back({ContactEvent::Deleted, c.type, c.id1, c.piece2, g});
          G.remove(std::uint32_t(i));
        }
      }
    }
    // The second pass lists the pairs anew: these lists go before the pairs grow, and the
    // heap they and the pairs' old arrays leave goes back to the system (glibc would keep
    // it: 40 B per grain of the CF 3 core at the restore's peak).
    if (added) lists_ = BallPairLists();
    bb_.append(kept);
    bf_.insert(std::move(kept_facets));
#ifdef __GLIBC__
    if (added) malloc_trim(0);
#endif
    if (!added) break;
  }
  bb_.columns();
  for (std::uint8_t g = 0; g < groups_.size(); ++g) {
    auto& G = *groups_[g];
    for (auto& c : G.common) c.pair = std::uint32_t(find_pair(c));
    // Contacts in pair order (pairs follow the balls' storage order): the force loop then
    // walks the balls, and the gather the contacts, nearly in storage order. Contacts
    // made since the last rebuild were appended, and deletions moved the last into the
    // gap. A restore keeps the saved order, so that it continues as the saved run did.
    auto before = [](const ContactCommon& x, const ContactCommon& y) {
      return std::pair(x.type, x.pair) < std::pair(y.type, y.pair);
    };
    // (bonded samples, whose contacts rarely change, mostly skip the sort)
    if (sort && !std::is_sorted(G.common.begin(), G.common.end(), before)) {
      // Each contact's place: the rank of its pair among the group's, ball-ball pairs
      // first, kept in the pairs' contact column until the loop below sets it (no array
      // of contacts' worth beside them at the rebuild's peak).
      constexpr std::int32_t kMarked = -2;
      for (const auto& c : G.common) (c.type == ContactType::BallBall ? bb_.contact : bf_.contact)[c.pair] = kMarked;
      std::int32_t rank = 0;
      for (auto* column : {&bb_.contact, &bf_.contact})
        for (auto& x : *column)
          if (x == kMarked) x = rank++;
      G.permute(bb_.contact, bf_.contact);
    }
    for (std::uint32_t i = 0; i < G.size(); ++i) {
      const ContactCommon& c = G.common[i];
      const std::uint32_t p = c.pair;
      auto& contact = c.type == ContactType::BallBall ? bb_.contact : bf_.contact;
      auto& model = c.type == ContactType::BallBall ? bb_.model : bf_.model;
      contact[p] = std::int32_t(i);
      model[p] = g;
    }
  }
}

void Model::match_rules() {
  // Existing contacts keep their model but take the rule that now matches them (its
  // creation gap decides when they end); rules may have been removed.
  for (auto& g : groups_)
    for (auto& c : g->common) {
      const auto sa = balls.find(c.id1);
      if (!sa) continue;
      if (c.type == ContactType::BallBall) {
        if (auto sb = balls.find(c.piece2))
          c.rule = assignment.match(c.type, balls.groups[*sa], balls.groups[*sb]);
      } else if (key_wall(c.piece2) < wall_slot_.size() && wall_slot_[key_wall(c.piece2)] != 0xffffffffu) {
        c.rule = assignment.match(c.type, balls.groups[*sa], walls[wall_slot_[key_wall(c.piece2)]].groups);
      }
    }
#pragma omp parallel for schedule(static)
  for (std::size_t p = 0; p < bb_.size(); ++p)
    bb_.rule[p] = assignment.match(ContactType::BallBall, balls.groups[bb_.a[p]], balls.groups[bb_.b[p]]);
#pragma omp parallel for schedule(static)
  for (std::size_t p = 0; p < bf_.size(); ++p)
    bf_.rule[p] = assignment.match(ContactType::BallFacet, balls.groups[bf_.ball[p]],
                                   walls[bf_.wall[p]].groups);
  rules_dirty_ = false;
}

void Model::narrow_phase() {
  // Actions found in parallel, applied serially in pair order. A pair's rule is its
  // contact's rule (match_rules keeps them equal), so the creation gap that ends a
  // contact is read from the pair, not from the contact's storage.
  enum : std::uint32_t { kCreate = 0, kDelete = 1 };
  const PeriodicCell cell = domain.cell();
  std::vector<std::vector<std::uint32_t>> bb_act(omp_get_max_threads()), bf_act(bb_act.size());
  run_chunks(bb_.size(), [&](std::size_t lo, std::size_t hi, int t) {
    for (std::size_t p = lo; p < hi; ++p) {
      const std::int32_t c = bb_.contact[p];
      // a bond stays whatever the distance: most pairs of a bonded sample end here
      if (c >= 0 && bb_.persistent[p]) continue;
      const std::uint32_t a = bb_.a[p], b = bb_.b[p];
      // gap <= g compared as squared distances: no square root per candidate pair
      const double d2 = cell.nearest(balls.pos[b] - balls.pos[a]).squaredNorm();
      const double rsum = balls.radius[a] + balls.radius[b];
      auto within = [&](double g) { return rsum + g >= 0 && d2 <= (rsum + g) * (rsum + g); };
      const double gap = assignment.rule(bb_.rule[p]).gap;
      if (c < 0) {
        // pebbles of one clump do not touch each other
        if (balls.clump[a] >= 0 && balls.clump[a] == balls.clump[b]) continue;
        if (within(gap)) bb_act[t].push_back(std::uint32_t(p) << 1 | kCreate);
      } else if (!within(gap) && !groups_[bb_.model[p]]->persistent(c)) {
        bb_act[t].push_back(std::uint32_t(p) << 1 | kDelete);
      }
    }
  });
  run_chunks(bf_.size(), [&](std::size_t lo, std::size_t hi, int t) {
    for (std::size_t p = lo; p < hi; ++p) {
      const Wall& W = walls[bf_.wall[p]];
      const std::uint32_t f = bf_.facet[p];
      const Vec3& x = balls.pos[bf_.ball[p]];
      const ClosestPoint cp = closest_on_triangle(x, W.vertex(f, 0), W.vertex(f, 1), W.vertex(f, 2));
      const double d = (cp.p - x).norm();
      double gap = d - balls.radius[bf_.ball[p]];
      if (W.one_sided && (x - cp.p).dot(W.normal[f]) < 0) gap = kInf;
      // An edge or vertex shared with a neighbour belongs to the neighbour when it is
      // closer, or as close and sees the point on a lower feature (face before edge
      // before vertex: rounding can put a point on the shared edge for one facet and just
      // inside the face for the other), or on the same feature with a lower index. One
      // contact per feature, whichever facet asks.
      const double tol = 1e-12 * (d + balls.radius[bf_.ball[p]]);
      auto rank = [](Feature ft) { return ft == Feature::Face ? 0 : ft <= Feature::Edge2 ? 1 : 2; };
      auto neighbour_owns = [&](std::uint32_t g) {
        const ClosestPoint cg = closest_on_triangle(x, W.vertex(g, 0), W.vertex(g, 1), W.vertex(g, 2));
        const double dg = (cg.p - x).norm();
        if (dg < d - tol) return true;
        if (dg > d + tol) return false;
        const int rg = rank(cg.feature), rf = rank(cp.feature);
        return rg < rf || (rg == rf && g < f);
      };
      if (cp.feature >= Feature::Edge0 && cp.feature <= Feature::Edge2) {
        const std::int32_t g = W.edge_neighbor[f][int(cp.feature) - int(Feature::Edge0)];
        if (g >= 0 && neighbour_owns(std::uint32_t(g))) gap = kInf;
      } else if (cp.feature >= Feature::Vertex0) {
        const std::uint32_t v = W.facets[f][int(cp.feature) - int(Feature::Vertex0)];
        for (std::uint32_t k = W.vertex_facet_start[v]; k < W.vertex_facet_start[v + 1]; ++k) {
          const std::uint32_t g = W.vertex_facet[k];
          if (g != f && neighbour_owns(g)) {
            gap = kInf;
            break;
          }
        }
      }
      bf_.closest[p] = cp.p;
      const std::int32_t c = bf_.contact[p];
      if (c < 0) {
        if (gap <= assignment.rule(bf_.rule[p]).gap) bf_act[t].push_back(std::uint32_t(p) << 1 | kCreate);
      } else if (gap > assignment.rule(bf_.rule[p]).gap && !bf_.persistent[p] &&
                 !groups_[bf_.model[p]]->persistent(c)) {
        bf_act[t].push_back(std::uint32_t(p) << 1 | kDelete);
      }
    }
  });

  for (const auto& part : bb_act)
    for (std::uint32_t a : part) {
      const std::uint32_t p = a >> 1;
      if ((a & 1) == kCreate)
        create_contact(ContactType::BallBall, p);
      else
        delete_contact(bb_.model[p], std::uint32_t(bb_.contact[p]));
    }

  // Ball-facet: a contact that leaves a facet for a neighbouring facet of the same wall
  // in the same step moves there with its history (a ball rolling across facet edges).
  std::vector<std::uint32_t> dels, news;
  for (const auto& part : bf_act)
    for (std::uint32_t a : part) ((a & 1) == kCreate ? news : dels).push_back(a >> 1);
  std::vector<bool> moved(dels.size(), false);
  for (std::uint32_t p : news) {
    bool done = false;
    for (std::size_t k = 0; k < dels.size() && !done; ++k) {
      const std::uint32_t q = dels[k];
      if (moved[k] || bf_.ball[q] != bf_.ball[p] || bf_.wall[q] != bf_.wall[p]) continue;
      const std::uint8_t g = bf_.model[q];
      const std::int32_t c = bf_.contact[q];
      if (groups_[g]->common[c].rule != bf_.rule[p] ||
          !facets_share_vertex(walls[bf_.wall[p]], bf_.facet[p], bf_.facet[q]))
        continue;
      ContactCommon& cc = groups_[g]->common[c];
      cc.pair = p;
      cc.piece2 = facet_key(walls[bf_.wall[p]].id, bf_.facet[p]);
      bf_.contact[p] = c;
      bf_.model[p] = g;
      bf_.contact[q] = kNoContact;
      moved[k] = done = true;
    }
    if (!done) create_contact(ContactType::BallFacet, p);
  }
  for (std::size_t k = 0; k < dels.size(); ++k)
    if (!moved[k]) delete_contact(bf_.model[dels[k]], std::uint32_t(bf_.contact[dels[k]]));
}

void Model::create_contact(ContactType t, std::uint32_t p) {
  const bool bb = t == ContactType::BallBall;
  const std::uint16_t rule_index = bb ? bb_.rule[p] : bf_.rule[p];
  const ContactRule& rule = assignment.rule(rule_index);
  const std::uint32_t sa = bb ? bb_.a[p] : bf_.ball[p];
  ContactCommon c;
  c.id1 = std::uint32_t(balls.id[sa]);  // (ids fit: kMaxBallId)
  c.type = t;
  c.rule = rule_index;
  c.pair = p;
  InitContext ic;
  ic.type = t;
  ic.r1 = balls.radius[sa];
  ic.m1 = balls.mass(sa);
  auto ball_lookup = [this](std::uint32_t s) {
    return [this, s](std::string_view name) -> std::optional<double> {
      const auto* col = balls.find_attribute(std::string(name));
      if (!col) return std::nullopt;
      return (*col)[s];
    };
  };
  PieceLookup l2;
  if (bb) {
    const std::uint32_t sb = bb_.b[p];
    c.piece2 = balls.id[sb];
    ic.r2 = balls.radius[sb];
    ic.m2 = balls.mass(sb);
    l2 = ball_lookup(sb);
  } else {
    const Wall& w = walls[bf_.wall[p]];
    c.piece2 = facet_key(w.id, bf_.facet[p]);
    ic.r2 = 0;
    ic.m2 = kInf;
    l2 = [&w](std::string_view name) -> std::optional<double> {
      auto it = w.attributes.find(std::string(name));
      if (it == w.attributes.end()) return std::nullopt;
      return it->second;
    };
  }
  const std::uint32_t idx = groups_[rule.model]->create(c, rule, ic, ball_lookup(sa), l2);
  (bb ? bb_.contact : bf_.contact)[p] = std::int32_t(idx);
  (bb ? bb_.model : bf_.model)[p] = rule.model;
  (bb ? bb_.persistent : bf_.persistent)[p] = 0;
  events_.push_back({ContactEvent::Created, t, c.id1, c.piece2, rule.model});
}

void Model::delete_contact(std::uint8_t g, std::uint32_t i) {
  auto& G = *groups_[g];
  const ContactCommon c = G.common[i];
  auto& pairs_contact = c.type == ContactType::BallBall ? bb_.contact : bf_.contact;
  if (c.pair < pairs_contact.size() && pairs_contact[c.pair] == std::int32_t(i)) {
    pairs_contact[c.pair] = kNoContact;
    (c.type == ContactType::BallBall ? bb_.persistent : bf_.persistent)[c.pair] = 0;
  }
  G.remove(i);
  if (i < G.size()) {
    const ContactCommon& m = G.common[i];
    auto& mc = m.type == ContactType::BallBall ? bb_.contact : bf_.contact;
    if (m.pair < mc.size()) mc[m.pair] = std::int32_t(i);
  }
  events_.push_back({ContactEvent::Deleted, c.type, c.id1, c.piece2, g});
}

void Model::reassign_contacts() {
  for (std::uint8_t g = 0; g < groups_.size(); ++g)
    for (std::size_t i = groups_[g]->size(); i-- > 0;) delete_contact(g, std::uint32_t(i));
  rules_changed();
  if (balls.size() > 0) update_forces();
}

}  // namespace talus
