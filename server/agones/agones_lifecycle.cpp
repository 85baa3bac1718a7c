#include "server/agones/agones_lifecycle.hpp"

#include <filesystem>

#include "common/net/protocol.hpp"
#include "server/agones/label_value.hpp"

namespace howl {

AgonesLifecycle::AgonesLifecycle(const AgonesLifecycleOptions& options)
    : options_(options), worker_(std::make_unique<AgonesSdk>(options.sdk), options.worker) {}

void AgonesLifecycle::OnStarted(const std::string& level_path) {
  worker_.Post(AgonesRequest::Of(AgonesRequest::Kind::kReady));
  const std::string stem = std::filesystem::path(level_path).stem().string();
  worker_.Post(AgonesRequest::Label(kLevelLabel, SanitizeLabelValue(stem)));
  worker_.Post(AgonesRequest::Label(kProtocolLabel, std::to_string(kProtocolVersion)));
  worker_.Post(AgonesRequest::Of(AgonesRequest::Kind::kGetGameServer));
}

bool AgonesLifecycle::OnTick(double now_s, size_t player_count) {
  if (!pinged_ || now_s - last_ping_s_ >= options_.health_interval_s) {
    worker_.Post(AgonesRequest::Of(AgonesRequest::Kind::kHealth));
    pinged_ = true;
    last_ping_s_ = now_s;
  }
  const auto players = static_cast<int64_t>(player_count);
  if (players != reported_players_) {
    worker_.Post(AgonesRequest::Counter(options_.player_counter, players));
    reported_players_ = players;
  }
  return !worker_.ReadyFailed();
}

void AgonesLifecycle::OnStopping() {
  if (stopped_) return;
  stopped_ = true;
  worker_.Post(AgonesRequest::Of(AgonesRequest::Kind::kShutdown));
  worker_.Drain(options_.drain_timeout_s);
}

}  // namespace howl
