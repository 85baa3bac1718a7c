#include <cstdint>
#include <cstring>
#include <set>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "common/net/enet_memory.hpp"

namespace howl {
namespace {

TEST(EnetMemory, BlocksAreAlignedWritableAndReused) {
  // Every size ENet asks for, small and large, is 16-byte aligned and holds what is written.
  std::vector<void*> blocks;
  for (size_t size : {size_t{1}, size_t{48}, size_t{64}, size_t{65}, size_t{1400}, size_t{2048},
                      size_t{2049}, size_t{70000}}) {
    void* p = EnetMalloc(size);
    ASSERT_NE(p, nullptr);
    EXPECT_EQ(reinterpret_cast<uintptr_t>(p) % 16, 0u) << size;
    std::memset(p, 0xAB, size);
    blocks.push_back(p);
  }
  for (void* p : blocks)
    EnetFree(p);
  EnetFree(nullptr);
  // A freed small block comes back for the next request of its size class.
  void* a = EnetMalloc(100);
  EnetFree(a);
  void* b = EnetMalloc(120);
  EXPECT_EQ(a, b);
  EnetFree(b);
}

TEST(EnetMemory, BurstsAndThreadsKeepBlocksDistinct) {
  // A tick's burst: many live blocks at once are all distinct, from two threads together.
  auto burst = [] {
    for (int round = 0; round < 50; ++round) {
      std::vector<uint8_t*> live;
      for (int i = 0; i < 200; ++i) {
        auto* p = static_cast<uint8_t*>(EnetMalloc(static_cast<size_t>(40 + (i * 37) % 1500)));
        p[0] = static_cast<uint8_t>(i);
        live.push_back(p);
      }
      std::set<uint8_t*> distinct(live.begin(), live.end());
      EXPECT_EQ(distinct.size(), live.size());
      for (int i = 0; i < 200; ++i) {
        EXPECT_EQ(live[static_cast<size_t>(i)][0], static_cast<uint8_t>(i));
        EnetFree(live[static_cast<size_t>(i)]);
      }
    }
  };
  std::thread other(burst);
  burst();
  other.join();
}

}  // namespace
}  // namespace howl
