#pragma once
/// Reusable, uninitialised work storage for arrays that a loop needs at every step.
///
/// glibc serves allocations above 32 MiB (the largest mmap threshold it accepts, see
/// keep_freed_memory) by fresh mappings, which the kernel page-faults and zeroes at every step:
/// 64 bytes per particle for 1e6 particles is such an array. A Scratch kept across steps grows to
/// the largest request and is then reused as it is, never zeroed.
#include <cstddef>
#include <cstdlib>
#include <memory>
#include <new>
#include <type_traits>

namespace multizoom {

class Scratch {
 public:
  /// Storage for n objects of an implicit-lifetime type T, aligned to 64 bytes, contents
  /// unspecified (the previous request's bytes, or none); valid until the next call.
  template <class T>
  T* get(std::size_t n) {
    static_assert(std::is_trivially_copyable_v<T> && std::is_trivially_destructible_v<T> &&
                  alignof(T) <= kAlign);
    reserve(n * sizeof(T));
    return static_cast<T*>(buf_.get());
  }

 private:
  static constexpr std::size_t kAlign = 64;
  struct Free {
    void operator()(void* p) const { std::free(p); }
  };
  void reserve(std::size_t bytes) {
    if (bytes <= cap_ && buf_) return;
    const std::size_t size = (bytes + kAlign - 1) / kAlign * kAlign + kAlign;
    void* p = std::aligned_alloc(kAlign, size);
    if (!p) throw std::bad_alloc();
    buf_.reset(p);
    cap_ = size;
  }
  std::unique_ptr<void, Free> buf_;
  std::size_t cap_ = 0;
};

}  // namespace multizoom
