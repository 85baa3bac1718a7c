// Runs the Agones SDK calls on a thread of their own, fed by a small queue, so a slow or absent
// sidecar never holds up a tick. Calls go out in the order they were posted; Ready is retried
// with exponential backoff while the sidecar starts (it may come up after the game server).
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "server/agones/agones_sdk.hpp"

namespace howl {

struct AgonesRequest {
  enum class Kind : uint8_t { kReady, kHealth, kSetLabel, kSetCounter, kGetGameServer, kShutdown };
  Kind kind = Kind::kHealth;
  std::string key;    // label key or counter name
  std::string value;  // label value
  int64_t count = 0;  // counter count

  static AgonesRequest Of(Kind kind) { return AgonesRequest{kind, {}, {}, 0}; }
  static AgonesRequest Label(std::string key, std::string value) {
    return AgonesRequest{Kind::kSetLabel, std::move(key), std::move(value), 0};
  }
  static AgonesRequest Counter(std::string name, int64_t count) {
    return AgonesRequest{Kind::kSetCounter, std::move(name), {}, count};
  }
};

struct AgonesWorkerOptions {
  // Ready's backoff: the first retry after ready_first_retry_s, doubling up to ready_max_retry_s,
  // giving up once ready_give_up_s have passed since the first try.
  double ready_first_retry_s = 0.1;
  double ready_max_retry_s = 2.0;
  double ready_give_up_s = 30.0;
  // Health pings and counter updates merge into one already waiting, so the queue only grows if
  // the sidecar is stuck; past this, new requests are dropped.
  size_t max_queue = 32;
  bool log_to_stdout = true;
};

class AgonesWorker {
 public:
  AgonesWorker(std::unique_ptr<AgonesSdk> sdk, const AgonesWorkerOptions& options);
  // Drains with no wait.
  ~AgonesWorker();
  AgonesWorker(const AgonesWorker&) = delete;
  AgonesWorker& operator=(const AgonesWorker&) = delete;

  // Never waits for the network. A health ping joins one already queued; a counter update
  // replaces the count of one queued for the same counter. Ignored once Drain has begun.
  void Post(AgonesRequest request);

  // Ready gave up: the sidecar did not accept it within ready_give_up_s.
  bool ReadyFailed() const;

  // Sends what is queued, waiting at most timeout_s, then stops the thread; what is left is
  // dropped. A call in flight at the deadline still ends within the SDK's own timeouts.
  void Drain(double timeout_s);

 private:
  using Clock = std::chrono::steady_clock;

  void Run();
  void Execute(const AgonesRequest& request);
  void SendReady();
  void Log(const std::string& text) const;

  std::unique_ptr<AgonesSdk> sdk_;
  AgonesWorkerOptions options_;

  mutable std::mutex mutex_;
  std::condition_variable wake_;  // work posted, drain begun, or stop
  std::condition_variable idle_;  // the queue ran empty
  std::deque<AgonesRequest> queue_;
  bool busy_ = false;
  bool closing_ = false;  // Drain has begun: no more posts, no more Ready retries
  bool stop_ = false;
  bool ready_failed_ = false;
  size_t dropped_ = 0;

  // Worker thread only.
  uint32_t health_failures_ = 0;
  bool health_ok_logged_ = false;

  std::thread thread_;
};

}  // namespace howl
