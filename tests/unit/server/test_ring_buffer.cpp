#include <gtest/gtest.h>

#include "common/core/ring_buffer.hpp"

namespace howl {
namespace {

TEST(RingBuffer, KeepsOrderAcrossTheWrapAndDropsTheOldestWhenFull) {
  RingBuffer<int, 4> ring;
  EXPECT_TRUE(ring.empty());
  int next_in = 0, next_out = 0;
  // Interleaved pushes and pops walk the head around the storage several times.
  for (int round = 0; round < 10; ++round) {
    for (int i = 0; i < 3; ++i)
      ring.push_back(next_in++);
    EXPECT_EQ(ring.back(), next_in - 1);
    while (ring.size() > 1) {
      EXPECT_EQ(ring.front(), next_out++);
      ring.pop_front();
    }
    next_out = ring.front();
  }
  ring.clear();
  for (int i = 0; i < 7; ++i)
    ring.push_back(i);
  // A full ring made room by dropping 0, 1 and 2.
  ASSERT_EQ(ring.size(), 4u);
  for (int expect = 3; expect < 7; ++expect) {
    EXPECT_EQ(ring.front(), expect);
    ring.pop_front();
  }
  EXPECT_TRUE(ring.empty());
}

}  // namespace
}  // namespace howl
