#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "common/sim/movement.hpp"
#include "common/world/collision.hpp"
#include "common/world/level.hpp"
#include "common/world/triangle_soup.hpp"

namespace howl {
namespace {

constexpr float kPi = 3.14159265358979f;

MoveState StateAt(glm::vec3 feet) {
  MoveState s;
  std::memset(static_cast<void*>(&s), 0, sizeof s);  // padding too, so memcmp compares values
  s.position = feet;
  s.velocity = glm::vec3(0.0f);
  s.ground_normal = glm::vec3(0, 1, 0);
  s.grounded = false;
  return s;
}

float HorizontalSpeed(const MoveState& s) {
  return std::hypot(s.velocity.x, s.velocity.z);
}

// Runs `ticks` ticks of the same input; returns the highest feet height seen.
float Tick(const CollisionWorld& w, const MoveParams& p, const MoveInput& in, int ticks,
           MoveState* s) {
  float max_y = s->position.y;
  for (int i = 0; i < ticks; ++i) {
    SimulateMove(w, p, in, s);
    max_y = std::max(max_y, s->position.y);
  }
  return max_y;
}

MoveInput Forward(float yaw = 0.0f) {
  MoveInput in;
  in.forward = 1.0f;
  in.yaw = yaw;
  return in;
}

// Floor plus a block from z = 1 to z = 20 whose top is `h` metres up.
CollisionWorld StepWorld(float h) {
  TriangleSoup s;
  s.Floor();
  s.Box({-3, 0, 1}, {3, h, 20});
  return s.Build();
}

TEST(Movement, SettlesOnTheFloorAndStandsStill) {
  TriangleSoup soup;
  soup.Floor();
  const CollisionWorld w = soup.Build();
  MoveParams p;
  MoveState s = StateAt({0, 0.5f, 0});
  Tick(w, p, MoveInput{}, 120, &s);
  EXPECT_TRUE(s.grounded);
  EXPECT_NEAR(s.position.y, 0.0f, 0.01f);
  EXPECT_GE(s.position.y, 0.0f);
  const glm::vec3 before = s.position;
  Tick(w, p, MoveInput{}, 60, &s);
  EXPECT_EQ(s.position, before);
}

TEST(Movement, YawAxesFollowTheConvention) {
  EXPECT_NEAR(YawForward(0.0f).z, 1.0f, 1e-6f);
  EXPECT_NEAR(YawForward(kPi / 2).x, 1.0f, 1e-6f);
  EXPECT_NEAR(YawRight(0.0f).x, -1.0f, 1e-6f);
}

TEST(Movement, ClimbsStepsOf20And30Centimetres) {
  for (float h : {0.2f, 0.3f}) {
    const CollisionWorld w = StepWorld(h);
    MoveParams p;
    MoveState s = StateAt({0, 0, -1});
    Tick(w, p, MoveInput{}, 10, &s);
    ASSERT_TRUE(s.grounded);
    Tick(w, p, Forward(), 90, &s);
    EXPECT_GT(s.position.z, 2.5f) << "step " << h;
    EXPECT_NEAR(s.position.y, h, 0.01f) << "step " << h;
    EXPECT_TRUE(s.grounded) << "step " << h;
  }
}

// At walking pace the capsule meets the riser a few millimetres per tick; it must climb it as it
// does at a run, with the same step height (and a wall above it still blocks).
TEST(Movement, ClimbsA30CentimetreStepAtWalkingPace) {
  for (float speed : {0.1f, 0.3f, 0.5f}) {
    for (float h : {0.2f, 0.3f}) {
      const CollisionWorld w = StepWorld(h);
      MoveParams p;
      MoveState s = StateAt({0, 0, 0.5f});
      Tick(w, p, MoveInput{}, 10, &s);
      ASSERT_TRUE(s.grounded);
      MoveInput in = Forward();
      in.forward = speed / p.max_speed;
      // Long enough to cover 1.5 m at this speed.
      Tick(w, p, in, static_cast<int>(1.5f / speed / p.tick_dt), &s);
      EXPECT_GT(s.position.z, 1.5f) << speed << " m/s, step " << h;
      EXPECT_NEAR(s.position.y, h, 0.01f) << speed << " m/s, step " << h;
      EXPECT_TRUE(s.grounded) << speed << " m/s, step " << h;
    }
  }
}

TEST(Movement, A50CentimetreWallBlocksAtWalkingPace) {
  for (float speed : {0.1f, 0.3f}) {
    for (float h : {0.45f, 0.5f}) {
      const CollisionWorld w = StepWorld(h);
      MoveParams p;
      MoveState s = StateAt({0, 0, 0.5f});
      MoveInput in = Forward();
      in.forward = speed / p.max_speed;
      const float max_y = Tick(w, p, in, static_cast<int>(1.0f / speed / p.tick_dt), &s);
      EXPECT_LT(max_y, 0.05f) << speed << " m/s, wall " << h;
      EXPECT_LT(s.position.z, 1.0f - p.radius + 0.01f) << speed << " m/s, wall " << h;
      EXPECT_GT(s.position.z, 1.0f - p.radius - 0.05f) << speed << " m/s, wall " << h;
      EXPECT_TRUE(s.grounded) << speed << " m/s, wall " << h;
    }
  }
}

TEST(Movement, RefusesA45CentimetreStep) {
  const CollisionWorld w = StepWorld(0.45f);
  MoveParams p;
  MoveState s = StateAt({0, 0, -1});
  const float max_y = Tick(w, p, Forward(), 180, &s);
  EXPECT_LT(max_y, 0.05f);
  EXPECT_LT(s.position.z, 1.0f - p.radius + 0.01f);
  EXPECT_GT(s.position.z, 1.0f - p.radius - 0.05f);  // pressed against it
  EXPECT_TRUE(s.grounded);
}

TEST(Movement, WalksDownStairsStayingGrounded) {
  // A 1 m high platform for z < 0, then five 0.2 m steps down along +z (0.35 m run).
  TriangleSoup soup;
  soup.Floor();
  soup.Box({-3, 0, -6}, {3, 1.0f, 0});
  for (int i = 0; i < 4; ++i)
    soup.Box({-3, 0, 0.35f * i}, {3, 0.8f - 0.2f * i, 0.35f * (i + 1)});
  const CollisionWorld w = soup.Build();
  MoveParams p;
  MoveState s = StateAt({0, 1.0f, -2});
  Tick(w, p, MoveInput{}, 10, &s);
  ASSERT_TRUE(s.grounded);
  float prev_y = s.position.y;
  for (int i = 0; i < 120; ++i) {
    SimulateMove(w, p, Forward(), &s);
    EXPECT_TRUE(s.grounded) << "tick " << i << " at " << s.position.z;
    EXPECT_LE(s.position.y, prev_y + 1e-4f) << "tick " << i;
    prev_y = s.position.y;
  }
  EXPECT_GT(s.position.z, 3.0f);
  EXPECT_NEAR(s.position.y, 0.0f, 0.01f);
}

TEST(Movement, WalksUpAndDownA20DegreeRamp) {
  const float h = 1.5f, len = h / std::tan(20.0f * kPi / 180.0f);
  TriangleSoup soup;
  soup.Floor();
  soup.Ramp(-2, 2, 1, len, h);
  soup.Box({-2, 0, 1 + len}, {2, h, 1 + len + 20});
  const CollisionWorld w = soup.Build();
  MoveParams p;
  MoveState s = StateAt({0, 0, 0});
  Tick(w, p, MoveInput{}, 5, &s);
  for (int i = 0; i < 150; ++i) {
    SimulateMove(w, p, Forward(), &s);
    if (s.position.z > 1.5f && s.position.z < len) {
      EXPECT_TRUE(s.grounded) << "tick " << i;
    }
  }
  EXPECT_GT(s.position.z, 1 + len + 0.5f);
  EXPECT_NEAR(s.position.y, h, 0.01f);
  // Back down: stays on the ramp (snapping) all the way.
  for (int i = 0; i < 150; ++i) {
    SimulateMove(w, p, Forward(kPi), &s);
    EXPECT_TRUE(s.grounded) << "down tick " << i;
  }
  EXPECT_NEAR(s.position.y, 0.0f, 0.01f);
}

TEST(Movement, CannotClimbA55DegreeRampAndSlidesOffIt) {
  const float h = 2.0f, len = h / std::tan(55.0f * kPi / 180.0f);
  TriangleSoup soup;
  soup.Floor();
  soup.Ramp(-2, 2, 1, len, h);
  const CollisionWorld w = soup.Build();
  MoveParams p;
  MoveState s = StateAt({0, 0, 0});
  const float max_y = Tick(w, p, Forward(), 240, &s);
  EXPECT_LT(max_y, 0.1f);
  EXPECT_LT(s.position.z, 1.0f);
  // Dropped onto the slope it slides down and ends on the floor in front of it.
  s = StateAt({0, 1.2f, 1.0f + 0.6f * len});
  Tick(w, p, MoveInput{}, 240, &s);
  EXPECT_NEAR(s.position.y, 0.0f, 0.01f);
  EXPECT_TRUE(s.grounded);
  EXPECT_LT(s.position.z, 1.0f);
}

TEST(Movement, SlidesAlongAWallAtAnAngleKeepingTangentialSpeed) {
  TriangleSoup soup;
  soup.Floor();
  soup.Box({-30, 0, 1}, {30, 3, 1.5f});  // wall face at z = 1
  const CollisionWorld w = soup.Build();
  MoveParams p;
  MoveState s = StateAt({0, 0, 0});
  // 60 degrees from the wall's normal: the tangential part is sin(60) of the speed.
  const MoveInput in = Forward(60.0f * kPi / 180.0f);
  Tick(w, p, in, 60, &s);
  ASSERT_LT(s.position.z, 1.0f - p.radius + 0.01f);
  const float x0 = s.position.x;
  Tick(w, p, in, 60, &s);
  const float expected = p.max_speed * std::sin(60.0f * kPi / 180.0f);
  EXPECT_NEAR(s.position.x - x0, expected, 0.05f * expected);
  EXPECT_NEAR(s.velocity.x, expected, 0.05f * expected);
  EXPECT_LT(s.position.z, 1.0f - p.radius + 0.01f);
  EXPECT_TRUE(s.grounded);
}

TEST(Movement, StopsInACorner) {
  TriangleSoup soup;
  soup.Floor();
  soup.Box({-5, 0, 1}, {5, 3, 1.5f});
  soup.Box({1, 0, -5}, {1.5f, 3, 1.5f});
  const CollisionWorld w = soup.Build();
  MoveParams p;
  MoveState s = StateAt({0, 0, 0});
  Tick(w, p, Forward(kPi / 4), 120, &s);
  EXPECT_NEAR(s.position.x, 1.0f - p.radius, 0.02f);
  EXPECT_NEAR(s.position.z, 1.0f - p.radius, 0.02f);
  EXPECT_NEAR(s.position.y, 0.0f, 0.01f);
}

TEST(Movement, NoTunnellingThroughThinWallsAtTopSpeed) {
  TriangleSoup soup;
  soup.Floor(400.0f, 800.0f);
  soup.Box({-400, 0, 2}, {400, 3, 2.01f});  // 1 cm wall
  const CollisionWorld w = soup.Build();
  // The default speed and a much faster one that the parameters also allow.
  for (float speed : {5.0f, 60.0f, 600.0f}) {
    MoveParams p;
    p.max_speed = speed;
    p.ground_accel = speed * 100.0f;
    for (float yaw_deg : {0.0f, 10.0f, 45.0f, 80.0f}) {
      MoveState s = StateAt({0, 0, 0});
      const MoveInput in = Forward(yaw_deg * kPi / 180.0f);
      for (int i = 0; i < 20 + static_cast<int>(200.0f / speed); ++i) {
        SimulateMove(w, p, in, &s);
        ASSERT_LT(s.position.z, 2.0f - p.radius + 0.01f)
            << "speed " << speed << " yaw " << yaw_deg << " tick " << i;
      }
    }
  }
}

TEST(Movement, NoTunnellingThroughAThinFloorAtMaxFallSpeed) {
  TriangleSoup soup;
  soup.Box({-30, -0.01f, -30}, {30, 0, 30});  // 1 cm floor, nothing below
  const CollisionWorld w = soup.Build();
  for (float fall : {30.0f, 300.0f}) {
    MoveParams p;
    p.max_fall_speed = fall;
    p.gravity = fall * 10.0f;
    MoveState s = StateAt({0.3f, 40.0f, -0.7f});
    s.velocity = glm::vec3(0, -fall, 0);
    for (int i = 0; i < 240; ++i) {
      SimulateMove(w, p, MoveInput{}, &s);
      ASSERT_GE(s.position.y, -1e-3f) << "fall " << fall << " tick " << i;
    }
    EXPECT_TRUE(s.grounded);
    EXPECT_NEAR(s.position.y, 0.0f, 0.01f);
  }
}

TEST(Movement, FallsOffALedgeAndLands) {
  TriangleSoup soup;
  soup.Floor();
  soup.Box({-3, 0, -6}, {3, 1.2f, 0});  // platform, ledge at z = 0
  const CollisionWorld w = soup.Build();
  MoveParams p;
  MoveState s = StateAt({0, 1.2f, -2});
  Tick(w, p, MoveInput{}, 5, &s);
  ASSERT_TRUE(s.grounded);
  bool was_airborne = false;
  float min_vy = 0.0f;
  for (int i = 0; i < 120; ++i) {
    SimulateMove(w, p, Forward(), &s);
    if (!s.grounded) was_airborne = true;
    min_vy = std::min(min_vy, s.velocity.y);
  }
  EXPECT_TRUE(was_airborne);
  EXPECT_LT(min_vy, -3.0f);  // it really fell rather than being carried down
  EXPECT_TRUE(s.grounded);
  EXPECT_NEAR(s.position.y, 0.0f, 0.01f);
  EXPECT_GT(s.position.z, 2.0f);
  EXPECT_EQ(s.velocity.y, 0.0f);
}

TEST(Movement, BadInputsNeverExceedTheSpeedLimit) {
  TriangleSoup soup;
  soup.Floor();
  const CollisionWorld w = soup.Build();
  MoveParams p;
  MoveState s = StateAt({0, 0, 0});
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  const MoveInput inputs[] = {{nan, nan, nan}, {1e30f, 1e30f, 0}, {-inf, inf, inf}, {1, 1, 1e30f},
                              {nan, 1, 0.3f},  {5, -5, -1e9f},    {1, 1, 0.7f},     {-1, -1, nan}};
  for (int i = 0; i < 600; ++i) {
    SimulateMove(w, p, inputs[i % 8], &s);
    ASSERT_TRUE(std::isfinite(s.position.x) && std::isfinite(s.position.y) &&
                std::isfinite(s.position.z));
    ASSERT_LE(HorizontalSpeed(s), p.max_speed * (1.0f + 1e-5f)) << i;
  }
  // A NaN axis counts as 0: a standing player given only NaN stays put.
  MoveState still = StateAt({0, 0, 0});
  Tick(w, p, MoveInput{}, 10, &still);
  const glm::vec3 at = still.position;
  Tick(w, p, MoveInput{nan, nan, 0.0f}, 60, &still);
  EXPECT_EQ(still.position, at);
  // A corrupted velocity in the state is reset rather than spread.
  s.velocity = glm::vec3(nan, inf, 1e30f);
  SimulateMove(w, p, MoveInput{}, &s);
  EXPECT_TRUE(std::isfinite(s.velocity.x) && std::isfinite(s.velocity.y) &&
              std::isfinite(s.velocity.z));
  EXPECT_LE(HorizontalSpeed(s), p.max_speed);
}

class ArenaMovement : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    level_ = new Level;
    std::string error;
    ASSERT_TRUE(LoadLevel(HOWL_SOURCE_DIR "/assets/levels/arena.gltf", level_, &error)) << error;
    world_ = new CollisionWorld;
    world_->Build(level_->positions, level_->indices);
  }
  static void TearDownTestSuite() {
    delete world_;
    delete level_;
  }
  static Level* level_;
  static CollisionWorld* world_;
};
Level* ArenaMovement::level_ = nullptr;
CollisionWorld* ArenaMovement::world_ = nullptr;

