// The client's game loop: platform, game (local match or remote session), animation, camera,
// renderer and HUD, in update-then-draw order.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "common/net/discovery.hpp"

namespace howl {

class FrameHook;

// The player-facing options (the flags of howl, player_flags.hpp).
struct AppOptions {
  std::string connect;  // HOST:PORT; empty starts a local match
  std::string name = "player";
  int bots = 3;
  double bot_fire_interval_s = 0.0;  // seconds between an embedded bot's shots, beyond its skill's
  double bot_skill = 0.5;            // the embedded bots' skill, 0 to 1 (BotSkill::FromLevel)
  std::string level_path;
  std::string character_path;
  std::string shader_dir;
  std::string sound_dir;   // the WAV files of client/audio/sound_id.hpp
  bool mute = false;       // start muted (the Mute setting; overrides the saved one)
  bool audio_log = false;  // print each sound as it starts, with the output clock
  bool stats = false;      // print CPU ms per frame split by phase at exit
  int width = 1280, height = 720;
  bool fullscreen = false;                   // overrides the saved setting when set
  bool debug_view = false;                   // start with the IK debug view (F1) on
  bool find_games = false;                   // start with the Find games screen open
  uint16_t discovery_port = kDiscoveryPort;  // where the Find games screen pings for LAN servers
  std::vector<std::string> lan_addresses;    // broadcast addresses it pings; empty: every LAN's
  std::string record_path;                   // write what the session receives to this demo
  std::string demo_path;                     // play this demo back instead of playing
  double demo_seek_s = 0.0;                  // where the demo starts, seconds
};

// Runs until the window closes, the player quits or `hook` (may be null; not owned) ends the
// loop. Returns the process exit code: 1 when an asset, the window or the game fails to start,
// 2 when the demo to play cannot be used, else the hook's ExitCode() (0 without a hook).
int RunApp(const AppOptions& options, FrameHook* hook = nullptr);

}  // namespace howl
