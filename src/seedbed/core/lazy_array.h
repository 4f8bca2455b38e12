// An array of trivially destructible elements whose memory is taken from the system only where it
// is written: room for `capacity` elements is reserved as address space (an anonymous mapping), and
// a page becomes resident the first time an element on it is written. For arrays sized by an
// upper bound and filled from the front (the results of the touching pairs among all the pairs
// of the neighbour list), the memory used is that of the elements actually written.
//
// Elements are default-initialized, which for the types held here (fixed-size Eigen vectors and
// doubles) writes nothing, so they are indeterminate until written. Reserve() discards the
// contents when it grows the array. Move-only.
#pragma once

#include <sys/mman.h>

#include <cstddef>
#include <memory>
#include <new>
#include <type_traits>
#include <utility>

namespace seedbed {

template <class T>
class LazyArray {
  static_assert(std::is_trivially_destructible_v<T>,
                "LazyArray holds trivially destructible elements");

 public:
  LazyArray() = default;
  ~LazyArray() { Release(); }
  LazyArray(LazyArray&& other) noexcept
      : data_(std::exchange(other.data_, nullptr)), capacity_(std::exchange(other.capacity_, 0)) {}
  LazyArray& operator=(LazyArray&& other) noexcept {
    if (this != &other) {
      Release();
      data_ = std::exchange(other.data_, nullptr);
      capacity_ = std::exchange(other.capacity_, 0);
    }
    return *this;
  }
  LazyArray(const LazyArray&) = delete;
  LazyArray& operator=(const LazyArray&) = delete;

  // Room for at least n elements. Growing maps fresh address space (the old contents are
  // dropped); a smaller n keeps the mapping and what is resident of it.
  void Reserve(std::size_t n) {
    if (n <= capacity_) return;
    Release();
    void* p = mmap(nullptr, n * sizeof(T), PROT_READ | PROT_WRITE,
                   MAP_PRIVATE | MAP_ANONYMOUS | MAP_NORESERVE, -1, 0);
    if (p == MAP_FAILED) throw std::bad_alloc();
    data_ = static_cast<T*>(p);
    capacity_ = n;
    std::uninitialized_default_construct_n(data_, n);
  }

  std::size_t capacity() const { return capacity_; }
  T* data() { return data_; }
  const T* data() const { return data_; }
  T& operator[](std::size_t i) { return data_[i]; }
  const T& operator[](std::size_t i) const { return data_[i]; }

 private:
  void Release() {
    if (data_) munmap(data_, capacity_ * sizeof(T));
    data_ = nullptr;
    capacity_ = 0;
  }

  T* data_ = nullptr;
  std::size_t capacity_ = 0;
};

}  // namespace seedbed
