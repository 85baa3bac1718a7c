#include "server/agones/agones_sdk.hpp"

#include <httplib.h>

#include <cmath>
#include <nlohmann/json.hpp>

namespace howl {
namespace {

constexpr char kJson[] = "application/json";

void SetTimeout(double seconds, auto&& setter) {
  const double whole = std::floor(seconds);
  setter(static_cast<time_t>(whole), static_cast<time_t>((seconds - whole) * 1e6));
}

std::string StringAt(const nlohmann::json& object, const char* key) {
  const auto it = object.find(key);
  return it != object.end() && it->is_string() ? it->get<std::string>() : std::string();
}

}  // namespace

bool ParseAgonesApi(const std::string& text, AgonesApi* api) {
  if (text == "v1beta1") {
    *api = AgonesApi::kV1Beta1;
  } else if (text == "v1alpha1") {
    *api = AgonesApi::kV1Alpha1;
  } else {
    return false;
  }
  return true;
}

const char* AgonesApiPrefix(AgonesApi api) {
  return api == AgonesApi::kV1Alpha1 ? "/v1alpha1" : "/v1beta1";
}

bool ParseAgonesSdkPort(const std::string& text, uint16_t* port, std::string* error) {
  uint32_t value = 0;
  bool ok = !text.empty() && text.size() <= 5;
  for (char c : text) {
    if (c < '0' || c > '9') {
      ok = false;
      break;
    }
    value = value * 10 + static_cast<uint32_t>(c - '0');
  }
  if (!ok || value < 1 || value > 65535) {
    *error = "AGONES_SDK_HTTP_PORT must be a port number (1-65535), got \"" + text + "\"";
    return false;
  }
  *port = static_cast<uint16_t>(value);
  return true;
}

bool ValidAgonesCounterName(const std::string& name) {
  if (name.empty() || name.size() > 63) return false;
  for (char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '-' || c == '_' || c == '.';
    if (!ok) return false;
  }
  return true;
}

bool ParseGameServer(const std::string& body, GameServerInfo* info, std::string* error) {
  const nlohmann::json doc = nlohmann::json::parse(body, nullptr, /*allow_exceptions=*/false);
  if (!doc.is_object()) {
    *error = "GET /gameserver: the body is not a JSON object";
    return false;
  }
  *info = GameServerInfo{};
  if (const auto meta = doc.find("object_meta"); meta != doc.end() && meta->is_object()) {
    info->name = StringAt(*meta, "name");
  }
  if (const auto status = doc.find("status"); status != doc.end() && status->is_object()) {
    info->state = StringAt(*status, "state");
    info->address = StringAt(*status, "address");
  }
  return true;
}

AgonesSdk::AgonesSdk(const AgonesSdkOptions& options)
    : options_(options), client_(std::make_unique<httplib::Client>(options.host, options.port)) {
  SetTimeout(options.connect_timeout_s,
             [this](time_t s, time_t us) { client_->set_connection_timeout(s, us); });
  SetTimeout(options.io_timeout_s, [this](time_t s, time_t us) {
    client_->set_read_timeout(s, us);
    client_->set_write_timeout(s, us);
  });
}

AgonesSdk::~AgonesSdk() = default;

AgonesCallResult AgonesSdk::Send(const char* method, const std::string& path,
                                 const std::string& body) {
  const std::string m = method;
  httplib::Result res = m == "GET"     ? client_->Get(path)
                        : m == "PUT"   ? client_->Put(path, body, kJson)
                        : m == "PATCH" ? client_->Patch(path, body, kJson)
                                       : client_->Post(path, body, kJson);
  AgonesCallResult out;
  if (!res) {
    out.unreachable = res.error() == httplib::Error::Connection;
    out.error = m + " " + path + ": " +
                (out.unreachable ? std::string("cannot connect to the SDK sidecar at ") +
                                       options_.host + ":" + std::to_string(options_.port)
                                 : httplib::to_string(res.error()));
    return out;
  }
  out.status = res->status;
  out.body = res->body;
  out.ok = res->status >= 200 && res->status < 300;
  if (!out.ok) {
    // The sidecar's gateway answers errors as {"code":..,"message":..}; the message says why.
    const nlohmann::json doc = nlohmann::json::parse(res->body, nullptr, false);
    const std::string message = doc.is_object() ? StringAt(doc, "message") : std::string();
    out.error = m + " " + path + ": HTTP " + std::to_string(res->status) +
                (message.empty() ? std::string() : ": " + message);
  }
  return out;
}

AgonesCallResult AgonesSdk::Ready() {
  return Send("POST", "/ready", "{}");
}

AgonesCallResult AgonesSdk::Health() {
  return Send("POST", "/health", "{}");
}

AgonesCallResult AgonesSdk::Shutdown() {
  return Send("POST", "/shutdown", "{}");
}

AgonesCallResult AgonesSdk::SetLabel(const std::string& key, const std::string& value) {
  return Send("PUT", "/metadata/label", nlohmann::json{{"key", key}, {"value", value}}.dump());
}

AgonesCallResult AgonesSdk::SetCounter(const std::string& name, int64_t count) {
  // int64 fields travel as decimal strings in the proto3 JSON mapping the gateway uses.
  const std::string body = nlohmann::json{{"count", std::to_string(count)}}.dump();
  return Send("PATCH", std::string(AgonesApiPrefix(options_.api)) + "/counters/" + name, body);
}

AgonesCallResult AgonesSdk::GetGameServer(GameServerInfo* info) {
  AgonesCallResult result = Send("GET", "/gameserver", "");
  if (result.ok && !ParseGameServer(result.body, info, &result.error)) result.ok = false;
  return result;
}

}  // namespace howl
