// howl: the graphical client. With no --connect it plays a local match with bots.
#include <CLI/CLI.hpp>

#include "client/app/app.hpp"
#include "client/app/player_flags.hpp"

int main(int argc, char** argv) {
  howl::AppOptions opt;
  CLI::App cli{"howl: third-person wolf shooter"};
  howl::AddPlayerFlags(&cli, &opt);
  CLI11_PARSE(cli, argc, argv);
  return howl::RunApp(opt);
}
