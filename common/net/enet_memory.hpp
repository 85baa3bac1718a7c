// ENet's allocations (packets and their data, queued commands, acknowledgements) through free
// lists. They are small, short-lived and come in bursts of one or more per datagram each tick:
// glibc's per-thread cache keeps only seven blocks of a size, so a burst of sixty falls through
// to its slower bins, which profiles of a loaded server show as a few percent of its CPU.
#pragma once

#include <cstddef>

namespace howl {

// For enet_initialize_with_callbacks. Blocks up to 2 KiB come from per-size free lists (at most
// 256 KiB kept per size); larger ones go to malloc. Safe from any thread.
void* EnetMalloc(size_t size);
void EnetFree(void* memory);

}  // namespace howl