TEST_F(ArenaMovement, StairsLeadUpToThePlatform) {
  MoveParams p;
  MoveState s = StateAt({12, 0, 4});
  Tick(*world_, p, Forward(), 150, &s);
  EXPECT_NEAR(s.position.y, 1.2f, 0.01f);
  EXPECT_GT(s.position.z, 8.5f);
}

TEST_F(ArenaMovement, GentleRampLeadsUpAndSteepRampDoesNot) {
  MoveParams p;
  MoveState s = StateAt({-12, 0, 1});
  Tick(*world_, p, Forward(), 180, &s);
  EXPECT_NEAR(s.position.y, 1.5f, 0.01f);
  s = StateAt({0, 0, -14});
  const float max_y = Tick(*world_, p, Forward(), 240, &s);
  EXPECT_LT(max_y, 0.1f);
}

TEST_F(ArenaMovement, SpawnsStandOnTheGround) {
  MoveParams p;
  for (const SpawnPoint& sp : level_->spawns) {
    MoveState s = StateAt(sp.position);
    Tick(*world_, p, MoveInput{}, 30, &s);
    EXPECT_TRUE(s.grounded);
    EXPECT_NEAR(s.position.y, 0.0f, 0.01f);
    EXPECT_LT(glm::length(s.position - sp.position), 0.02f);
  }
}

