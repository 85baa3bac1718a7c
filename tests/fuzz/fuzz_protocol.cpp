// libFuzzer harness for the wire protocol: howl::Decode on arbitrary packet bytes, as the server
// and every client run it on what arrives from the network, then the bit-packed payloads inside:
// DecodeInputs for input packets (the server's side) and DecodeSnapshotFrame for snapshots (the
// client's side, both as a full snapshot and as a delta against a baseline).
//
// Beyond "never crashes":
// - a decoded message re-encodes to exactly the bytes it came from: every envelope field is
//   fixed-size or length-prefixed and Decode rejects trailing bytes, so a difference means
//   encode and decode disagree about the layout;
// - decoded inputs and frames, encoded again, decode to the same values. The bit-packed codes
//   admit several encodings of one value, so equality is checked on values, not bytes.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <span>
#include <variant>
#include <vector>

#include "common/net/protocol.hpp"
#include "common/net/snapshot_codec.hpp"
#include "tests/fuzz/fuzz_frames.hpp"

namespace {

std::vector<uint8_t> EncodeAny(const howl::Message& message) {
  return std::visit([](const auto& m) { return howl::Encode(m); }, message);
}

[[noreturn]] void Fail(const char* what) {
  std::fprintf(stderr, "fuzz_protocol: %s\n", what);
  std::abort();
}

void CheckInputs(const howl::InputPacket& packet) {
  std::vector<howl::InputCmd> inputs;
  const char* error = nullptr;
  if (!howl::DecodeInputs(packet.payload, &inputs, &error)) {
    if (error == nullptr) Fail("DecodeInputs failed without an error");
    return;
  }
  if (inputs.empty() || inputs.size() > howl::kMaxInputsPerPacket) Fail("input count out of range");
  for (size_t i = 1; i < inputs.size(); ++i) {
    if (inputs[i].sequence != inputs[i - 1].sequence + 1) Fail("input sequences not consecutive");
  }
  std::vector<uint8_t> again;
  howl::EncodeInputs(inputs, &again);
  std::vector<howl::InputCmd> decoded;
  if (!howl::DecodeInputs(again, &decoded, &error)) Fail("re-encoded inputs do not decode");
  if (decoded != inputs) Fail("re-encoded inputs decode to other values");
}

// The history against the frame it came with: bounded, ticks descending below the frame's, and
// what decodes re-encodes to the same values.
void CheckHistory(const howl::Snapshot& snap, const howl::SnapshotFrame& frame) {
  std::vector<howl::SnapshotFrame> older;
  const char* error = nullptr;
  if (!howl::DecodeSnapshotHistory(snap.history, frame, howl::fuzz::kTickRate, &older, &error)) {
    if (error == nullptr) Fail("DecodeSnapshotHistory failed without an error");
    return;
  }
  if (older.size() > howl::kMaxHistoryFrames) Fail("history over its limit");
  uint32_t newer = frame.tick;
  for (const howl::SnapshotFrame& f : older) {
    if (f.tick >= newer) Fail("history ticks not descending below the snapshot's");
    if (f.entities.size() > howl::kMaxPlayers) Fail("history frame over its limits");
    newer = f.tick;
  }
  std::vector<uint8_t> again;
  howl::EncodeSnapshotHistory(frame, older, howl::fuzz::kTickRate, &again);
  std::vector<howl::SnapshotFrame> decoded;
  if (!howl::DecodeSnapshotHistory(again, frame, howl::fuzz::kTickRate, &decoded, &error))
    Fail("re-encoded history does not decode");
  if (decoded != older) Fail("re-encoded history decodes to other values");
}

void CheckFrame(const howl::Snapshot& snap, const howl::SnapshotFrame* baseline) {
  howl::SnapshotFrame frame;
  const char* error = nullptr;
  if (!howl::DecodeSnapshotFrame(snap.payload, snap.server_tick, baseline, howl::fuzz::kOwnId,
                                 howl::fuzz::kTickRate, &frame, &error)) {
    if (error == nullptr) Fail("DecodeSnapshotFrame failed without an error");
    return;
  }
  if (frame.entities.size() > howl::kMaxPlayers || frame.targets.size() > howl::kMaxTargets)
    Fail("decoded frame over its limits");
  for (size_t i = 1; i < frame.entities.size(); ++i) {
    if (frame.entities[i].id <= frame.entities[i - 1].id) Fail("entity ids not ascending");
  }
  std::vector<uint8_t> again;
  howl::EncodeSnapshotFrame(frame, baseline, howl::fuzz::kOwnId, howl::fuzz::kTickRate, &again);
  howl::SnapshotFrame decoded;
  if (!howl::DecodeSnapshotFrame(again, snap.server_tick, baseline, howl::fuzz::kOwnId,
                                 howl::fuzz::kTickRate, &decoded, &error)) {
    Fail("re-encoded snapshot does not decode");
  }
  if (!(decoded == frame)) Fail("re-encoded snapshot decodes to other values");
  CheckHistory(snap, frame);
}

void CheckSnapshot(const howl::Snapshot& snap) {
  CheckFrame(snap, nullptr);
  // As the client does: a delta is decoded only against the baseline it names, which is older.
  if (snap.baseline_tick != 0 && snap.server_tick > snap.baseline_tick) {
    static const howl::SnapshotFrame kBaseline = howl::fuzz::BaselineFrame();
    howl::SnapshotFrame baseline = kBaseline;
    baseline.tick = snap.baseline_tick;
    CheckFrame(snap, &baseline);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::span<const uint8_t> bytes(data, size);
  howl::Message message;
  const char* error = nullptr;
  if (!howl::Decode(bytes, &message, &error)) {
    // A refusal must say why: the server logs it as the drop reason's detail.
    if (error == nullptr || error[0] == '\0') Fail("Decode failed without an error");
    return 0;
  }
  const std::vector<uint8_t> encoded = EncodeAny(message);
  if (encoded.size() != size || std::memcmp(encoded.data(), data, size) != 0) {
    Fail("re-encoding a decoded message changed its bytes");
  }
  howl::Message again;
  if (!howl::Decode(encoded, &again, &error)) Fail("re-encoded message does not decode");
  if (again.index() != message.index()) Fail("message type changed in a round trip");
  if (const auto* input = std::get_if<howl::InputPacket>(&message)) CheckInputs(*input);
  if (const auto* snap = std::get_if<howl::Snapshot>(&message)) CheckSnapshot(*snap);
  return 0;
}
