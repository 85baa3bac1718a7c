#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <httplib.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <mutex>
#include <thread>
#include <vector>

#include "server/agones/agones_sdk.hpp"
#include "server/agones/agones_worker.hpp"
#include "server/agones/label_value.hpp"

namespace howl {
namespace {

TEST(AgonesLabel, SanitizedValuesAreValidLabelValues) {
  EXPECT_EQ(SanitizeLabelValue("arena"), "arena");
  EXPECT_EQ(SanitizeLabelValue("My Level (v2)"), "My-Level-v2");
  EXPECT_EQ(SanitizeLabelValue("__arena.v1__"), "arena.v1");
  EXPECT_EQ(SanitizeLabelValue("\xc3\xa9t\xc3\xa9"), "t");
  EXPECT_EQ(SanitizeLabelValue("!!!"), "");
  EXPECT_EQ(SanitizeLabelValue(""), "");
  // Cut at 63, then the separator the cut exposed is trimmed.
  const std::string long_name = std::string(62, 'a') + "-b";
  EXPECT_EQ(SanitizeLabelValue(long_name), std::string(62, 'a'));
  for (const std::string& s : {std::string("x y"), std::string(200, '#') + "z", long_name,
                               std::string("-a-"), std::string("a\nb")}) {
    EXPECT_TRUE(ValidLabelValue(SanitizeLabelValue(s))) << s;
  }
  EXPECT_FALSE(ValidLabelValue("-a"));
  EXPECT_FALSE(ValidLabelValue("a b"));
  EXPECT_FALSE(ValidLabelValue(std::string(64, 'a')));
  EXPECT_TRUE(ValidLabelValue(std::string(63, 'a')));
}

TEST(AgonesSdk, PortMustBeAWholePortNumber) {
  uint16_t port = 0;
  std::string error;
  EXPECT_TRUE(ParseAgonesSdkPort("9358", &port, &error));
  EXPECT_EQ(port, 9358);
  EXPECT_TRUE(ParseAgonesSdkPort("65535", &port, &error));
  for (const char* bad : {"", "0", "65536", "99999999999", "12ab", " 9358", "-1", "9358 "}) {
    EXPECT_FALSE(ParseAgonesSdkPort(bad, &port, &error)) << bad;
    EXPECT_NE(error.find("AGONES_SDK_HTTP_PORT"), std::string::npos);
  }
}

TEST(AgonesSdk, ApiAndCounterNames) {
  AgonesApi api = AgonesApi::kV1Alpha1;
  EXPECT_TRUE(ParseAgonesApi("v1beta1", &api));
  EXPECT_EQ(api, AgonesApi::kV1Beta1);
  EXPECT_TRUE(ParseAgonesApi("v1alpha1", &api));
  EXPECT_EQ(api, AgonesApi::kV1Alpha1);
  EXPECT_FALSE(ParseAgonesApi("v1", &api));
  EXPECT_TRUE(ValidAgonesCounterName("players"));
  EXPECT_FALSE(ValidAgonesCounterName(""));
  EXPECT_FALSE(ValidAgonesCounterName("a/b"));
  EXPECT_FALSE(ValidAgonesCounterName("a?b"));
  EXPECT_FALSE(ValidAgonesCounterName(std::string(64, 'a')));
}

TEST(AgonesSdk, GameServerParsingIsDefensive) {
  GameServerInfo info;
  std::string error;
  ASSERT_TRUE(ParseGameServer(
      R"({"object_meta":{"name":"howl-x7"},"status":{"state":"Ready","address":"10.0.0.1"}})",
      &info, &error));
  EXPECT_EQ(info.name, "howl-x7");
  EXPECT_EQ(info.state, "Ready");
  EXPECT_EQ(info.address, "10.0.0.1");
  ASSERT_TRUE(ParseGameServer(R"({"object_meta":[],"status":{"state":7}})", &info, &error));
  EXPECT_EQ(info.name, "");
  EXPECT_EQ(info.state, "");
  ASSERT_TRUE(ParseGameServer("{}", &info, &error));
  for (const char* bad : {"", "[]", "null", "{", "\"Ready\"", "{\"a\":1}}"}) {
    EXPECT_FALSE(ParseGameServer(bad, &info, &error)) << bad;
  }
}

// An in-process stand-in for the sidecar: records each request, answers 200 with `reply`.
class FakeSidecar {
 public:
  struct Request {
    std::string method, path, body;
  };

