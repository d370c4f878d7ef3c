#pragma once
// A flat joint's elements, as they are carried from step to step: per element its shear
// force (two components in the interface frame) and one byte of flags, its state and
// whether it slides. Up to three elements live inside the joint (the thesis's 1 x 3
// layout: no allocation and no pointer to follow in the force loop), with their flags in
// bytes the joint would otherwise pad; more go to one heap block, the forces then the
// flags. A 1 x 3 joint's elements take 56 B (72 as three 24-byte structs with 32-bit
// flags and a count).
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

  std::size_t size() const { return size_; }
  InPlane& fs(std::size_t e) { return forces()[e]; }
  const InPlane& fs(std::size_t e) const { return forces()[e]; }
  // state: 0 unbonded, 1 broken in tension, 2 in shear, 3 bonded (FlatJointModel)
  std::int32_t state(std::size_t e) const { return flags()[e] & kStateBits; }
  bool slip(std::size_t e) const { return (flags()[e] & kSlipBit) != 0; }
  void set(std::size_t e, std::int32_t state, bool slip) {
    flags()[e] = std::uint8_t((state & kStateBits) | (slip ? kSlipBit : 0));
  }
  // Bytes on the heap (none for up to kInline elements).
  std::size_t heap_bytes() const { return on_heap() ? heap_bytes(size_) : 0; }
  static bool valid_state(std::int64_t state) { return state >= 0 && state <= kStateBits; }

  // n elements in the given state, with no force and not sliding (the old ones dropped).
  void assign(std::size_t n, std::int32_t state) {
    release();
    allocate(n);
    for (std::size_t e = 0; e < n; ++e) fs(e) = {0, 0}, set(e, state, false);
  }
  // Keeps the first min(n, size) elements; new ones are unbonded, with no force.
  void resize(std::size_t n) {
    if (n == size_) return;
    FlatJointElements next;
    next.allocate(n);
    for (std::size_t e = 0; e < n; ++e) {
      const bool kept = e < size_;
      next.fs(e) = kept ? fs(e) : InPlane{0, 0};
      next.flags()[e] = kept ? flags()[e] : 0;
    }
    *this = std::move(next);
  }

 private:
  static constexpr std::uint8_t kStateBits = 3, kSlipBit = 4;

  bool on_heap() const { return size_ > kInline; }
  InPlane* forces() { return on_heap() ? f_.heap : f_.local; }
  const InPlane* forces() const { return on_heap() ? f_.heap : f_.local; }
  // on the heap the flags follow the forces
  std::uint8_t* flags() { return on_heap() ? reinterpret_cast<std::uint8_t*>(f_.heap + size_) : flags_; }
  const std::uint8_t* flags() const {
    return on_heap() ? reinterpret_cast<const std::uint8_t*>(f_.heap + size_) : flags_;
  }
  static std::size_t heap_bytes(std::size_t n) { return n * (sizeof(InPlane) + 1); }

  void allocate(std::size_t n) {  // on an empty set; a failed allocation leaves it empty
    if (n > kInline) f_.heap = static_cast<InPlane*>(::operator new(heap_bytes(n)));
    size_ = std::uint32_t(n);
  }
  void release() {
    if (on_heap()) ::operator delete(f_.heap);
    size_ = 0;
  }
  void copy_from(const FlatJointElements& o) {
    allocate(o.size_);
    if (on_heap()) std::memcpy(static_cast<void*>(f_.heap), o.f_.heap, heap_bytes(size_));
    else copy_inline(o);
  }
  void take(FlatJointElements& o) {  // o is left empty
    size_ = o.size_;
    if (on_heap()) f_.heap = o.f_.heap;
    else copy_inline(o);
    o.size_ = 0;
  }
  void copy_inline(const FlatJointElements& o) {
    std::memcpy(static_cast<void*>(f_.local), o.f_.local, sizeof(f_.local));
    std::memcpy(flags_, o.flags_, sizeof(flags_));
  }

  union Forces {
    Forces() : heap(nullptr) {}
    InPlane local[kInline];
    InPlane* heap;
  } f_;
  std::uint8_t flags_[kInline] = {0, 0, 0};
  std::uint32_t size_ = 0;
};

static_assert(sizeof(FlatJointElements) == 56, "three elements' forces and flags, and the count");

}  // namespace talus
