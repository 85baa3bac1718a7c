// howl: the graphical client. With no --connect it plays a local match with bots;
// --list-servers prints the servers the Find games screen would list, without a window.
#include <CLI/CLI.hpp>

#include "client/app/app.hpp"
#include "client/app/list_servers.hpp"
#include "client/app/player_flags.hpp"
#include "client/core/favourites.hpp"
#include "common/core/flag_parse.hpp"

int main(int argc, char** argv) {
  howl::AppOptions opt;
  CLI::App cli{"howl: third-person wolf shooter"};
  howl::AddPlayerFlags(&cli, &opt);
  bool list_servers = false;
  CLI::Option* list = cli.add_flag(
      "--list-servers", list_servers,
      "print the LAN servers and favourites that answer as JSON, then exit (no window)");
  std::string query;
  cli.add_option("--query", query, "with --list-servers: query this HOST:PORT too")
      ->needs(list)
      ->check([](const std::string& s) {
        return howl::PlausibleAddress(s) ? std::string() : "not a HOST:PORT address: " + s;
      });
  if (const auto exit_code = howl::ParseFlags(cli, argc, argv)) return *exit_code;
  if (list_servers) {
    howl::ListServersOptions ls;
    ls.browser.discovery_port = opt.discovery_port;
    ls.browser.lan_addresses = opt.lan_addresses;
    ls.favourites_path = howl::FavouritesPath();
    ls.query = query;
    return howl::ListServers(ls);
  }
  return howl::RunApp(opt);
}
