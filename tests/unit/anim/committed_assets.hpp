// What the animation tests share: the committed arena as a collision world, the committed rigs,
// and the points along a leg chain at which they measure penetration.
#pragma once

#include <cmath>
#include <map>
#include <span>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <glm/geometric.hpp>
#include <glm/mat4x4.hpp>

#include "common/anim/character.hpp"
#include "common/world/collision.hpp"
#include "common/world/level.hpp"

namespace howl::anim_test {

inline const std::string kSourceDir = HOWL_SOURCE_DIR;

// The arena's collision world, built once per test binary.
inline const CollisionWorld& ArenaWorld() {
  static CollisionWorld world;
  static bool built = [] {
    Level level;
    std::string error;
    const bool ok = LoadLevel(kSourceDir + "/assets/levels/arena.gltf", &level, &error);
    EXPECT_TRUE(ok) << error;
    world.Build(level.positions, level.indices);
    return ok;
  }();
  EXPECT_TRUE(built);
  return world;
}

// The committed rig `name` (assets/characters/<name>.rig.json), loaded once per test binary; a
// rig that fails to load fails the test that asked for it.
inline const CharacterRig& CommittedRig(const std::string& name) {
  static std::map<std::string, CharacterRig> rigs;
  auto it = rigs.find(name);
  if (it == rigs.end()) {
    std::string error;
    CharacterRig rig;
    EXPECT_TRUE(
        CharacterRig::Load(kSourceDir + "/assets/characters/" + name + ".rig.json", &rig, &error))
        << error;
    it = rigs.emplace(name, std::move(rig)).first;
  }
  return it->second;
}

// Calls visit(point, where) for each joint of `chain` and for points along each bone between
// them at most `spacing` apart (world metres, from `pose`, the joints' world matrices); `where`
// names the joint, or the bone as "from-to".
template <typename Visit>
void ForEachPointAlongChain(std::span<const glm::mat4> pose, const std::vector<int>& chain,
                            const std::vector<std::string>& joint_names, float spacing,
                            Visit&& visit) {
  for (size_t k = 0; k < chain.size(); ++k) {
    const glm::vec3 a(pose[chain[k]][3]);
    visit(a, joint_names[chain[k]]);
    if (k + 1 == chain.size()) break;
    const glm::vec3 b(pose[chain[k + 1]][3]);
    const int n = static_cast<int>(std::ceil(glm::length(b - a) / spacing));
    for (int s = 1; s < n; ++s) {
      visit(a + (b - a) * (static_cast<float>(s) / static_cast<float>(n)),
            joint_names[chain[k]] + "-" + joint_names[chain[k + 1]]);
    }
  }
}

}  // namespace howl::anim_test
