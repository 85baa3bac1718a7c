// howl: the graphical client. With no --connect it plays a local match with bots.
#include <CLI/CLI.hpp>

#include "client/app/app.hpp"

int main(int argc, char** argv) {
  howl::AppOptions opt;
  opt.level_path = std::string(HOWL_ASSET_DIR) + "/levels/arena.gltf";
  opt.character_path = std::string(HOWL_ASSET_DIR) + "/characters/wolf.rig.json";
  opt.shader_dir = HOWL_SHADER_DIR;

  CLI::App cli{"howl: third-person wolf shooter"};
  CLI::Option* connect = cli.add_option(
      "--connect", opt.connect, "server HOST:PORT; without it a local server and bots start");
  cli.add_option("--name", opt.name, "player name")->check([](const std::string& s) {
    return s.empty() || s.size() > 16 ? std::string("names are 1 to 16 bytes") : std::string();
  });
  cli.add_option("--bots", opt.bots, "bots in the local match")->check(CLI::Range(0, 63));
  cli.add_option("--bot-fire-interval", opt.bot_fire_interval_s,
                 "seconds between an embedded bot's shots")
      ->check(CLI::Range(0.0, 3600.0));
  cli.add_option("--level", opt.level_path, "level glTF file")->check(CLI::ExistingFile);
  cli.add_option("--character", opt.character_path, "character rig profile (JSON beside its glTF)");
  cli.add_option("--shaders", opt.shader_dir, "folder with the GLSL shaders")
      ->check(CLI::ExistingDirectory);
  cli.add_option("--frames", opt.frames, "render N frames (fixed 1/60 s steps), then exit")
      ->check(CLI::PositiveNumber);
  cli.add_option("--screenshot", opt.screenshot,
                 "write the last frame to this PNG (with --frames)");
  cli.add_flag("--stats", opt.stats, "print CPU ms per frame: net, simulation, animation, render");
  cli.add_flag("--script-fire", opt.script_fire,
               "the local player shoots the target nearest the view centre near the last frame");
  cli.add_option("--width", opt.width, "window width, pixels")->check(CLI::Range(64, 16384));
  cli.add_option("--height", opt.height, "window height, pixels")->check(CLI::Range(64, 16384));
  cli.add_flag("--fullscreen", opt.fullscreen, "start fullscreen");
  cli.add_flag("--debug-view", opt.debug_view,
               "start with the IK debug view on (F1): targets, poles and chains");
  std::string scene = "none";
  cli.add_option("--scene", scene,
                 "stage a check-mode scene before counting --frames: 'stairs' walks the player "
                 "and two bots onto the stairs (more bots onto the ramp)")
      ->check(CLI::IsMember({"none", "stairs"}))
      ->excludes(connect);
  CLI11_PARSE(cli, argc, argv);
  howl::ParseScene(scene, &opt.scene);
  if (!opt.screenshot.empty() && opt.frames <= 0) {
    std::fprintf(stderr, "howl: --screenshot needs --frames N\n");
    return 2;
  }
  return howl::RunApp(opt);
}
