// `howl-rig skeleton`: a model's joint tree with rest positions in character space, the listing
// a rig profile is written from.
#pragma once

#include <string>

#include <glm/mat4x4.hpp>

#include "common/anim/skinned_model.hpp"

namespace howl {

// One line per joint, children under their parent indented two spaces per level, in depth-first
// order (children by index): index, name, rest position in character space (metres, +Y up, +Z
// forward) after `model_to_character`, and the bone length to the parent (metres).
std::string FormatSkeleton(const Skeleton& skeleton, const glm::mat4& model_to_character);

}  // namespace howl
