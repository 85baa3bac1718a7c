#include "client/app/network_game.hpp"

#include <pthread.h>

#include <algorithm>
#include <chrono>
#include <ctime>

#include "client/app/scene.hpp"
#include "client/bot/brain.hpp"
#include "client/core/session.hpp"
#include "common/sim/hitscan.hpp"
#include "common/world/collision.hpp"
#include "common/world/level.hpp"
#include "server/server.hpp"

namespace howl {

namespace {

constexpr double kTick_s = 1.0 / 60.0;  // input ticks, the server's default rate
constexpr float kLaserLife_s = 0.3f;
constexpr int kMaxTicksPerFrame = 8;  // a stalled frame does not flood the server
using Clock = std::chrono::steady_clock;

double MsSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

}  // namespace

struct NetworkGame::Bot {
  std::unique_ptr<ClientSession> session;
  BotBrain brain;
  WorldView view;
  double next_fire_s = 0.0;
};

NetworkGame::NetworkGame(const Level& level, const CollisionWorld& world)
    : level_(level), world_(world) {
  start_s_ = Now();
}

NetworkGame::~NetworkGame() {
  Disconnect();
  server_stop_ = true;
  if (server_thread_.joinable()) server_thread_.join();
}

double NetworkGame::Now() const {
  return std::chrono::duration<double>(Clock::now().time_since_epoch()).count() - start_s_;
}

bool NetworkGame::Start(const NetworkGameConfig& config, std::string* error) {
  address_ = config.connect;
  bot_fire_interval_s_ = config.bot_fire_interval_s;
  scene_ = config.scene;
  if (address_.empty()) {
    server_ = std::make_unique<Server>();
    ServerConfig sc;
    sc.bind_host = "127.0.0.1";
    sc.port = 0;  // any free port, so a howl-server already on 7777 does not collide
    sc.level_path = config.level_path;
    sc.name = "local";
    sc.log_to_stdout = false;
    sc.max_players = static_cast<size_t>(std::clamp(config.bots + 1, 1, 64));
    sc.max_per_address = 0;  // every player of a local match comes from loopback
    if (!server_->Start(sc, error)) {
      *error = "embedded server: " + *error;
      return false;
    }
    address_ = "127.0.0.1:" + std::to_string(server_->Port());
    server_thread_ = std::thread([this] { server_->Run(server_stop_); });
    has_server_clock_ = pthread_getcpuclockid(server_thread_.native_handle(), &server_clock_) == 0;
    for (int i = 0; i < config.bots; ++i) {
      auto bot = std::make_unique<Bot>();
      bot->session = std::make_unique<ClientSession>(&world_, &level_);
      bot->brain = BotBrain(&world_, &level_, 1013u + static_cast<uint32_t>(i) * 7919u);
      if (!bot->session->Connect(address_, "bot-" + std::to_string(i), ConnectOptions{}, Now(),
                                 error)) {
        return false;
      }
      bots_.push_back(std::move(bot));
    }
  }
  session_ = std::make_unique<ClientSession>(&world_, &level_);
  if (!session_->Connect(address_, config.name, ConnectOptions{}, Now(), error)) return false;
  view_.net.online = true;
  view_.net.status = "connecting to " + address_;
  next_tick_s_ = Now();
  rate_window_start_s_ = Now();
  return true;
}

void NetworkGame::Disconnect() {
  if (session_) session_->Disconnect();
  for (auto& bot : bots_)
    bot->session->Disconnect();
}

void NetworkGame::AddLaser(uint32_t shooter, const glm::vec3& from, const glm::vec3& to, bool hit) {
  view_.lasers.push_back({shooter, from, to, 0.0f, hit});
}

void NetworkGame::Tick(const PlayerCommand& command, double now) {
  ClientSession& s = *session_;
  if (s.InMatch()) {
    const bool fire = pending_fire_ && s.CanFire();
    if (fire) {
      // Our own laser shows at once, predicted; the server's echo of it is skipped.
      std::vector<ShotTarget> targets;
      for (const GameTarget& t : view_.targets)
        targets.push_back({t.position, t.radius});
      const glm::vec3 origin = MuzzlePosition(s.Predicted().position, command.yaw);
      ShotResult result;
      if (ResolveShot(world_, MoveParams{}, origin, command.aim_point, targets, {}, &result)) {
        AddLaser(s.PlayerId(), origin, result.end, result.hit != HitKind::kNothing);
      }
    }
    s.SendInput(command.forward, command.right, command.yaw, command.aim_point, fire, now);
    if (fire) pending_fire_ = false;
  }
  for (size_t i = 0; i < bots_.size(); ++i) {
    Bot& bot = *bots_[i];
    ClientSession& b = *bot.session;
    if (!b.InMatch()) continue;
    b.TakeShots();
    b.TakeScores();
    b.TakeRounds();
    b.Sample(now, &bot.view);
    BotCommand cmd =
        bot.brain.Think(bot.view, b.Predicted(), b.CanFire(), static_cast<float>(kTick_s));
    const int slot = static_cast<int>(i) + 1;
    if (scene_ && scene_->HasSlot(slot)) {
      // A staged scene walks this bot to its spot; it looks ahead and holds fire so the
      // targets stay red.
      const SceneMove m = scene_->Steer(slot, b.Predicted().position);
      cmd.forward = m.forward;
      cmd.right = m.right;
      cmd.yaw = m.yaw;
      cmd.aim_point = MuzzlePosition(b.Predicted().position, m.yaw) + YawForward(m.yaw) * 10.0f;
      cmd.fire = false;
    }
    // Embedded bots are sparring partners: they shoot less often than the server allows so a
    // human still finds targets to hit.
    if (cmd.fire && now < bot.next_fire_s) cmd.fire = false;
    if (cmd.fire) bot.next_fire_s = now + bot_fire_interval_s_;
    b.SendInput(cmd.forward, cmd.right, cmd.yaw, cmd.aim_point, cmd.fire, now);
  }
}

bool NetworkGame::InMatch() const {
  return session_ && session_->InMatch();
}

bool NetworkGame::Failed() const {
  if (!session_) return true;
  const ConnectionState s = session_->State();
  return s == ConnectionState::kRefused || s == ConnectionState::kTimedOut ||
         s == ConnectionState::kDisconnected;
}

double NetworkGame::EmbeddedServerCpuMs() const {
  // The server ticks on its own thread; its CPU clock says what the match cost this process.
  timespec ts{};
  if (!has_server_clock_ || clock_gettime(server_clock_, &ts) != 0) return 0.0;
  return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) * 1e-6;
}

