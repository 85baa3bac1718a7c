#include "client/audio/game_sounds.hpp"

#include <algorithm>

#include <glm/geometric.hpp>

namespace howl {

namespace {

constexpr float kShotGain = 0.8f;
constexpr float kHitGain = 0.9f;
constexpr float kActivateGain = 0.8f;
constexpr float kJingleGain = 0.6f;
constexpr float kFootstepGain = 0.7f;
}  // namespace

void GameSounds::Collect(const GameView& view, std::span<const PlayerFeet> feet,
                         const glm::vec3& listener, std::vector<SoundCue>* out) {
  for (const GameEvent& e : view.events) {
    switch (e.kind) {
      case GameEvent::Kind::kShot:
        out->push_back({SoundId::kShot, e.from, false, kShotGain, 1.0f});
        // As the shot was resolved: a rail target has moved on since the shooter's view.
        if (e.on_target) {
          out->push_back({SoundId::kHit, e.to, false, kHitGain, 1.0f});
        }
        break;
      case GameEvent::Kind::kScore:
        out->push_back({SoundId::kActivate, e.to, false, kActivateGain, 1.0f});
        break;
      case GameEvent::Kind::kRoundStart:
        out->push_back({SoundId::kRoundStart, glm::vec3(0.0f), true, kJingleGain, 1.0f});
        break;
      case GameEvent::Kind::kRoundEnd:
        out->push_back({SoundId::kRoundEnd, glm::vec3(0.0f), true, kJingleGain, 1.0f});
        break;
      case GameEvent::Kind::kHitMarker:
        break;  // the shot's own hit sound already plays where it stopped
    }
  }

  std::vector<SoundCue> steps;
  std::map<uint32_t, std::vector<uint32_t>> seen;
  for (const PlayerFeet& p : feet) {
    std::vector<uint32_t> counts(p.feet.size());
    for (size_t leg = 0; leg < p.feet.size(); ++leg)
      counts[leg] = p.feet[leg].landings;
    auto it = landings_.find(p.id);
    if (it != landings_.end() && it->second.size() == counts.size()) {
      for (size_t leg = 0; leg < counts.size(); ++leg) {
        if (counts[leg] <= it->second[leg]) continue;
        const glm::vec3& at = p.feet[leg].position;
        if (glm::length(at - listener) > kFootstepRange_m) continue;
        // Legs differ a little in pitch so a gait does not tick like a clock.
        const float pitch = 0.94f + 0.04f * static_cast<float>(leg % 3);
        steps.push_back({SoundId::kFootstep, at, false, kFootstepGain, pitch});
      }
    }
    seen[p.id] = std::move(counts);
  }
  landings_ = std::move(seen);
  std::stable_sort(steps.begin(), steps.end(), [&](const SoundCue& a, const SoundCue& b) {
    return glm::length(a.position - listener) < glm::length(b.position - listener);
  });
  if (steps.size() > static_cast<size_t>(kMaxFootstepsPerFrame))
    steps.resize(kMaxFootstepsPerFrame);
  out->insert(out->end(), steps.begin(), steps.end());
}

}  // namespace howl
