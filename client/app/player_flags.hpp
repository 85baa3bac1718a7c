// The player-facing command-line flags (connect, name, bots, level, window, stats, ...), shared
// by howl and the check tool so both read them the same way.
#pragma once

#include <CLI/CLI.hpp>

#include "client/app/app.hpp"

namespace howl {

// Sets *options' asset paths to the committed assets and adds the flags that fill *options to
// `cli`. Returns the --connect option, for flags that exclude it.
CLI::Option* AddPlayerFlags(CLI::App* cli, AppOptions* options);

}  // namespace howl
