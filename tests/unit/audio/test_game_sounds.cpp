// Which sounds a frame's events and footfalls ask for, without an audio device.
#include <vector>

#include <gtest/gtest.h>

#include "client/audio/game_sounds.hpp"

namespace howl {
namespace {

GameEvent Shot(glm::vec3 from, glm::vec3 to, bool hit, bool on_target = false) {
  GameEvent e;
  e.kind = GameEvent::Kind::kShot;
  e.from = from;
  e.to = to;
  e.hit = hit;
  e.on_target = on_target;
  return e;
}

void SetLandings(std::vector<FootState>* feet, uint32_t landings) {
  for (FootState& f : *feet)
    f.landings = landings;
}

std::vector<FootState> Feet(int legs, uint32_t landings) {
  std::vector<FootState> feet(legs);
  for (int i = 0; i < legs; ++i) {
    feet[i].landings = landings;
    feet[i].position = glm::vec3(0.1f * i, 0.0f, 0.0f);
  }
  return feet;
}

TEST(GameSounds, EventsBecomeTheirSounds) {
  GameView view;
  GameTarget target;
  target.position = glm::vec3(5.0f, 1.0f, 0.0f);
  target.radius = 0.4f;
  view.targets.push_back(target);
  view.events.push_back(Shot({0, 1, 0}, {4.6f, 1.0f, 0.0f}, true, true));  // on the target
  view.events.push_back(Shot({0, 1, 0}, {0.0f, 1.0f, 9.0f}, true));        // stopped on a wall
  view.events.push_back(Shot({0, 1, 0}, {0.0f, 1.0f, 9.0f}, false));
  GameEvent score;
  score.kind = GameEvent::Kind::kScore;
  score.to = target.position;
  view.events.push_back(score);
  GameEvent marker;
  marker.kind = GameEvent::Kind::kHitMarker;
  view.events.push_back(marker);
  GameEvent start;
  start.kind = GameEvent::Kind::kRoundStart;
  view.events.push_back(start);
  GameEvent end;
  end.kind = GameEvent::Kind::kRoundEnd;
  view.events.push_back(end);

  // A rail target's hit, resolved where the shooter saw it, which the view has left behind: its
  // hit sound still plays.
  view.events.push_back(Shot({0, 1, 0}, {-3.0f, 2.0f, 1.0f}, true, true));

  GameSounds sounds;
  std::vector<SoundCue> cues;
  sounds.Collect(view, {}, glm::vec3(0.0f), &cues);
  ASSERT_EQ(cues.size(), 9u);
  EXPECT_EQ(cues[7].id, SoundId::kShot);
  EXPECT_EQ(cues[8].id, SoundId::kHit);
  EXPECT_EQ(cues[8].position, glm::vec3(-3.0f, 2.0f, 1.0f));
  EXPECT_EQ(cues[0].id, SoundId::kShot);
  EXPECT_EQ(cues[0].position, glm::vec3(0, 1, 0));  // at the gun
  EXPECT_EQ(cues[1].id, SoundId::kHit);
  EXPECT_EQ(cues[1].position, glm::vec3(4.6f, 1.0f, 0.0f));  // where it stopped
  EXPECT_EQ(cues[2].id, SoundId::kShot);                     // the wall takes no hit sound
  EXPECT_EQ(cues[3].id, SoundId::kShot);
  EXPECT_EQ(cues[4].id, SoundId::kActivate);
  EXPECT_EQ(cues[4].position, target.position);
  EXPECT_EQ(cues[5].id, SoundId::kRoundStart);
  EXPECT_TRUE(cues[5].at_listener);
  EXPECT_EQ(cues[6].id, SoundId::kRoundEnd);
  EXPECT_TRUE(cues[6].at_listener);
}

TEST(GameSounds, EachLandingIsOneFootstepWhereTheFootLanded) {
  GameView view;
  GameSounds sounds;
  std::vector<SoundCue> cues;
  std::vector<FootState> feet = Feet(4, 3);
  const PlayerFeet player{7, feet};
  // First sight: the counts are only remembered.
  sounds.Collect(view, {&player, 1}, glm::vec3(0.0f), &cues);
  EXPECT_TRUE(cues.empty());
  sounds.Collect(view, {&player, 1}, glm::vec3(0.0f), &cues);
  EXPECT_TRUE(cues.empty());
  feet[2].landings = 4;
  feet[2].position = glm::vec3(1.0f, 0.0f, 2.0f);
  sounds.Collect(view, {&player, 1}, glm::vec3(0.0f), &cues);
  ASSERT_EQ(cues.size(), 1u);
  EXPECT_EQ(cues[0].id, SoundId::kFootstep);
  EXPECT_EQ(cues[0].position, glm::vec3(1.0f, 0.0f, 2.0f));
  cues.clear();
  sounds.Collect(view, {&player, 1}, glm::vec3(0.0f), &cues);
  EXPECT_TRUE(cues.empty()) << "a landing sounds once";
}

TEST(GameSounds, AResetGaitOrAReturningPlayerIsSilent) {
  GameView view;
  GameSounds sounds;
  std::vector<SoundCue> cues;
  std::vector<FootState> feet = Feet(4, 10);
  const PlayerFeet player{7, feet};
  sounds.Collect(view, {&player, 1}, glm::vec3(0.0f), &cues);
  SetLandings(&feet, 0);  // the animator was reset (a respawn)
  sounds.Collect(view, {&player, 1}, glm::vec3(0.0f), &cues);
  EXPECT_TRUE(cues.empty());
  SetLandings(&feet, 1);
  sounds.Collect(view, {&player, 1}, glm::vec3(0.0f), &cues);
  EXPECT_EQ(cues.size(), 4u);
  cues.clear();
  sounds.Collect(view, {}, glm::vec3(0.0f), &cues);  // gone: forgotten
  SetLandings(&feet, 5);
  sounds.Collect(view, {&player, 1}, glm::vec3(0.0f), &cues);
  EXPECT_TRUE(cues.empty()) << "a player seen again starts from its new counts";
}

TEST(GameSounds, FarFootstepsAreDroppedAndACrowdIsCapped) {
  GameView view;
  GameSounds sounds;
  std::vector<SoundCue> cues;
  std::vector<std::vector<FootState>> feet;
  for (int p = 0; p < 4; ++p) {
    feet.push_back(Feet(4, 0));
    for (FootState& f : feet.back())
      f.position += glm::vec3(0.0f, 0.0f, 2.0f * p);
  }
  std::vector<FootState> far = Feet(4, 0);
  for (FootState& f : far)
    f.position.z = kFootstepRange_m + 1.0f;
  std::vector<PlayerFeet> players;
  for (int p = 0; p < 4; ++p)
    players.push_back({static_cast<uint32_t>(p), feet[p]});
  players.push_back({99, far});
  sounds.Collect(view, players, glm::vec3(0.0f), &cues);
  for (auto& f : feet)
    for (FootState& s : f)
      ++s.landings;
  for (FootState& s : far)
    ++s.landings;
  sounds.Collect(view, players, glm::vec3(0.0f), &cues);
  ASSERT_EQ(cues.size(), static_cast<size_t>(kMaxFootstepsPerFrame));
  for (const SoundCue& c : cues)
    EXPECT_EQ(c.position.z, 0.0f) << "the nearest player's feet come first";
}

}  // namespace
}  // namespace howl