  FakeSidecar() {
    auto record = [this](const httplib::Request& req, httplib::Response& res) {
      std::lock_guard<std::mutex> lock(mutex_);
      requests_.push_back({req.method, req.path, req.body});
      if (req.path == "/gameserver") {
        res.set_content(R"({"object_meta":{"name":"gs-1"},"status":{"state":"Ready"}})",
                        "application/json");
      } else if (req.path.find("/counters/missing") != std::string::npos) {
        res.status = 404;
        res.set_content(R"({"code":5,"message":"counter not found: missing"})", "application/json");
      } else {
        res.set_content("{}", "application/json");
      }
    };
    server_.Post(".*", record);
    server_.Put(".*", record);
    server_.Patch(".*", record);
    server_.Get(".*", record);
  }
  ~FakeSidecar() {
    Stop();
    if (reserve_ >= 0) close(reserve_);
  }

  // A port of its own, bound but not listening until Listen(): connecting is refused meanwhile,
  // as it is while a real sidecar starts.
  int Reserve() {
    reserve_ = socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    socklen_t len = sizeof(addr);
    if (reserve_ < 0 || bind(reserve_, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) != 0 ||
        getsockname(reserve_, reinterpret_cast<sockaddr*>(&addr), &len) != 0) {
      return -1;
    }
    port_ = ntohs(addr.sin_port);
    return port_;
  }
  void Listen() {
    close(reserve_);
    reserve_ = -1;
    thread_ = std::thread([this] { server_.listen("127.0.0.1", port_); });
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
    while (!server_.is_running() && std::chrono::steady_clock::now() < deadline)
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  void Stop() {
    if (!thread_.joinable()) return;
    server_.stop();
    thread_.join();
  }
  std::vector<Request> Requests() {
    std::lock_guard<std::mutex> lock(mutex_);
    return requests_;
  }

 private:
  httplib::Server server_;
  int reserve_ = -1;
  int port_ = 0;
  std::thread thread_;
  std::mutex mutex_;
  std::vector<Request> requests_;
};

AgonesSdkOptions LocalOptions(int port, AgonesApi api = AgonesApi::kV1Beta1) {
  AgonesSdkOptions o;
  o.host = "127.0.0.1";
  o.port = static_cast<uint16_t>(port);
  o.api = api;
  return o;
}

TEST(AgonesSdk, SendsTheDocumentedRequests) {
  FakeSidecar sidecar;
  const int port = sidecar.Reserve();
  ASSERT_GT(port, 0);
  sidecar.Listen();
  AgonesSdk beta(LocalOptions(port));
  AgonesSdk alpha(LocalOptions(port, AgonesApi::kV1Alpha1));
  EXPECT_TRUE(beta.Ready().ok);
  EXPECT_TRUE(beta.Health().ok);
  EXPECT_TRUE(beta.SetLabel("howl-level", "arena").ok);
  EXPECT_TRUE(beta.SetCounter("players", 3).ok);
  EXPECT_TRUE(alpha.SetCounter("players", 0).ok);
  GameServerInfo info;
  EXPECT_TRUE(beta.GetGameServer(&info).ok);
  EXPECT_EQ(info.state, "Ready");
  EXPECT_EQ(info.name, "gs-1");
  EXPECT_TRUE(beta.Shutdown().ok);
  const AgonesCallResult missing = beta.SetCounter("missing", 1);
  EXPECT_FALSE(missing.ok);
  EXPECT_FALSE(missing.unreachable);
  EXPECT_EQ(missing.status, 404);
  EXPECT_NE(missing.error.find("counter not found: missing"), std::string::npos) << missing.error;

  const std::vector<FakeSidecar::Request> r = sidecar.Requests();
  ASSERT_EQ(r.size(), 8u);
  auto expect = [&](size_t i, const char* method, const char* path, const char* body) {
    EXPECT_EQ(r[i].method, method) << i;
    EXPECT_EQ(r[i].path, path) << i;
    EXPECT_EQ(r[i].body, body) << i;
  };
  expect(0, "POST", "/ready", "{}");
  expect(1, "POST", "/health", "{}");
  expect(2, "PUT", "/metadata/label", R"({"key":"howl-level","value":"arena"})");
  expect(3, "PATCH", "/v1beta1/counters/players", R"({"count":"3"})");
  expect(4, "PATCH", "/v1alpha1/counters/players", R"({"count":"0"})");
  expect(5, "GET", "/gameserver", "");
  expect(6, "POST", "/shutdown", "{}");
}

TEST(AgonesSdk, NoSidecarIsUnreachable) {
  FakeSidecar sidecar;
  const int port = sidecar.Reserve();
  AgonesSdk sdk(LocalOptions(port));
  const AgonesCallResult r = sdk.Ready();
  EXPECT_FALSE(r.ok);
  EXPECT_TRUE(r.unreachable);
  EXPECT_NE(r.error.find("cannot connect"), std::string::npos) << r.error;
}

TEST(AgonesWorker, RetriesReadyUntilTheSidecarListensThenSendsInOrder) {
  FakeSidecar sidecar;
  const int port = sidecar.Reserve();
  ASSERT_GT(port, 0);
  AgonesWorkerOptions options;
  options.ready_first_retry_s = 0.01;
  options.ready_max_retry_s = 0.05;
  options.log_to_stdout = false;
  AgonesWorker worker(std::make_unique<AgonesSdk>(LocalOptions(port)), options);
  worker.Post(AgonesRequest::Of(AgonesRequest::Kind::kReady));
  worker.Post(AgonesRequest::Of(AgonesRequest::Kind::kHealth));
  worker.Post(AgonesRequest::Of(AgonesRequest::Kind::kHealth));  // joins the one waiting
  worker.Post(AgonesRequest::Counter("players", 1));
  worker.Post(AgonesRequest::Counter("players", 2));  // replaces the waiting count
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  EXPECT_FALSE(worker.ReadyFailed());
  sidecar.Listen();
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (sidecar.Requests().size() < 3 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  worker.Post(AgonesRequest::Of(AgonesRequest::Kind::kShutdown));
  worker.Drain(5.0);
  EXPECT_FALSE(worker.ReadyFailed());
  const std::vector<FakeSidecar::Request> r = sidecar.Requests();
  ASSERT_EQ(r.size(), 4u);
  EXPECT_EQ(r[0].path, "/ready");
  EXPECT_EQ(r[1].path, "/health");
  EXPECT_EQ(r[2].path, "/v1beta1/counters/players");
  EXPECT_EQ(r[2].body, R"({"count":"2"})");
  EXPECT_EQ(r[3].path, "/shutdown");
}

TEST(AgonesWorker, ReadyGivesUpAfterItsBudget) {
  FakeSidecar sidecar;
  const int port = sidecar.Reserve();
  AgonesWorkerOptions options;
  options.ready_first_retry_s = 0.01;
  options.ready_max_retry_s = 0.02;
  options.ready_give_up_s = 0.2;
  options.log_to_stdout = false;
  AgonesWorker worker(std::make_unique<AgonesSdk>(LocalOptions(port)), options);
  worker.Post(AgonesRequest::Of(AgonesRequest::Kind::kReady));
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (!worker.ReadyFailed() && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  EXPECT_TRUE(worker.ReadyFailed());
}

TEST(AgonesWorker, DrainIsBoundedWhenTheSidecarNeverAnswers) {
  FakeSidecar sidecar;
  const int port = sidecar.Reserve();
  AgonesWorkerOptions options;
  options.ready_first_retry_s = 0.5;
  options.log_to_stdout = false;
  AgonesWorker worker(std::make_unique<AgonesSdk>(LocalOptions(port)), options);
  worker.Post(AgonesRequest::Of(AgonesRequest::Kind::kReady));
  for (int i = 0; i < 100; ++i)
    worker.Post(AgonesRequest::Label("k", std::to_string(i)));
  const auto start = std::chrono::steady_clock::now();
  worker.Drain(0.3);
  const double took =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_LT(took, 3.0);
  worker.Post(
      AgonesRequest::Of(AgonesRequest::Kind::kHealth));  // ignored after the drain, no crash
}

}  // namespace
}  // namespace howl
