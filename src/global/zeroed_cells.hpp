// A per-cell array of a large grid whose memory starts as zero pages the system maps on first
// touch (calloc): a 200 m grid at 0.1 m has 4 million cells, and the global layer's per-cell
// arrays would otherwise cost the first planning step a 16 MB write each. Only the cells the
// robot has seen around are ever touched. T must be trivially copyable; zero is its initial value.
#pragma once

#include <cstddef>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <new>
#include <type_traits>

namespace rb5 {

template <typename T>
class ZeroedCells {
  static_assert(std::is_trivially_copyable_v<T>, "ZeroedCells holds plain values");

 public:
  /// n zero cells (the old contents are dropped). Throws std::bad_alloc.
  void reset(std::size_t n) {
    data_.reset(n == 0 ? nullptr : static_cast<T*>(std::calloc(n, sizeof(T))));
    if (n != 0 && !data_) throw std::bad_alloc();
    size_ = n;
  }
  std::size_t size() const { return size_; }
  T& operator[](std::size_t i) { return data_.get()[i]; }
  const T& operator[](std::size_t i) const { return data_.get()[i]; }

 private:
  struct Free {
    void operator()(T* p) const { std::free(p); }
  };
  std::unique_ptr<T, Free> data_;
  std::size_t size_ = 0;
};

}  // namespace rb5
