#include "server/lag_compensation.hpp"

namespace howl {

void LagCompensation::Record(uint64_t tick, std::vector<std::pair<uint8_t, glm::vec3>> feet) {
  history_.push_back({tick, std::move(feet)});
  while (history_.size() > capacity_)
    history_.pop_front();
}

void LagCompensation::Rewind(double tick, uint64_t now_tick, uint8_t shooter,
                             const std::vector<std::pair<uint8_t, glm::vec3>>& present,
                             std::vector<ShotPlayer>* out) const {
  out->clear();
  const Entry* a = nullptr;
  const Entry* b = nullptr;
  for (const Entry& e : history_) {
    if (static_cast<double>(e.tick) <= tick) a = &e;
    if (static_cast<double>(e.tick) >= tick) {
      b = &e;
      break;
    }
  }
  if (a == nullptr || b == nullptr || static_cast<double>(now_tick) <= tick) {
    for (const auto& [id, feet] : present) {
      if (id != shooter) out->push_back({id, feet});
    }
    return;
  }
  const float t = b->tick == a->tick ? 0.0f
                                     : static_cast<float>((tick - static_cast<double>(a->tick)) /
                                                          static_cast<double>(b->tick - a->tick));
  for (const auto& [id, feet_b] : b->feet) {
    if (id == shooter) continue;
    // Only players still in the match can be hit.
    bool playing = false;
    for (const auto& p : present)
      playing = playing || p.first == id;
    if (!playing) continue;
    glm::vec3 feet = feet_b;
    for (const auto& [id_a, feet_a] : a->feet) {
      if (id_a == id) feet = feet_a + (feet_b - feet_a) * t;
    }
    out->push_back({id, feet});
  }
}

}  // namespace howl