void NetworkGame::Update(const PlayerCommand& command, double dt_s) {
  // Net: the sessions' receive side (ENet service, decoding, reconciliation). Everything else
  // (input ticks with their prediction, the bots' brains, interpolation, this translation) is
  // simulation, which the caller takes as the rest of Update.
  if (command.fire) pending_fire_ = true;
  const double now = Now();
  Clock::time_point t0 = Clock::now();
  session_->Poll(now);
  for (auto& bot : bots_)
    bot->session->Poll(now);
  ClientSession& s = *session_;
  for (const ShotEvent& e : s.TakeShots()) {
    if (e.shooter == s.PlayerId()) continue;
    AddLaser(e.shooter, e.origin, e.end, e.hit != HitKind::kNothing);
  }
  s.TakeScores();
  s.TakeRounds();
  net_ms_ = MsSince(t0);

  int ticks = 0;
  while (next_tick_s_ <= now && ticks < kMaxTicksPerFrame) {
    Tick(command, now);
    next_tick_s_ += kTick_s;
    ++ticks;
  }
  if (next_tick_s_ < now) next_tick_s_ = now;  // fell behind: drop the backlog

  // The session's view, translated.
  WorldView w;
  s.Sample(now, &w);
  view_.time_s = w.render_tick * kTick_s;
  view_.players.clear();
  for (const PlayerView& p : w.players) {
    GamePlayer g;
    g.id = p.id;
    g.name = p.name;
    if (g.name.empty()) {
      auto it = s.Names().find(p.id);
      g.name = it != s.Names().end() ? it->second : "player " + std::to_string(p.id);
    }
    g.feet = p.position;
    g.yaw = p.is_local ? command.yaw : p.yaw;
    g.velocity = p.velocity;
    g.aim_point = p.is_local ? command.aim_point : p.aim_point;
    g.score = p.score;
    g.is_local = p.is_local;
    g.ping_ms = p.is_local ? static_cast<int>(s.RttMs()) : -1;
    view_.players.push_back(g);
  }
  view_.targets.resize(w.targets.size());
  int left = 0;
  for (size_t i = 0; i < w.targets.size(); ++i) {
    view_.targets[i].position = w.targets[i].position;
    view_.targets[i].radius = i < level_.targets.size() ? level_.targets[i].radius : 0.4f;
    view_.targets[i].active = w.targets[i].active;
    if (!w.targets[i].active) ++left;
  }
  view_.round.number = std::max<int>(w.round, 1);
  view_.round.targets_left = left;
  view_.round.phase =
      w.phase == RoundPhase::kIntermission ? GameRound::Phase::kEnded : GameRound::Phase::kPlaying;
  view_.round.countdown_s = static_cast<float>(w.phase_time_left_s);

  GameNet& n = view_.net;
  n.ping_ms = static_cast<float>(s.RttMs());
  const SessionStats& st = s.Stats();
  if (now - rate_window_start_s_ >= 1.0) {
    n.snapshot_hz = static_cast<float>(static_cast<double>(st.snapshots - last_snapshots_) /
                                       (now - rate_window_start_s_));
    last_snapshots_ = st.snapshots;
    rate_window_start_s_ = now;
  }
  n.prediction_error_m =
      st.reconciliations > 0
          ? static_cast<float>(st.prediction_error_sum / static_cast<double>(st.reconciliations))
          : 0.0f;
  // Snapshots that never arrived, from the rate the server promised.
  const float promised = std::max<float>(s.ServerInfo().snapshot_rate, 1.0f);
  n.loss = n.snapshot_hz > 0.0f ? std::clamp(1.0f - n.snapshot_hz / promised, 0.0f, 1.0f) : 0.0f;
  switch (s.State()) {
    case ConnectionState::kConnected:
      n.status = (server_ ? "local match on " : "connected to ") + address_;
      break;
    case ConnectionState::kRefused:
      n.status = std::string("refused: ") + ReasonText(s.Reason());
      break;
    default:
      n.status = std::string(StateText(s.State())) + " (" + address_ + ")";
      break;
  }
  for (GameLaser& l : view_.lasers)
    l.age_s += static_cast<float>(dt_s);
  std::erase_if(view_.lasers, [](const GameLaser& l) { return l.age_s > kLaserLife_s; });
}

}  // namespace howl
