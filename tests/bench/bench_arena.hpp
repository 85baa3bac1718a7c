// The committed arena, loaded once per benchmark process, for benchmarks over the real level.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <string>

#include "common/world/collision.hpp"
#include "common/world/level.hpp"

namespace howl::bench {

struct Arena {
  Level level;
  CollisionWorld world;
  Arena() {
    std::string error;
    if (!LoadLevel(HOWL_SOURCE_DIR "/assets/levels/arena.gltf", &level, &error)) {
      std::fprintf(stderr, "%s\n", error.c_str());
      std::abort();
    }
    world.Build(level.positions, level.indices);
  }
};

inline const Arena& GetArena() {
  static const Arena arena;
  return arena;
}

}  // namespace howl::bench
