// The screen a game that ended leaves behind: connection lost, server shut down, match over,
// refused, no answer, or left by the player. It says which and offers Reconnect (the same game
// again), Find games and Quit. The loop decides when it shows; this only words and draws it.
#pragma once

#include <string>

#include "client/app/network_game.hpp"
#include "client/app/screens.hpp"

namespace howl {

enum class ConnectionChoice { kNone, kReconnect, kFindGames, kQuit };

// What the screen says about an end: a title and one sentence.
struct EndWords {
  const char* tag = "";  // short, for logs and the check mode ("lost", "shut-down", ...)
  std::string title;     // "Connection lost"
  std::string message;   // "Nothing heard from 127.0.0.1:7777 for 2 s."
};
// `address` is the server's HOST:PORT, empty for the local match; `refusal` the server's reason
// (GameEnd::kRefused).
EndWords DescribeEnd(GameEnd end, const std::string& address, const std::string& refusal);
// The words as one log line: "connection lost: Nothing heard from ...".
std::string EndLine(const EndWords& words);

class ConnectionScreen {
 public:
  void Show(const EndWords& words) {
    words_ = words;
    end_ = words.tag;
    error_.clear();
  }
  // A Reconnect that could not start, shown under the message.
  void SetError(const std::string& error) { error_ = error; }
  const EndWords& Words() const { return words_; }

  // Builds the window in the current ImGui frame (between Hud::Build and Hud::Render) over a
  // dimmed game, and records where it is in *shown.
  ConnectionChoice Build(ShownScreen* shown);

 private:
  EndWords words_;
  std::string end_;
  std::string error_;
};

}  // namespace howl
