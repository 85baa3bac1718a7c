// A fixed-capacity FIFO stored inline: no allocation, one block of memory per queue. Pushing onto
// a full ring drops its oldest element, the bounded-queue policy the server's input queues use.
#pragma once

#include <array>
#include <cstddef>

namespace howl {

template <typename T, size_t N>
class RingBuffer {
  static_assert(N > 0);

 public:
  bool empty() const { return size_ == 0; }
  size_t size() const { return size_; }
  static constexpr size_t capacity() { return N; }
  // The i-th element from the oldest (i < size()).
  const T& operator[](size_t i) const { return items_[(head_ + i) % N]; }
  T& operator[](size_t i) { return items_[(head_ + i) % N]; }
  const T& front() const { return items_[head_]; }
  const T& back() const { return items_[(head_ + size_ - 1) % N]; }
  // Appends `value`; when the ring is full the oldest element makes room.
  void push_back(const T& value) {
    if (size_ == N) pop_front();
    items_[(head_ + size_) % N] = value;
    ++size_;
  }
  void pop_front() {
    head_ = (head_ + 1) % N;
    --size_;
  }
  // Elements are overwritten, not destroyed, when they leave: what they hold lives until then.
  void clear() { head_ = size_ = 0; }

 private:
  std::array<T, N> items_{};
  size_t head_ = 0;
  size_t size_ = 0;
};

}  // namespace howl
