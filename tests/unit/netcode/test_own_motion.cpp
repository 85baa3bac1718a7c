// How the local player moves on screen, in-process and deterministic: the real server over the
// in-memory network on a simulated clock, and one person's session driven as the graphical
// client drives it (a TickClock for the input ticks, a frame rate that is not the tick rate).
// Drawn at its newest predicted tick, the player steps by whole ticks: two ticks in one frame,
// none in the next. Drawn between its last two ticks, it moves by what each frame's time allows.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>
#include <glm/vec2.hpp>

#include "client/core/session.hpp"
#include "client/core/tick_clock.hpp"
#include "client/local/local_match.hpp"
#include "tests/unit/netcode/arena_match_test.hpp"

namespace howl {
namespace {

class OwnMotion : public ArenaMatchTest {};

struct Walk {
  double max_step_m = 0.0;  // largest horizontal move between two frames while walking
  double mean_step_m = 0.0;
  int frames = 0;
};

// Walks the person straight ahead at full speed for `seconds`, drawing frames at `fps`; the
// player is shown `blend`ed between its last two ticks or, without, at its newest.
Walk WalkAndWatch(const std::string& level_path, const CollisionWorld& world, const Level& level,
                  double fps, double seconds, bool blend) {
  LocalMatchConfig config;
  config.server.level_path = level_path;
  config.server.log_to_stdout = false;
  config.server.max_players = 1;
  config.server.tick_rate = 128;
  config.bots = 0;
  LocalMatch match;
  std::string error;
  EXPECT_TRUE(match.Start(config, &world, &level, 0.0, &error)) << error;
  ClientSession person(&world, &level);
  match.Join(&person, "wolf", ConnectOptions{}, 0.0);
  TickClock ticks;
  Walk walk;
  glm::vec3 last(0.0f);
  bool has_last = false;
  double step_sum = 0.0;
  const long frames = static_cast<long>(seconds * fps);
  for (long k = 1; k <= frames; ++k) {
    const double now = static_cast<double>(k) / fps;
    match.Advance(now);
    person.Poll(now);
    if (!person.InMatch()) continue;
    // The spawn's facing, so the walk leads into the open arena rather than into a wall.
    const float yaw = level.spawns.empty() ? 0.0f : level.spawns[0].yaw;
    const int due = ticks.Advance(now, person.TickRate());
    for (int i = 0; i < due; ++i)
      person.SendInput(1.0f, 0.0f, yaw, person.Predicted().position + glm::vec3(0, 1, 10), false,
                       now);
    WorldView view;
    person.Sample(now, &view, blend ? ticks.SinceLastTick(now) : 1.0);
    const glm::vec3 p = view.players.at(0).position;
    // Measured while the player walks at full speed: from 0.3 s after the start, until it
    // reaches the obstacle 5.7 m ahead of the first spawn at about 1.25 s.
    const float speed =
        glm::length(glm::vec2(person.Predicted().velocity.x, person.Predicted().velocity.z));
    if (has_last && now > 0.3 && speed > 0.99f * MoveParams{}.max_speed) {
      const double step = glm::length(glm::vec2(p.x - last.x, p.z - last.z));
      walk.max_step_m = std::max(walk.max_step_m, step);
      step_sum += step;
      ++walk.frames;
    }
    last = p;
    has_last = true;
  }
  walk.mean_step_m = walk.frames > 0 ? step_sum / walk.frames : 0.0;
  return walk;
}

// 240 Hz frames against 128 Hz ticks: a frame is 0.53 ticks long. At 5 m/s a frame's worth of
// walking is 20.8 mm; a tick's, 39.1 mm. Deterministic (a simulated clock, no impairment).
TEST_F(OwnMotion, TheLocalPlayerMovesByEachFramesTimeNotByWholeTicks) {
  constexpr double kFps = 240.0;
  const double frame_m = MoveParams{}.max_speed / kFps;

  const Walk blended = WalkAndWatch(level_path_, world_, level_, kFps, 1.5, true);
  ASSERT_GT(blended.frames, 200);
  EXPECT_NEAR(blended.mean_step_m, frame_m, 0.05 * frame_m);
  // Every frame moves it by that frame's time: nothing of a whole tick shows.
  EXPECT_LE(blended.max_step_m, 1.02 * blended.mean_step_m);

  // The same walk drawn at the newest tick: the frames that take in a tick jump by all of it.
  const Walk stepped = WalkAndWatch(level_path_, world_, level_, kFps, 1.5, false);
  ASSERT_GT(stepped.frames, 200);
  std::printf(
      "a frame's walk %.1f mm; between ticks: mean %.2f mm, largest %.2f mm over %d frames;"
      " at the newest tick: mean %.2f mm, largest %.2f mm\n",
      1000.0 * frame_m, 1000.0 * blended.mean_step_m, 1000.0 * blended.max_step_m, blended.frames,
      1000.0 * stepped.mean_step_m, 1000.0 * stepped.max_step_m);
  EXPECT_GT(stepped.max_step_m, 1.8 * stepped.mean_step_m);
}

TEST(TickClockFraction, SaysHowFarAFrameIsPastTheNewestTick) {
  TickClock clock;
  EXPECT_EQ(clock.SinceLastTick(0.0), 1.0);  // no tick yet: shown at the newest state
  EXPECT_EQ(clock.Advance(0.0, 100), 1);     // tick 0, due at 0 s
  EXPECT_NEAR(clock.SinceLastTick(0.0025), 0.25, 1e-9);
  EXPECT_EQ(clock.Advance(0.0125, 100), 1);  // tick 1, due at 0.01 s
  EXPECT_NEAR(clock.SinceLastTick(0.0125), 0.25, 1e-9);
  // A frame before the newest tick's time (a clock read early) and one past the next tick both
  // stay within the two ticks drawn.
  EXPECT_EQ(clock.SinceLastTick(0.005), 0.0);
  EXPECT_EQ(clock.SinceLastTick(0.05), 1.0);
}

}  // namespace
}  // namespace howl
