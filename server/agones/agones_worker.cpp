#include "server/agones/agones_worker.hpp"

#include <algorithm>
#include <cstdio>

#include "common/core/log.hpp"

namespace howl {
namespace {

const char* KindName(AgonesRequest::Kind kind) {
  switch (kind) {
    case AgonesRequest::Kind::kReady:
      return "ready";
    case AgonesRequest::Kind::kHealth:
      return "health";
    case AgonesRequest::Kind::kSetLabel:
      return "label";
    case AgonesRequest::Kind::kSetCounter:
      return "counter";
    case AgonesRequest::Kind::kGetGameServer:
      return "gameserver";
    case AgonesRequest::Kind::kShutdown:
      return "shutdown";
  }
  return "?";
}

std::string Seconds(double s) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.2f", s);
  return buf;
}

}  // namespace

AgonesWorker::AgonesWorker(std::unique_ptr<AgonesSdk> sdk, const AgonesWorkerOptions& options)
    : sdk_(std::move(sdk)), options_(options) {
  thread_ = std::thread([this] { Run(); });
}

AgonesWorker::~AgonesWorker() {
  Drain(0.0);
}

void AgonesWorker::Log(const std::string& text) const {
  if (options_.log_to_stdout) LogLine("server", text);
}

void AgonesWorker::Post(AgonesRequest request) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (closing_) return;
  for (AgonesRequest& queued : queue_) {
    if (queued.kind != request.kind) continue;
    if (request.kind == AgonesRequest::Kind::kHealth) return;
    if (request.kind == AgonesRequest::Kind::kSetCounter && queued.key == request.key) {
      queued.count = request.count;
      return;
    }
  }
  if (queue_.size() >= options_.max_queue) {
    // Logged at powers of two so a stuck sidecar cannot flood the log.
    ++dropped_;
    if ((dropped_ & (dropped_ - 1)) == 0) {
      Log(std::string("agones queue full: dropped ") + KindName(request.kind) +
          " dropped_total=" + std::to_string(dropped_));
    }
    return;
  }
  queue_.push_back(std::move(request));
  wake_.notify_one();
}

bool AgonesWorker::ReadyFailed() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return ready_failed_;
}

void AgonesWorker::Drain(double timeout_s) {
  std::unique_lock<std::mutex> lock(mutex_);
  if (!thread_.joinable()) return;
  closing_ = true;
  wake_.notify_all();
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                           std::chrono::duration<double>(std::max(0.0, timeout_s)));
  const bool drained =
      idle_.wait_until(lock, deadline, [this] { return queue_.empty() && !busy_; });
  if (!drained) {
    const size_t left = queue_.size() + (busy_ ? 1 : 0);
    if (timeout_s > 0.0) {
      Log("agones drain timed out after " + Seconds(timeout_s) +
          " s: unsent=" + std::to_string(left));
    }
  }
  stop_ = true;
  queue_.clear();
  wake_.notify_all();
  lock.unlock();
  thread_.join();
}

void AgonesWorker::Run() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (true) {
    wake_.wait(lock, [this] { return stop_ || !queue_.empty(); });
    if (stop_) break;
    const AgonesRequest request = std::move(queue_.front());
    queue_.pop_front();
    busy_ = true;
    lock.unlock();
    Execute(request);
    lock.lock();
    busy_ = false;
    if (queue_.empty()) idle_.notify_all();
  }
}

void AgonesWorker::Execute(const AgonesRequest& request) {
  if (request.kind != AgonesRequest::Kind::kShutdown && ReadyFailed()) {
    // A sidecar that never took Ready would refuse these too; only Shutdown is still worth a try.
    return;
  }
  switch (request.kind) {
    case AgonesRequest::Kind::kReady:
      SendReady();
      return;
    case AgonesRequest::Kind::kHealth: {
      const AgonesCallResult r = sdk_->Health();
      if (r.ok) {
        if (health_failures_ > 0) {
          Log("agones health ok after " + std::to_string(health_failures_) + " failed pings");
        } else if (!health_ok_logged_) {
          Log("agones health ok");
        }
        health_ok_logged_ = true;
        health_failures_ = 0;
      } else if (health_failures_++ == 0) {
        // The rest of a failing streak is summed up when a ping gets through again.
        Log("agones health failed: " + r.error);
      }
      return;
    }
    case AgonesRequest::Kind::kSetLabel: {
      const AgonesCallResult r = sdk_->SetLabel(request.key, request.value);
      Log(r.ok ? "agones label " + request.key + "=" + request.value
               : "agones label " + request.key + " failed: " + r.error);
      return;
    }
    case AgonesRequest::Kind::kSetCounter: {
      const AgonesCallResult r = sdk_->SetCounter(request.key, request.count);
      Log(r.ok ? "agones counter " + request.key + "=" + std::to_string(request.count)
               : "agones counter " + request.key + " failed: " + r.error);
      return;
    }
    case AgonesRequest::Kind::kGetGameServer: {
      GameServerInfo info;
      const AgonesCallResult r = sdk_->GetGameServer(&info);
      Log(r.ok ? "agones gameserver state=" + (info.state.empty() ? "?" : info.state) +
                     " name=" + (info.name.empty() ? "?" : info.name) +
                     " address=" + (info.address.empty() ? "?" : info.address)
               : "agones gameserver failed: " + r.error);
      return;
    }
    case AgonesRequest::Kind::kShutdown: {
      const AgonesCallResult r = sdk_->Shutdown();
      Log(r.ok ? std::string("agones shutdown") : "agones shutdown failed: " + r.error);
      return;
    }
  }
}

void AgonesWorker::SendReady() {
  const auto start = Clock::now();
  double delay_s = options_.ready_first_retry_s;
  for (int attempt = 1;; ++attempt) {
    const AgonesCallResult r = sdk_->Ready();
    const double elapsed_s = std::chrono::duration<double>(Clock::now() - start).count();
    if (r.ok) {
      Log(attempt == 1 ? std::string("agones ready")
                       : "agones ready attempts=" + std::to_string(attempt) +
                             " after_s=" + Seconds(elapsed_s));
      return;
    }
    std::unique_lock<std::mutex> lock(mutex_);
    if (closing_ || elapsed_s + delay_s > options_.ready_give_up_s) {
      ready_failed_ = true;
      lock.unlock();
      Log("agones ready failed: " + r.error + " (gave up after " + std::to_string(attempt) +
          " attempts, " + Seconds(elapsed_s) + " s)");
      return;
    }
    if (attempt == 1) {
      lock.unlock();
      Log("agones ready retrying: " + r.error);
      lock.lock();
    }
    if (wake_.wait_for(lock, std::chrono::duration<double>(delay_s), [this] { return closing_; })) {
      ready_failed_ = true;
      lock.unlock();
      Log("agones ready abandoned: the server is stopping");
      return;
    }
    delay_s = std::min(delay_s * 2.0, options_.ready_max_retry_s);
  }
}

}  // namespace howl
