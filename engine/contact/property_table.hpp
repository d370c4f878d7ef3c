#pragma once
// The property sets of one contact model's contacts, each kept once: a contact holds the
// index of its set. A sample's joints usually share their micro-properties (PFC sets them
// per group), so a flat joint keeps 4 bytes instead of 80, and the force loop reads one
// small, cached table (docs/performance.md). Scatter gives each contact its own set.
// Sets are found by value (open addressing over their bytes); sets no contact uses any
// more are dropped by compact().
#include <cstdint>
#include <cstring>
#include <type_traits>
#include <vector>

namespace talus {

template <class P>
class PropertyTable {
  static_assert(std::is_trivially_copyable_v<P>, "sets are compared and hashed as bytes");

 public:
  // Set 0 is `defaults`, and stays so.
  explicit PropertyTable(const P& defaults) : defaults_(defaults) { reset(); }

  const P& operator[](std::uint32_t i) const { return sets_[i]; }
  std::size_t size() const { return sets_.size(); }
  std::size_t held_bytes() const { return sets_.capacity() * sizeof(P) + slots_.capacity() * sizeof(std::uint32_t); }

  // The index of the set equal to p (byte for byte), added if new.
  std::uint32_t intern(const P& p) {
    if (2 * (sets_.size() + 1) > slots_.size()) grow();
    std::size_t s = hash(p) & (slots_.size() - 1);
    for (; slots_[s] != 0; s = (s + 1) & (slots_.size() - 1))
      if (std::memcmp(&sets_[slots_[s] - 1], &p, sizeof(P)) == 0) return slots_[s] - 1;
    sets_.push_back(p);
    slots_[s] = std::uint32_t(sets_.size());
    return std::uint32_t(sets_.size() - 1);
  }

  // Keeps the defaults and the sets in use: index(i) is a reference to contact i's
  // index, for i < n, rewritten to the set's new place (in order of first use).
  template <class F>
  void compact(std::size_t n, F&& index) {
    constexpr std::uint32_t kNone = 0xffffffffu;
    std::vector<std::uint32_t> to(sets_.size(), kNone);
    std::vector<P> old = std::move(sets_);
    reset();
    to[0] = 0;
    for (std::size_t i = 0; i < n; ++i) {
      std::uint32_t& x = index(i);
      if (to[x] == kNone) to[x] = intern(old[x]);
      x = to[x];
    }
  }

  // Back to the defaults alone (every index must be reset to 0 with it).
  void reset() {
    sets_.clear();
    slots_.assign(16, 0);
    intern(defaults_);
  }

 private:
  static std::size_t hash(const P& p) {  // FNV-1a
    unsigned char b[sizeof(P)];
    std::memcpy(b, &p, sizeof(P));
    std::uint64_t h = 1469598103934665603ull;
    for (unsigned char c : b) h = (h ^ c) * 1099511628211ull;
    return std::size_t(h ^ (h >> 29));
  }
  void grow() {
    slots_.assign(2 * slots_.size(), 0);
    for (std::uint32_t i = 0; i < sets_.size(); ++i) {
      std::size_t s = hash(sets_[i]) & (slots_.size() - 1);
      while (slots_[s] != 0) s = (s + 1) & (slots_.size() - 1);
      slots_[s] = i + 1;
    }
  }
  P defaults_;
  std::vector<P> sets_;
  std::vector<std::uint32_t> slots_;  // set index + 1; 0 empty
};

}  // namespace talus