// Pseudo-random but fixed inputs: a 32-bit LCG, so both runs see the same sequence.
std::vector<MoveInput> VariedInputs(int count) {
  std::vector<MoveInput> v(static_cast<size_t>(count));
  uint32_t x = 12345u;
  auto next = [&x] {
    x = x * 1664525u + 1013904223u;
    return static_cast<float>(x >> 8) / 16777216.0f;  // [0, 1)
  };
  MoveInput cur;
  for (auto& in : v) {
    if (next() < 0.02f) {  // change intent now and then, like a player
      cur.forward = next() * 2.2f - 1.1f;
      cur.right = next() * 2.2f - 1.1f;
      cur.yaw = next() * 2.0f * kPi - kPi;
    }
    cur.yaw += (next() - 0.5f) * 0.05f;
    in = cur;
  }
  return v;
}

TEST_F(ArenaMovement, DeterministicOver10000Ticks) {
  const std::vector<MoveInput> inputs = VariedInputs(10000);
  MoveParams p;
  std::vector<MoveState> run[2];
  for (auto& states : run) {
    MoveState s = StateAt(level_->spawns[0].position);
    states.reserve(inputs.size());
    for (const MoveInput& in : inputs) {
      SimulateMove(*world_, p, in, &s);
      states.push_back(s);
    }
  }
  ASSERT_EQ(run[0].size(), run[1].size());
  EXPECT_EQ(std::memcmp(run[0].data(), run[1].data(), run[0].size() * sizeof(MoveState)), 0);
  // And the walk stayed inside the arena, on or above the ground, and never sank into anything
  // by more than a millimetre.
  float travelled = 0.0f;
  int grounded = 0;
  for (size_t i = 0; i < run[0].size(); ++i) {
    const glm::vec3& q = run[0][i].position;
    ASSERT_GE(q.y, -0.01f) << i;
    ASSERT_LT(std::abs(q.x), 19.5f) << i;
    ASSERT_LT(std::abs(q.z), 19.5f) << i;
    Contact contacts[4];
    const Capsule inner{q + glm::vec3(0, p.radius, 0), q + glm::vec3(0, p.height - p.radius, 0),
                        p.radius - 0.001f};
    ASSERT_EQ(world_->OverlapCapsule(inner, contacts, 4), 0)
        << "tick " << i << " at " << q.x << ", " << q.y << ", " << q.z;
    grounded += run[0][i].grounded ? 1 : 0;
    if (i > 0) travelled += glm::length(q - run[0][i - 1].position);
  }
  EXPECT_GT(travelled, 100.0f);
  EXPECT_GT(grounded, 9000);
}

}  // namespace
}  // namespace howl
