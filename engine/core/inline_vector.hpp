#pragma once
// A vector that keeps up to N elements inside itself and only larger counts on the heap:
// a flat joint's usual 3 elements then sit in its contact's state, with no allocation, no
// allocator header and no pointer to follow in the force loop (docs/performance.md).
#include <cstdint>
#include <cstring>
#include <type_traits>

namespace talus {

template <class T, std::uint32_t N>
class InlineVector {
  static_assert(std::is_trivially_copyable_v<T>, "elements are copied as bytes");

 public:
  InlineVector() = default;
  InlineVector(const InlineVector& o) { copy_from(o); }
  InlineVector(InlineVector&& o) noexcept { take(o); }
  InlineVector& operator=(const InlineVector& o) {
    if (this != &o) release(), copy_from(o);
    return *this;
  }
  InlineVector& operator=(InlineVector&& o) noexcept {
    if (this != &o) release(), take(o);
    return *this;
  }
  ~InlineVector() { release(); }

  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  T* data() { return size_ > N ? u_.heap : u_.local; }
  const T* data() const { return size_ > N ? u_.heap : u_.local; }
  T& operator[](std::size_t i) { return data()[i]; }
  const T& operator[](std::size_t i) const { return data()[i]; }
  T* begin() { return data(); }
  T* end() { return data() + size_; }
  const T* begin() const { return data(); }
  const T* end() const { return data() + size_; }

  // n copies of v (the old elements are dropped).
  void assign(std::size_t n, const T& v) {
    const T copy = v;  // (v may be one of ours)
    release();
    allocate(n);
    for (T& e : *this) e = copy;
  }
  // Keeps the first min(n, size) elements; new ones are value-initialised.
  void resize(std::size_t n) {
    if (n == size_) return;
    InlineVector next;
    next.allocate(n);
    for (std::size_t i = 0; i < n; ++i) next[i] = i < size_ ? (*this)[i] : T{};
    *this = std::move(next);
  }

 private:
  void allocate(std::size_t n) {  // on an empty vector; a failed allocation leaves it empty
    if (n > N) u_.heap = new T[n];
    size_ = std::uint32_t(n);
  }
  void release() {
    if (size_ > N) delete[] u_.heap;
    size_ = 0;
  }
  void copy_from(const InlineVector& o) {
    allocate(o.size_);
    if (size_) std::memcpy(data(), o.data(), size_ * sizeof(T));
  }
  void take(InlineVector& o) {  // o is left empty
    size_ = o.size_;
    if (size_ > N) u_.heap = o.u_.heap;
    else if (size_) std::memcpy(u_.local, o.u_.local, size_ * sizeof(T));
    o.size_ = 0;
  }
  // (elements with default member initialisers need the union's own constructor)
  union Storage {
    Storage() : heap(nullptr) {}
    T local[N];
    T* heap;
  } u_;
  std::uint32_t size_ = 0;
};

}  // namespace talus
