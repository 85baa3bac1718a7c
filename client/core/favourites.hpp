// The player's favourite servers: a small text file of HOST:PORT lines in the user's config
// directory ($XDG_CONFIG_HOME/howl/favourites.txt, else ~/.config/howl/favourites.txt), kept by
// the Find games screen. Blank lines and lines starting with '#' are ignored.
#pragma once

#include <string>
#include <vector>

namespace howl {

// More are ignored, so a huge file cannot make the browser query without end.
constexpr size_t kMaxFavourites = 64;
constexpr size_t kMaxAddressBytes = 255;

// The file's path; empty when neither XDG_CONFIG_HOME nor HOME is set.
std::string FavouritesPath();

// Reads `path` into *addresses (trimmed, without duplicates, at most kMaxFavourites). A missing
// file is an empty list. False with *error (naming the file and line) when a line is no
// plausible address (empty host, spaces inside, over kMaxAddressBytes); the others are kept.
bool LoadFavourites(const std::string& path, std::vector<std::string>* addresses,
                    std::string* error);
// Writes the list, one a line, creating the directory; false with *error on failure.
bool SaveFavourites(const std::string& path, const std::vector<std::string>& addresses,
                    std::string* error);

// Plausible HOST[:PORT] text: no spaces or control characters, a host, at most
// kMaxAddressBytes. Whether it resolves is for the network to say.
bool PlausibleAddress(const std::string& text);
// Adds `address` (trimmed) unless present, invalid or the list is full; true when added.
bool AddFavourite(std::vector<std::string>* addresses, const std::string& address);
// True when it was there.
bool RemoveFavourite(std::vector<std::string>* addresses, const std::string& address);

}  // namespace howl
