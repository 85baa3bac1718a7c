// The Find games screen (Dear ImGui): LAN servers that answered a discovery ping, the favourites
// (added and removed here, kept in favourites.txt) and a typed address, each row with name,
// level, players and ping. Choosing a row asks the loop to join that server. The searching is
// client/core/server_browser.hpp; this only draws it and keeps the favourites file.
#pragma once

#include <string>
#include <vector>

#include "client/app/screens.hpp"
#include "client/core/server_browser.hpp"

namespace howl {

class FindGamesScreen {
 public:
  // Opens the browser's socket and reads the favourites file; a failure is shown on the screen.
  void Init(const BrowserOptions& options, const std::string& favourites_path);
  bool IsOpen() const { return open_; }
  // Shows the screen and starts a search.
  void Open(double now_s);
  void Close() { open_ = false; }
  // A join that failed to start, shown until the next search.
  void SetError(const std::string& error) { error_ = error; }

  // Polls the search and builds the window in the current ImGui frame (between Hud::Build and
  // Hud::Render), recording where it is in *shown. Returns the HOST:PORT the player chose to
  // join, else empty.
  std::string Build(double now_s, ShownScreen* shown);

 private:
  void Refresh(double now_s);
  void Report();
  void SaveFavourites();
  bool IsFavourite(const std::string& address) const;

  ServerBrowser browser_;
  bool ready_ = false;  // the browser's socket is open
  bool open_ = false;
  std::string error_;
  std::string favourites_path_;
  std::vector<std::string> favourites_;
  char direct_[256] = {};
  std::string selected_;  // address of the selected row
  bool reported_ = true;  // the last search's result has been printed
};

}  // namespace howl
