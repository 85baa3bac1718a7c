// howl-check: the client in its check mode, for the screenshot tests. The player's flags of howl,
// plus --frames N (fixed 1/60 s steps, counted once the player is in the match), --screenshot,
// --script-fire (with --fire-lead), --script-walk and --scene.
#include <cstdio>
#include <string>

#include <CLI/CLI.hpp>

#include "client/app/app.hpp"
#include "client/app/player_flags.hpp"
#include "common/core/flag_parse.hpp"
#include "tests/check/check_mode.hpp"

int main(int argc, char** argv) {
  howl::AppOptions opt;
  howl::CheckOptions check;
  CLI::App cli{"howl-check: the howl client run unattended for a number of frames"};
  CLI::Option* connect = howl::AddPlayerFlags(&cli, &opt);
  CLI::Option* frames =
      cli.add_option("--frames", check.frames, "render N frames (fixed 1/60 s steps), then exit")
          ->check(CLI::PositiveNumber);
  cli.add_option("--screenshot", check.screenshot,
                 "write the last frame to this PNG (with --frames)");
  cli.add_flag("--script-fire", check.script_fire,
               "the local player shoots the target nearest the view centre near the last frame");
  cli.add_option("--script-walk", check.script_walk,
                 "FIRST LAST: the local player walks forward from counted frame FIRST to before "
                 "LAST (the sound test's footsteps)")
      ->check(CLI::NonNegativeNumber);
  cli.add_option(
         "--fire-lead", check.fire_lead,
         "with --script-fire: the shot fires on the Nth frame from the end (1: the last; 0: "
         "never, the aim alone)")
      ->check(CLI::NonNegativeNumber);
  cli.add_flag("--after-round-end", check.after_round_end,
               "count --frames from the first intermission (the embedded bots clear a round)");
  cli.add_option("--screen-shots", check.screen_shots,
                 "a folder: a picture of each screen as it shows (N-NAME.png), with a line "
                 "giving its window and buttons")
      ->check(CLI::ExistingDirectory);
  std::string scene = "none";
  cli.add_option(
         "--scene", scene,
         "stage a scene before counting --frames: 'stairs' walks the player and two bots "
         "onto the stairs (more bots onto the ramp); 'aim' stands three in file, aiming level, "
         "up and down, seen from the side; 'wall' stands the player beside a wall on its camera's "
         "shoulder side; 'blocked' stands it behind a pillar that blocks its gun's line to the "
         "target the camera sees past the pillar; 'tail' stands the player seen from its right, "
         "then turns it a quarter turn left from frame 90")
      ->check(CLI::IsMember({"none", "stairs", "aim", "wall", "blocked", "tail"}))
      ->excludes(connect);
  if (const auto exit_code = howl::ParseFlags(cli, argc, argv)) return *exit_code;
  howl::ParseScene(scene, &check.scene);
  if (frames->count() == 0) {
    std::fprintf(
        stderr, "howl-check: %s\n",
        check.screenshot.empty() ? "--frames N is required" : "--screenshot needs --frames N");
    return 2;
  }
  check.bots = opt.bots;
  howl::CheckMode mode(check);
  return howl::RunApp(opt, &mode);
}
