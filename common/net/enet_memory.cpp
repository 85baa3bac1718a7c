#include "common/net/enet_memory.hpp"

#include <array>
#include <cstdint>
#include <cstdlib>
#include <mutex>

namespace howl {
namespace {

// Each block starts with a header naming its size class, padded so the payload keeps malloc's
// 16-byte alignment.
struct alignas(16) Header {
  uint32_t size_class;
};
constexpr uint32_t kLarge = UINT32_MAX;  // from malloc, back to free
constexpr std::array<size_t, 6> kClassBytes = {64, 128, 256, 512, 1024, 2048};
constexpr size_t kKeptBytesPerClass = 256 * 1024;

constexpr size_t KeptBlocks(size_t c) {
  return kKeptBytesPerClass / kClassBytes[c];
}

// Free blocks are kept as stacks of pointers rather than lists threaded through the blocks: a
// server's caches are cold at the start of each tick, and popping a list reads the block itself
// (one miss per allocation), where a stack's next entry shares a cache line with seven others.
// Constant-initialized and never destroyed, so frees that come during exit still find it; what
// the stacks hold at exit stays reachable from here.
struct Pool {
  std::mutex mutex;
  void* blocks[kClassBytes.size()][KeptBlocks(0)] = {};
  std::array<size_t, kClassBytes.size()> counts{};
};
constinit Pool g_pool;

uint32_t ClassOf(size_t size) {
  for (uint32_t c = 0; c < kClassBytes.size(); ++c)
    if (size <= kClassBytes[c]) return c;
  return kLarge;
}

}  // namespace

void* EnetMalloc(size_t size) {
  const uint32_t c = ClassOf(size);
  void* raw = nullptr;
  if (c != kLarge) {
    std::lock_guard<std::mutex> lock(g_pool.mutex);
    if (g_pool.counts[c] > 0) raw = g_pool.blocks[c][--g_pool.counts[c]];
  }
  if (raw == nullptr) {
    raw = std::malloc(sizeof(Header) + (c == kLarge ? size : kClassBytes[c]));
    if (raw == nullptr) return nullptr;  // ENet calls its no_memory callback
  }
  static_cast<Header*>(raw)->size_class = c;
  return static_cast<Header*>(raw) + 1;
}

void EnetFree(void* memory) {
  if (memory == nullptr) return;
  Header* header = static_cast<Header*>(memory) - 1;
  const uint32_t c = header->size_class;
  if (c != kLarge) {
    std::lock_guard<std::mutex> lock(g_pool.mutex);
    if (g_pool.counts[c] < KeptBlocks(c)) {
      g_pool.blocks[c][g_pool.counts[c]++] = header;
      return;
    }
  }
  std::free(header);
}

}  // namespace howl
