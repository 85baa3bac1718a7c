#include "client/app/player_flags.hpp"

#include <string>

namespace howl {

CLI::Option* AddPlayerFlags(CLI::App* cli, AppOptions* opt) {
  opt->level_path = std::string(HOWL_ASSET_DIR) + "/levels/arena.gltf";
  opt->character_path = std::string(HOWL_ASSET_DIR) + "/characters/wolf.rig.json";
  opt->shader_dir = HOWL_SHADER_DIR;
  opt->sound_dir = std::string(HOWL_ASSET_DIR) + "/sounds";

  CLI::Option* connect = cli->add_option(
      "--connect", opt->connect, "server HOST:PORT; without it a local server and bots start");
  cli->add_option("--name", opt->name, "player name")->check([](const std::string& s) {
    return s.empty() || s.size() > 16 ? std::string("names are 1 to 16 bytes") : std::string();
  });
  cli->add_option("--bots", opt->bots, "bots in the local match")->check(CLI::Range(0, 63));
  cli->add_option("--bot-fire-interval", opt->bot_fire_interval_s,
                  "seconds between an embedded bot's shots, and before its first")
      ->check(CLI::Range(0.0, 3600.0));
  cli->add_option("--bot-skill", opt->bot_skill,
                  "0 to 1: the embedded bots' reaction time, aim error, turn rate and target "
                  "choice (1: the best)")
      ->check(CLI::Range(0.0, 1.0));
  cli->add_option("--level", opt->level_path, "level glTF file")->check(CLI::ExistingFile);
  cli->add_option("--character", opt->character_path,
                  "character rig profile (JSON beside its glTF)");
  cli->add_option("--shaders", opt->shader_dir, "folder with the GLSL shaders")
      ->check(CLI::ExistingDirectory);
  cli->add_option("--sounds", opt->sound_dir,
                  "folder with the WAV sounds (a missing or bad one is silent, with a warning)")
      ->check(CLI::ExistingDirectory);
  cli->add_flag("--mute", opt->mute, "start muted (overrides the saved setting)");
  cli->add_flag("--audio-log", opt->audio_log,
                "print each sound as it starts: output clock seconds, name, length, position");
  cli->add_flag("--stats", opt->stats,
                "print CPU ms per frame: net, simulation, animation, render");
  cli->add_option("--width", opt->width, "window width, pixels")->check(CLI::Range(64, 16384));
  cli->add_option("--height", opt->height, "window height, pixels")->check(CLI::Range(64, 16384));
  cli->add_flag("--fullscreen", opt->fullscreen, "start fullscreen");
  cli->add_flag("--debug-view", opt->debug_view,
                "start with the IK debug view on (F1): targets, poles and chains");
  cli->add_flag("--find-games", opt->find_games, "start with the Find games screen open");
  cli->add_option("--discovery-port", opt->discovery_port,
                  "UDP port the Find games screen pings for LAN servers")
      ->check(CLI::Range(1, 65535));
  cli->add_option("--lan-address", opt->lan_addresses,
                  "broadcast address to ping for LAN servers (repeatable; default: "
                  "127.255.255.255 and every interface's broadcast address)")
      ->check(CLI::ValidIPV4);
  cli->add_option("--record", opt->record_path,
                  "write what this client receives to a demo file (play it with --demo or "
                  "howl-demo)");
  CLI::Option* demo = cli->add_option(
      "--demo", opt->demo_path,
      "play a demo file back: Space pauses, [ and ] halve and double the speed "
      "(0.25x-4x), Left/Right seek 5 s, Home restarts, Tab follows the next player, "
      "F frees the camera (WASD moves it)");
  cli->add_option("--seek", opt->demo_seek_s, "with --demo: start this many seconds in")
      ->check(CLI::Range(0.0, 1e6))
      ->needs(demo);
  return connect;
}

}  // namespace howl
