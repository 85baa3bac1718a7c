// What the server reports to queries, from a real match: the local match's server with two bots
// and one person's session over the in-memory network.
#include <string>

#include <gtest/gtest.h>

#include "client/core/session.hpp"
#include "client/local/local_match.hpp"
#include "common/world/collision.hpp"
#include "common/world/level.hpp"

namespace howl {
namespace {

TEST(QueryInfo, CountsJoinedPlayersAndBotsApart) {
  Level level;
  std::string error;
  LocalMatchConfig config;
  config.server.level_path = std::string(HOWL_SOURCE_DIR) + "/assets/levels/arena.gltf";
  config.server.log_to_stdout = false;
  config.server.name = "den";
  config.server.max_players = 5;
  config.bots = 2;
  ASSERT_TRUE(LoadLevel(config.server.level_path, &level, &error)) << error;
  CollisionWorld world;
  world.Build(level.positions, level.indices);
  LocalMatch match;
  ASSERT_TRUE(match.Start(config, &world, &level, 0.0, &error)) << error;
  ClientSession person(&world, &level);
  match.Join(&person, "wolf", ConnectOptions{}, 0.0);
  for (int k = 1; k <= 120; ++k) {
    match.Advance(k / 60.0);
    person.Poll(k / 60.0);
  }
  ASSERT_TRUE(person.InMatch());

  const ServerInfo info = match.server().QueryInfo();
  EXPECT_EQ(info.name, "den");
  EXPECT_EQ(info.map, "arena");
  EXPECT_EQ(info.max_players, 5);
  EXPECT_EQ(info.players, 3);
  EXPECT_EQ(info.bots, 2);
  EXPECT_EQ(info.version, std::to_string(kProtocolVersion));
  ASSERT_EQ(info.player_list.size(), 3u);
  int bots = 0;
  for (const ServerInfo::Player& p : info.player_list) {
    EXPECT_EQ(p.bot, p.name != "wolf") << p.name;
    EXPECT_GT(p.duration_s, 1.0f);
    EXPECT_LE(p.duration_s, 2.0f);
    bots += p.bot ? 1 : 0;
  }
  EXPECT_EQ(bots, 2);
  bool has_round = false;
  for (const auto& [name, value] : info.rules)
    has_round = has_round || (name == "round" && value == "1");
  EXPECT_TRUE(has_round);

  // Leaving takes a player out of the count.
  person.Disconnect();
  for (int k = 121; k <= 180; ++k) {
    match.Advance(k / 60.0);
    person.Poll(k / 60.0);
  }
  EXPECT_EQ(match.server().QueryInfo().players, 2);
  EXPECT_EQ(match.server().QueryInfo().bots, 2);
}

}  // namespace
}  // namespace howl
