// What a frame shows, from the game's view and the players' poses: the RenderFrame (characters
// with their fur tints, targets, lasers and sparks, the IK debug overlay) and the HUD's name
// tags. World space, metres.
#pragma once

#include <vector>

#include <glm/vec2.hpp>

#include "client/app/character_set.hpp"
#include "client/app/game_view.hpp"
#include "client/app/hud.hpp"
#include "client/app/renderer.hpp"

namespace howl {

class OrbitCamera;

// Fills *frame, reusing its buffers. `poses[i]` is `view.players[i]` animated this frame;
// `aspect` is the framebuffer's width over height; `debug_view` adds the IK targets, poles and
// chains.
void BuildRenderFrame(const GameView& view, const std::vector<CharacterPose>& poses,
                      const OrbitCamera& camera, float aspect, float fov_deg, bool debug_view,
                      RenderFrame* frame);

// A name tag above each other player's head that is in front of the camera, in window pixels
// (`window_px` the framebuffer size).
std::vector<NameTag> BuildNameTags(const GameView& view, const std::vector<CharacterPose>& poses,
                                   const OrbitCamera& camera, glm::vec2 window_px, float fov_deg);

}  // namespace howl
