#include "client/local/local_match.hpp"

#include <ctime>

namespace howl {
namespace {

double ThreadCpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) * 1e-6;
}

}  // namespace

LocalMatch::LocalMatch() = default;

LocalMatch::~LocalMatch() {
  bots_.clear();
  Stop();
}

bool LocalMatch::Start(const LocalMatchConfig& config, const CollisionWorld* world,
                       const Level* level, double now_s, std::string* error) {
  config_ = config;
  const size_t slots = config.server.max_players + kExtraPeerSlots;
  network_ = std::make_unique<MemoryNetwork>(config.seed, slots);
  server_ = std::make_unique<Server>();
  if (!server_->Start(config.server, network_->Listen(), error)) return false;
  running_ = true;
  ConnectOptions bot_connect = config.bot_connect;
  bot_connect.bot = true;
  for (int i = 0; i < config.bots; ++i) {
    const size_t index = static_cast<size_t>(i);
    const BotOptions& options =
        index < config.per_bot_options.size() ? config.per_bot_options[index] : config.bot_options;
    auto bot = std::make_unique<BotPlayer>(
        world, level, config.seed * 7919u + 1013u + static_cast<uint32_t>(i), options);
    Join(&bot->session(), "bot-" + std::to_string(i), bot_connect, now_s);
    bots_.push_back(std::move(bot));
  }
  return true;
}

void LocalMatch::Join(ClientSession* session, const std::string& name,
                      const ConnectOptions& options, double now_s) {
  session->Connect(network_->Connect(options.connect_data, config_.up, config_.down, now_s), name,
                   options, now_s);
}

void LocalMatch::Advance(double now_s) {
  if (!running_) return;
  const int rate = config_.server.tick_rate;
  const int ticks = server_clock_.Advance(now_s, rate);
  const double cpu0 = ThreadCpuMs();
  for (int i = ticks - 1; i >= 0; --i) {
    server_->Tick(server_clock_.LastTickTime() - static_cast<double>(i) / rate);
  }
  server_cpu_ms_ += ThreadCpuMs() - cpu0;
  for (auto& bot : bots_)
    bot->Step(now_s);
}

void LocalMatch::Stop() {
  if (!running_) return;
  running_ = false;
  server_->Shutdown(DisconnectReason::kServerShutdown, 0);
}

}  // namespace howl
