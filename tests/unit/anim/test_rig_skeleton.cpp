// howl-rig skeleton: the model-space mapping a profile's `model_space` block describes, and the
// joint tree listing written from it.
#include <string>

#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>

#include "client/rig/skeleton_listing.hpp"
#include "common/anim/rig_profile.hpp"

namespace howl {
namespace {

glm::vec3 Apply(const glm::mat4& m, const glm::vec3& p) {
  return glm::vec3(m * glm::vec4(p, 1.0f));
}

TEST(ModelToCharacter, MapsAxesScaleAndOrigin) {
  glm::mat4 m;
  std::string why;
  // Z up, facing -Y, centimetres: model (0, -100, 50) is 1 m forward, 0.5 m up.
  ASSERT_TRUE(ModelToCharacter({0, 0, 1}, {0, -1, 0}, glm::vec3(0.0f), 0.01f, &m, &why)) << why;
  const glm::vec3 p = Apply(m, {0, -100, 50});
  EXPECT_NEAR(p.x, 0.0f, 1e-6f);
  EXPECT_NEAR(p.y, 0.5f, 1e-6f);
  EXPECT_NEAR(p.z, 1.0f, 1e-6f);
  // Y up, facing +X, millimetres: character +X = cross(up, forward) = model -Z.
  ASSERT_TRUE(ModelToCharacter({0, 2, 0}, {3, 0, 0}, glm::vec3(0.0f), 0.001f, &m, &why)) << why;
  const glm::vec3 q = Apply(m, {0, 0, -90});
  EXPECT_NEAR(q.x, 0.09f, 1e-6f);
  EXPECT_NEAR(q.y, 0.0f, 1e-6f);
  // The origin (model units) lands on the character origin.
  ASSERT_TRUE(ModelToCharacter({0, 1, 0}, {0, 0, 1}, {5, 0, 5}, 1.0f, &m, &why)) << why;
  EXPECT_NEAR(glm::length(Apply(m, {5, 0, 5})), 0.0f, 1e-6f);
}

TEST(ModelToCharacter, RefusesDegenerateMappings) {
  glm::mat4 m;
  std::string why;
  EXPECT_FALSE(ModelToCharacter({0, 1, 0}, {0, 1, 0}, glm::vec3(0.0f), 1.0f, &m, &why));
  EXPECT_NE(why.find("perpendicular"), std::string::npos) << why;
  EXPECT_FALSE(ModelToCharacter({0, 0, 0}, {0, 0, 1}, glm::vec3(0.0f), 1.0f, &m, &why));
  EXPECT_FALSE(ModelToCharacter({0, 1, 0}, {1, 1, 0}, glm::vec3(0.0f), 1.0f, &m, &why));
  EXPECT_FALSE(ModelToCharacter({0, 1, 0}, {0, 0, 1}, glm::vec3(0.0f), 0.0f, &m, &why));
  EXPECT_FALSE(ModelToCharacter({0, 1, 0}, {0, 0, 1}, glm::vec3(0.0f), -1.0f, &m, &why));
}

TEST(SkeletonListing, IndentsChildrenUnderParentsWithCharacterPositions) {
  // root(0) -> a(2) -> leaf(3); root -> b(1). Model space Z up, centimetres.
  Skeleton sk;
  sk.joint_names = {"root", "b", "a", "leaf"};
  sk.parents = {-1, 0, 0, 2};
  auto at = [](float x, float y, float z) {
    return glm::translate(glm::mat4(1.0f), glm::vec3(x, y, z));
  };
  sk.rest_model = {at(0, 0, 50), at(10, 0, 50), at(0, -20, 30), at(0, -20, 0)};
  glm::mat4 m;
  ASSERT_TRUE(ModelToCharacter({0, 0, 1}, {0, -1, 0}, glm::vec3(0.0f), 0.01f, &m, nullptr));
  const std::string out = FormatSkeleton(sk, m);
  // Depth-first, children by index: root, b, a, leaf.
  const size_t root = out.find("  root "), b = out.find("    b "), a = out.find("    a "),
               leaf = out.find("      leaf ");
  ASSERT_NE(root, std::string::npos) << out;
  ASSERT_NE(b, std::string::npos) << out;
  ASSERT_NE(a, std::string::npos) << out;
  ASSERT_NE(leaf, std::string::npos) << out;
  EXPECT_LT(root, b);
  EXPECT_LT(b, a);
  EXPECT_LT(a, leaf);
  // leaf: model (0, -20, 0) cm -> character (0, 0, 0.2) m; its bone from a is 0.3 m.
  const size_t leaf_end = out.find('\n', leaf);
  EXPECT_NE(out.substr(leaf, leaf_end - leaf).find("0.0000    0.0000    0.2000    0.3000"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("4 joints; lowest joint at y = 0.0000 m"), std::string::npos) << out;
}

}  // namespace
}  // namespace howl
