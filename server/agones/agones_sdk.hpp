// A client for the Agones SDK sidecar's local HTTP REST API (the sidecar in a GameServer pod,
// reached on localhost at AGONES_SDK_HTTP_PORT). One blocking call per method, each bounded by
// short timeouts; the worker (agones_worker.hpp) runs them off the tick loop.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

namespace httplib {
class Client;
}

namespace howl {

// The sidecar's HTTP port when --agones is given and the environment names none.
constexpr uint16_t kDefaultAgonesSdkPort = 9358;

// Where the counters live: v1beta1 while Agones' CountsAndLists feature is beta, v1alpha1 in the
// older releases where it was alpha. The body is the same in both.
enum class AgonesApi : uint8_t { kV1Beta1, kV1Alpha1 };

// "v1beta1" or "v1alpha1"; false for anything else.
bool ParseAgonesApi(const std::string& text, AgonesApi* api);
const char* AgonesApiPrefix(AgonesApi api);

// A whole decimal port in 1-65535, as AGONES_SDK_HTTP_PORT must hold. False with a message
// naming the variable otherwise.
bool ParseAgonesSdkPort(const std::string& text, uint16_t* port, std::string* error);

// A counter name as it may appear in the request path: 1-63 of [A-Za-z0-9._-].
bool ValidAgonesCounterName(const std::string& name);

struct AgonesSdkOptions {
  std::string host = "localhost";
  uint16_t port = kDefaultAgonesSdkPort;
  AgonesApi api = AgonesApi::kV1Beta1;
  // A local sidecar answers in milliseconds; these only bound a hung one.
  double connect_timeout_s = 0.5;
  double io_timeout_s = 1.0;
};

// The fields howl reads back from GET /gameserver.
struct GameServerInfo {
  std::string name;   // object_meta.name
  std::string state;  // status.state: Scheduled, RequestReady, Ready, Allocated, Unhealthy, ...
  std::string address;
};

// Reads a GET /gameserver body. Fields that are missing or not strings stay empty; false with a
// message only when the body is not a JSON object.
bool ParseGameServer(const std::string& body, GameServerInfo* info, std::string* error);

struct AgonesCallResult {
  bool ok = false;
  // No TCP connection: the sidecar is not listening (yet). Worth retrying at pod start.
  bool unreachable = false;
  int status = 0;     // HTTP status, 0 without a response
  std::string error;  // why it failed, for the log
  std::string body;   // the response body
};

class AgonesSdk {
 public:
  explicit AgonesSdk(const AgonesSdkOptions& options);
  ~AgonesSdk();
  AgonesSdk(const AgonesSdk&) = delete;
  AgonesSdk& operator=(const AgonesSdk&) = delete;

  AgonesCallResult Ready();
  AgonesCallResult Health();
  AgonesCallResult Shutdown();
  // The sidecar stores it as the label agones.dev/sdk-<key>; `value` must already be a valid
  // Kubernetes label value (SanitizeLabelValue).
  AgonesCallResult SetLabel(const std::string& key, const std::string& value);
  // Sets the counter's count (not a difference), so a lost update is repaired by the next one.
  AgonesCallResult SetCounter(const std::string& name, int64_t count);
  AgonesCallResult GetGameServer(GameServerInfo* info);

  const AgonesSdkOptions& Options() const { return options_; }

 private:
  AgonesCallResult Send(const char* method, const std::string& path, const std::string& body);

  AgonesSdkOptions options_;
  std::unique_ptr<httplib::Client> client_;
};

}  // namespace howl
