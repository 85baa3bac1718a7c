// The animation library's skinned wolf behind the CharacterSet interface.
#include "client/app/character.hpp"

namespace howl {

std::unique_ptr<CharacterSet> LoadWolf(const std::string& model_path, const CollisionWorld*,
                                       std::string* error) {
  *error = model_path + ": the character animator is not in this build yet";
  return nullptr;
}

}  // namespace howl
