// The committed arena, loaded for each test suite of in-process matches: the server's level
// path, and the level and its collision for the bots' prediction and sight; ArenaWolfTest adds
// the committed wolf rig, for the suites that animate.
#pragma once

#include <string>

#include <gtest/gtest.h>

#include "common/anim/character.hpp"
#include "common/world/collision.hpp"
#include "common/world/level.hpp"

namespace howl {

class ArenaMatchTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    std::string error;
    level_path_ = std::string(HOWL_SOURCE_DIR) + "/assets/levels/arena.gltf";
    ASSERT_TRUE(LoadLevel(level_path_, &level_, &error)) << error;
    world_.Build(level_.positions, level_.indices);
  }

  static inline std::string level_path_;
  static inline Level level_;
  static inline CollisionWorld world_;
};

class ArenaWolfTest : public ArenaMatchTest {
 protected:
  static void SetUpTestSuite() {
    ArenaMatchTest::SetUpTestSuite();
    std::string error;
    ASSERT_TRUE(CharacterRig::Load(
        std::string(HOWL_SOURCE_DIR) + "/assets/characters/wolf.rig.json", &rig_, &error))
        << error;
  }

  static inline CharacterRig rig_;
};

}  // namespace howl
