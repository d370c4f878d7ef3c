#include "core/balls.hpp"

#include <algorithm>

#include "core/error.hpp"
#include "core/memory_use.hpp"

namespace talus {

template <class Self, class F>
void Balls::for_each_column(Self& b, F&& f) {
  f(b.id); f(b.pos); f(b.vel); f(b.spin); f(b.force); f(b.moment); f(b.applied_force);
  f(b.applied_moment); f(b.disp); f(b.radius); f(b.density); f(b.damp);
  f(b.fix); f(b.flags); f(b.groups); f(b.clump);
  for (auto& [name, col] : b.attrs_) f(col);
}

std::size_t Balls::held_bytes() const {
  std::size_t n = talus::held_bytes(slot_of_id_);
  for_each_column(*this, [&](const auto& col) { n += talus::held_bytes(col); });
  return n;
}

namespace {
void check_ball(const Vec3& pos, double radius, double density, const Vec3& vel, const Vec3& spin, double damp) {
  const std::string obj = "ball";
  require_finite(obj, "position", pos);
  require_positive(obj, "radius", radius);
  require_positive(obj, "density", density);
  require_finite(obj, "velocity", vel);
  require_finite(obj, "spin", spin);
  require_range(obj, "damp", damp, 0.0, 1.0);
}
}  // namespace

void Balls::adopt(std::vector<BallId> ids) {
  const std::size_t n = ids.size();
  if (size() != 0 || !attrs_.empty()) throw Error("balls: adopt needs an empty set of balls");
  id = std::move(ids);
  for_each_column(*this, [&](const auto& col) {
    const void* c = &col;
    const bool optional = c == &applied_force || c == &applied_moment;
    if (col.size() != n && !(optional && col.empty()))
      throw Error("balls: a column of " + std::to_string(col.size()) + " rows for " + std::to_string(n) + " balls");
  });
  if (applied_force.size() != applied_moment.size()) throw Error("balls: applied force and moment columns differ");
  const BallId top = n ? *std::max_element(id.begin(), id.end()) : 0;
  try {
    if (top > kMaxBallId) throw Error("ball id " + std::to_string(top) + " is beyond the largest, 2^32 - 1");
    slot_of_id_.assign(std::size_t(top) + 1, kNoSlot);  // (exactly: no growth by doubling)
    for (std::size_t s = 0; s < n; ++s) {
      check_ball(pos[s], radius[s], density[s], vel[s], spin[s], damp[s]);
      const BallId bid = id[s];
      if (bid == 0) throw Error("ball id 0 is not an id");
      if (slot_of_id_[bid] != kNoSlot) throw Error("ball " + std::to_string(bid) + ": id in use");
      slot_of_id_[bid] = std::uint32_t(s);
      next_id_ = std::max(next_id_, bid + 1);
    }
  } catch (...) {
    // no balls rather than columns without a consistent index (the caller had none)
    for_each_column(*this, [](auto& col) { col = std::decay_t<decltype(col)>(); });
    slot_of_id_ = std::vector<std::uint32_t>();
    next_id_ = 1;
    throw;
  }
}

BallId Balls::create(const BallSpec& s, BallId forced_id) {
  check_ball(s.pos, s.radius, s.density, s.vel, s.spin, s.damp);
  const BallId bid = forced_id ? forced_id : next_id_;
  if (bid > kMaxBallId)
    throw Error("ball id " + std::to_string(bid) + " is beyond the largest, 2^32 - 1 (ids are not reused)");
  if (forced_id) {
    if (exists(forced_id)) throw Error("ball " + std::to_string(forced_id) + ": id in use");
    next_id_ = std::max(next_id_, forced_id + 1);
  } else {
    ++next_id_;
  }
  id.push_back(bid);
  pos.push_back(s.pos);
  vel.push_back(s.vel);
  spin.push_back(s.spin);
  force.push_back(Vec3::Zero());
  moment.push_back(Vec3::Zero());
  if (has_applied()) applied_force.push_back(Vec3::Zero()), applied_moment.push_back(Vec3::Zero());
  disp.push_back(Vec3::Zero());
  radius.push_back(s.radius);
  density.push_back(s.density);
  damp.push_back(s.damp);
  fix.push_back(0);
  flags.push_back(0);
  groups.push_back(s.groups);
  clump.push_back(-1);
  for (auto& [name, col] : attrs_) col.push_back(0.0);
  if (slot_of_id_.size() <= bid) slot_of_id_.resize(bid + 1, kNoSlot);
  slot_of_id_[bid] = static_cast<std::uint32_t>(id.size() - 1);
  return bid;
}

void Balls::remove(BallId bid) {
  const std::uint32_t s = slot(bid);
  const std::uint32_t last = static_cast<std::uint32_t>(size() - 1);
  for_each_column(*this, [&](auto& col) {
    if (col.empty()) return;  // (absent applied loads)
    col[s] = col[last];
    col.pop_back();
  });
  slot_of_id_[bid] = kNoSlot;
  if (s != last) slot_of_id_[id[s]] = s;
}

std::optional<std::uint32_t> Balls::find(BallId bid) const {
  if (bid >= slot_of_id_.size() || slot_of_id_[bid] == kNoSlot) return std::nullopt;
  return slot_of_id_[bid];
}

std::uint32_t Balls::slot(BallId bid) const {
  if (auto s = find(bid)) return *s;
  throw Error("ball " + std::to_string(bid) + ": no such ball (deleted or never created)");
}

void Balls::set_radius(std::uint32_t s, double r) {
  require_positive("ball " + std::to_string(id[s]), "radius", r);
  radius[s] = r;
}

void Balls::set_density(std::uint32_t s, double rho) {
  require_positive("ball " + std::to_string(id[s]), "density", rho);
  density[s] = rho;
}

void Balls::set_damp(std::uint32_t s, double d) {
  require_range("ball " + std::to_string(id[s]), "damp", d, 0.0, 1.0);
  damp[s] = d;
}

std::vector<double>& Balls::attribute(const std::string& name) {
  auto it = attrs_.find(name);
  if (it == attrs_.end()) {
    if (name.empty()) throw Error("ball: an attribute name must not be empty");
    it = attrs_.emplace(name, std::vector<double>(size(), 0.0)).first;
  }
  return it->second;
}

const std::vector<double>* Balls::find_attribute(const std::string& name) const {
  auto it = attrs_.find(name);
  return it == attrs_.end() ? nullptr : &it->second;
}

void Balls::use_applied() {
  if (has_applied() || size() == 0) return;
  applied_force.assign(size(), Vec3::Zero());
  applied_moment.assign(size(), Vec3::Zero());
}

void Balls::permute(const std::vector<std::uint32_t>& order) {
  for_each_column(*this, [&](auto& col) {
    if (col.empty()) return;  // (absent applied loads)
    auto copy = col;
    for (std::size_t k = 0; k < order.size(); ++k) col[k] = copy[order[k]];
  });
  for (std::size_t k = 0; k < id.size(); ++k) slot_of_id_[id[k]] = static_cast<std::uint32_t>(k);
}

}  // namespace talus
