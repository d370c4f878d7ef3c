#pragma once
// A flat joint's elements, as they are carried from step to step: per element its shear
// force (two components in the interface frame) and one byte of flags, its state and
// whether it slides. Up to three elements live inside the joint (the thesis's 1 x 3
// layout: no allocation and no pointer to follow in the force loop), with their flags in
// bytes the joint would otherwise pad, and one byte counts them; more go to one heap
// block, the count, the forces, then the flags. A 1 x 3 joint's elements take 52 B (72 as
// three 24-byte structs with 32-bit flags and a count); the 4 bytes of padding after
// them are free for the joint's own use (kDataBytes, [[no_unique_address]]).
#include <cstdint>
#include <cstring>

#include "contact/field.hpp"

namespace talus {

class FlatJointElements {
 public:
  static constexpr std::uint32_t kInline = 3;

  FlatJointElements() = default;
  FlatJointElements(const FlatJointElements& o) { copy_from(o); }
  FlatJointElements(FlatJointElements&& o) noexcept { take(o); }
  FlatJointElements& operator=(const FlatJointElements& o) {
    if (this != &o) release(), copy_from(o);
    return *this;
  }
  FlatJointElements& operator=(FlatJointElements&& o) noexcept {
    if (this != &o) release(), take(o);
    return *this;
  }
  ~FlatJointElements() { release(); }

  std::size_t size() const { return on_heap() ? heap_count() : count_; }
  InPlane& fs(std::size_t e) { return forces()[e]; }
  const InPlane& fs(std::size_t e) const { return forces()[e]; }
  // state: 0 unbonded, 1 broken in tension, 2 in shear, 3 bonded (FlatJointModel)
  std::int32_t state(std::size_t e) const { return flags()[e] & kStateBits; }
  bool slip(std::size_t e) const { return (flags()[e] & kSlipBit) != 0; }
  void set(std::size_t e, std::int32_t state, bool slip) {
    flags()[e] = std::uint8_t((state & kStateBits) | (slip ? kSlipBit : 0));
  }
  // How many elements are in the given state.
  std::size_t count(std::int32_t state) const {
    std::size_t k = 0;
    const std::uint8_t* f = flags();
    for (std::size_t e = 0, n = size(); e < n; ++e) k += (f[e] & kStateBits) == state;
    return k;
  }
  // Bytes on the heap (none for up to kInline elements).
  std::size_t heap_bytes() const { return on_heap() ? heap_bytes(heap_count()) : 0; }
  static bool valid_state(std::int64_t state) { return state >= 0 && state <= kStateBits; }

  // n elements in the given state, with no force and not sliding (the old ones dropped).
  void assign(std::size_t n, std::int32_t state) {
    release();
    allocate(n);
    for (std::size_t e = 0; e < n; ++e) fs(e) = {0, 0}, set(e, state, false);
  }
  // Keeps the first min(n, size) elements; new ones are unbonded, with no force.
  void resize(std::size_t n) {
    const std::size_t had = size();
    if (n == had) return;
    FlatJointElements next;
    next.allocate(n);
    for (std::size_t e = 0; e < n; ++e) {
      const bool kept = e < had;
      next.fs(e) = kept ? fs(e) : InPlane{0, 0};
      next.flags()[e] = kept ? flags()[e] : 0;
    }
    *this = std::move(next);
  }

 private:
  static constexpr std::uint8_t kStateBits = 3, kSlipBit = 4;
  static constexpr std::uint8_t kOnHeap = 0xff;  // count_ of a heap block, which holds the count
  static constexpr std::size_t kHeader = sizeof(std::size_t);

  bool on_heap() const { return count_ == kOnHeap; }
  std::size_t heap_count() const {
    std::size_t n;
    std::memcpy(&n, reinterpret_cast<const unsigned char*>(f_.heap) - kHeader, sizeof n);
    return n;
  }
  InPlane* forces() { return on_heap() ? f_.heap : f_.local; }
  const InPlane* forces() const { return on_heap() ? f_.heap : f_.local; }
  // on the heap the flags follow the forces
  std::uint8_t* flags() { return on_heap() ? reinterpret_cast<std::uint8_t*>(f_.heap + heap_count()) : flags_; }
  const std::uint8_t* flags() const {
    return on_heap() ? reinterpret_cast<const std::uint8_t*>(f_.heap + heap_count()) : flags_;
  }
  static std::size_t heap_bytes(std::size_t n) { return kHeader + n * (sizeof(InPlane) + 1); }

  void allocate(std::size_t n) {  // on an empty set; a failed allocation leaves it empty
    if (n > kInline) {
      auto* block = static_cast<unsigned char*>(::operator new(heap_bytes(n)));
      std::memcpy(block, &n, sizeof n);
      f_.heap = reinterpret_cast<InPlane*>(block + kHeader);
      count_ = kOnHeap;
    } else {
      count_ = std::uint8_t(n);
    }
  }
  void release() {
    if (on_heap()) ::operator delete(reinterpret_cast<unsigned char*>(f_.heap) - kHeader);
    count_ = 0;
  }
  void copy_from(const FlatJointElements& o) {
    const std::size_t n = o.size();
    allocate(n);
    if (on_heap()) std::memcpy(static_cast<void*>(f_.heap), o.f_.heap, heap_bytes(n) - kHeader);
    else copy_inline(o);
  }
  void take(FlatJointElements& o) {  // o is left empty
    count_ = o.count_;
    if (on_heap()) f_.heap = o.f_.heap;
    else copy_inline(o);
    o.count_ = 0;
  }
  void copy_inline(const FlatJointElements& o) {
    std::memcpy(static_cast<void*>(f_.local), o.f_.local, sizeof(f_.local));
    std::memcpy(flags_, o.flags_, sizeof(flags_));
  }

  union Forces {
    Forces() : heap(nullptr) {}
    InPlane local[kInline];
    InPlane* heap;  // after the count, kHeader bytes into its block
  } f_;
  std::uint8_t flags_[kInline] = {0, 0, 0};
  std::uint8_t count_ = 0;  // elements inside, or kOnHeap

 public:
  // Bytes it uses: a state may put a member of 4 bytes or less in the rest of its size
  // ([[no_unique_address]]), which the registry's check of declared bytes accounts for.
  static constexpr std::size_t kDataBytes = sizeof(Forces) + kInline + 1;
};

static_assert(sizeof(FlatJointElements) == 56 && FlatJointElements::kDataBytes == 52,
              "three elements' forces and flags, and the count, in 52 of its 56 bytes");

}  // namespace talus
