// howl-fuzz-seeds: writes the seed corpora of the fuzz harnesses into OUT_DIR/<harness>/.
//   fuzz_protocol:    one valid encoding of every message type, plus edge cases (empty and
//                     full-length strings and arrays, NaN floats the decoder must carry).
//   fuzz_query:       each A2S request (with and without a challenge) and each reply, and a
//                     discovery ping and answer.
//   fuzz_level:       a minimal level and the arena, each as a self-contained .glb and .gltf
//                     (buffers embedded, so the fuzzer mutates them too).
//   fuzz_rig_profile: the committed rig profiles, minified, and a minimal one.
//   fuzz_skinned_model: a minimal skinned model (two joints, one triangle) as a self-contained
//                     .glb and .gltf, and the same with TEXCOORD_0, COLOR_0 and a 2x2 PNG base
//                     colour texture (in a buffer view of the .glb and .gltf, and as a data URI),
//                     the same PNG with an empty first IDAT chunk (a stb_image fuzz finding),
//                     and a JPEG texture.
//   fuzz_wav:         a short mono 16-bit PCM WAV, plain and as WAVE_FORMAT_EXTENSIBLE with an
//                     extra chunk before the data.
//   fuzz_config:      a config as the game saves it, and one with values out of range and of the
//                     wrong type.
// Usage: howl-fuzz-seeds OUT_DIR   (the committed corpus is tests/fuzz/corpus)
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#define STB_IMAGE_WRITE_STATIC
#define STB_IMAGE_WRITE_IMPLEMENTATION
#include <stb_image_write.h>

#include "common/demo/demo_file.hpp"
#include "common/net/a2s.hpp"
#include "common/net/discovery.hpp"
#include "common/net/protocol.hpp"
#include "common/net/snapshot_codec.hpp"
#include "tests/fuzz/fuzz_frames.hpp"
#include "tests/support/png_chunks.hpp"

namespace {

using json = nlohmann::json;
namespace fs = std::filesystem;

bool WriteBytes(const fs::path& path, const void* data, size_t size) {
  std::ofstream file(path, std::ios::binary | std::ios::trunc);
  file.write(static_cast<const char*>(data), static_cast<std::streamsize>(size));
  if (!file) {
    std::fprintf(stderr, "howl-fuzz-seeds: cannot write %s\n", path.c_str());
    return false;
  }
  return true;
}

bool WriteText(const fs::path& path, const std::string& text) {
  return WriteBytes(path, text.data(), text.size());
}

bool ReadFile(const fs::path& path, std::string* out) {
  std::ifstream file(path, std::ios::binary);
  if (!file) {
    std::fprintf(stderr, "howl-fuzz-seeds: cannot read %s\n", path.c_str());
    return false;
  }
  std::stringstream text;
  text << file.rdbuf();
  *out = text.str();
  return true;
}

// ---------------------------------------------------------------------------------------------
// Protocol

howl::InputCmd SampleInput(uint32_t sequence, bool fire) {
  howl::InputCmd cmd;
  cmd.sequence = sequence;
  cmd.forward = 127;
  cmd.right = -64;
  cmd.yaw = static_cast<uint16_t>(12345 + 300 * sequence);
  cmd.aim[0] = howl::QuantizeCoord(3.5f);
  cmd.aim[1] = howl::QuantizeCoord(1.25f);
  cmd.aim[2] = howl::QuantizeCoord(-7.0f + 0.1f * static_cast<float>(sequence));
  cmd.buttons = fire ? howl::kButtonFire : 0;
  cmd.view_time = (sequence + 600) * howl::kViewTimeScale + 17;
  return cmd;
}

howl::InputPacket MakeInputPacket(const std::vector<howl::InputCmd>& inputs) {
  howl::InputPacket packet;
  packet.ack_tick = 1234;
  howl::EncodeInputs(inputs, &packet.payload);
  return packet;
}

// The frame a snapshot after howl::fuzz::BaselineFrame() might carry: everyone moved, one player
// left, one joined, a target was hit.
howl::SnapshotFrame NextFrame(uint32_t tick) {
  howl::SnapshotFrame f = howl::fuzz::BaselineFrame();
  f.tick = tick;
  f.last_input += 6;
  f.active_targets = 0x4;
  for (howl::EntityState& e : f.entities) {
    e.pos[0] = static_cast<int16_t>(e.pos[0] + 21);
    e.aim[1] = 40;
  }
  f.entities.erase(f.entities.begin());
  howl::EntityState late;
  late.id = 9;
  late.pos[1] = 100;
  f.entities.push_back(late);
  f.entities.back().score = 3;
  f.targets[2].pos[2] = 77;
  return f;
}

howl::Snapshot MakeSnapshot(const howl::SnapshotFrame& frame, const howl::SnapshotFrame* baseline) {
  howl::Snapshot snap;
  snap.server_tick = frame.tick;
  snap.baseline_tick = baseline != nullptr ? baseline->tick : 0;
  howl::EncodeSnapshotFrame(frame, baseline, howl::fuzz::kOwnId, howl::fuzz::kTickRate,
                            &snap.payload);
  // Two earlier snapshot ticks of the same players, the first moved back a little.
  std::vector<howl::SnapshotFrame> older(2);
  for (size_t k = 0; k < older.size() && frame.tick > 2 * (k + 1); ++k) {
    older[k].tick = frame.tick - 2 * static_cast<uint32_t>(k + 1);
    older[k].entities = frame.entities;
    for (howl::EntityState& e : older[k].entities)
      e.pos[0] = static_cast<int16_t>(e.pos[0] - 9 * static_cast<int>(k + 1));
  }
  if (frame.tick > 4) {
    howl::EncodeSnapshotHistory(frame, older, howl::fuzz::kTickRate, &snap.history);
  }
  return snap;
}

template <class M>
bool WriteMessage(const fs::path& dir, const std::string& name, const M& message) {
  const std::vector<uint8_t> bytes = howl::Encode(message);
  howl::Message decoded;
  const char* error = nullptr;
  // A seed that does not decode would only teach the fuzzer the refusal path.
  if (!howl::Decode(bytes, &decoded, &error)) {
    std::fprintf(stderr, "howl-fuzz-seeds: seed %s does not decode: %s\n", name.c_str(), error);
    return false;
  }
  return WriteBytes(dir / name, bytes.data(), bytes.size());
}

bool WriteProtocolSeeds(const fs::path& dir) {
  bool ok = true;
  howl::Hello hello;
  hello.name = "wolf-1";
  ok &= WriteMessage(dir, "hello", hello);
  hello.name.clear();
  ok &= WriteMessage(dir, "hello_empty_name", hello);
  hello.name = std::string(howl::kMaxNameBytes, 'n');
  ok &= WriteMessage(dir, "hello_max_name", hello);

  howl::Welcome welcome;
  welcome.player_id = 3;
  welcome.server_tick = 9000;
  welcome.server_name = "howl";
  welcome.level = "arena.gltf";
  welcome.roster = {{0, "bot-0", 4}, {3, "wolf-1", 0}};
  ok &= WriteMessage(dir, "welcome", welcome);

  ok &= WriteMessage(dir, "input_one", MakeInputPacket({SampleInput(41, false)}));
  std::vector<howl::InputCmd> inputs;
  for (uint32_t i = 0; i < howl::kMaxInputsPerPacket; ++i)
    inputs.push_back(SampleInput(100 + i, i % 2 == 0));
  ok &= WriteMessage(dir, "input_full", MakeInputPacket(inputs));
  inputs.assign(3, SampleInput(7, true));
  for (uint32_t i = 0; i < inputs.size(); ++i) {
    inputs[i].sequence = 7 + i;
    inputs[i].view_time = (600 + i) * howl::kViewTimeScale;  // the predicted step: no bits
  }
  ok &= WriteMessage(dir, "input_unchanged", MakeInputPacket(inputs));

  const howl::SnapshotFrame baseline = howl::fuzz::BaselineFrame();
  ok &= WriteMessage(dir, "snapshot_full", MakeSnapshot(baseline, nullptr));
  const howl::SnapshotFrame next = NextFrame(howl::fuzz::kBaselineTick + 2);
  ok &= WriteMessage(dir, "snapshot_delta", MakeSnapshot(next, &baseline));
  ok &= WriteMessage(dir, "snapshot_full_next", MakeSnapshot(next, nullptr));
  howl::SnapshotFrame intermission = baseline;
  intermission.tick = howl::fuzz::kBaselineTick + 1;
  intermission.phase = howl::RoundPhase::kIntermission;
  intermission.phase_ms_left = 2500;
  ok &= WriteMessage(dir, "snapshot_intermission_delta", MakeSnapshot(intermission, &baseline));
  ok &= WriteMessage(dir, "snapshot_empty", MakeSnapshot(howl::SnapshotFrame{}, nullptr));

  howl::PlayerJoined joined;
  joined.id = 5;
  joined.name = "bot-5";
  ok &= WriteMessage(dir, "player_joined", joined);

  howl::PlayerLeft left;
  left.id = 5;
  left.reason = static_cast<uint32_t>(howl::DisconnectReason::kMalformedPacket);
  ok &= WriteMessage(dir, "player_left", left);

  howl::ShotEvent shot;
  shot.shooter = 1;
  shot.server_tick = 777;
  shot.input_sequence = 700;
  shot.origin = {0.0f, 1.2f, 0.0f};
  shot.end = {0.0f, 1.2f, 30.0f};
  shot.hit = howl::HitKind::kTarget;
  shot.hit_index = 4;
  ok &= WriteMessage(dir, "shot", shot);

  howl::ScoreEvent score;
  score.player = 1;
  score.target = 4;
  score.score = 12;
  score.round_score = 3;
  ok &= WriteMessage(dir, "score", score);

  howl::RoundEvent round;
  round.round = 3;
  round.phase = howl::RoundPhase::kIntermission;
  round.phase_ms = 5000;
  round.scores = {{0, "bot-0", 6}, {1, "bot-1", 4}};
  ok &= WriteMessage(dir, "round_ended", round);
  round.round = 4;
  round.phase = howl::RoundPhase::kPlaying;
  round.scores.clear();
  ok &= WriteMessage(dir, "round_started", round);

  howl::PingTable pings;
  pings.players = {{0, 35}, {1, 152}};
  ok &= WriteMessage(dir, "pings", pings);
  return ok;
}

// ---------------------------------------------------------------------------------------------
// Levels

std::string Base64(const std::string& bytes) {
  static const char kAlphabet[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const uint32_t v = (uint32_t{static_cast<uint8_t>(bytes[i])} << 16) |
                       (uint32_t{static_cast<uint8_t>(bytes[i + 1])} << 8) |
                       uint32_t{static_cast<uint8_t>(bytes[i + 2])};
    for (int s = 18; s >= 0; s -= 6)
      out.push_back(kAlphabet[(v >> s) & 63]);
  }
  const size_t rest = bytes.size() - i;
  if (rest > 0) {
    uint32_t v = uint32_t{static_cast<uint8_t>(bytes[i])} << 16;
    if (rest == 2) v |= uint32_t{static_cast<uint8_t>(bytes[i + 1])} << 8;
    out.push_back(kAlphabet[(v >> 18) & 63]);
    out.push_back(kAlphabet[(v >> 12) & 63]);
    out.push_back(rest == 2 ? kAlphabet[(v >> 6) & 63] : '=');
    out.push_back('=');
  }
  return out;
}

void AppendU32(std::string* out, uint32_t v) {
  for (int i = 0; i < 4; ++i)
    out->push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
}

// GLB container: 12-byte header, a JSON chunk and a BIN chunk, each padded to 4 bytes.
std::string MakeGlb(json gltf, std::string bin) {
  gltf["buffers"][0].erase("uri");
  std::string text = gltf.dump();
  while (text.size() % 4 != 0)
    text.push_back(' ');
  while (bin.size() % 4 != 0)
    bin.push_back('\0');
  std::string out = "glTF";
  AppendU32(&out, 2);
  AppendU32(&out, static_cast<uint32_t>(12 + 8 + text.size() + 8 + bin.size()));
  AppendU32(&out, static_cast<uint32_t>(text.size()));
  AppendU32(&out, 0x4E4F534A);  // "JSON"
  out += text;
  AppendU32(&out, static_cast<uint32_t>(bin.size()));
  AppendU32(&out, 0x004E4942);  // "BIN\0"
  out += bin;
  return out;
}

std::string MakeEmbeddedGltf(json gltf, const std::string& bin) {
  gltf["buffers"][0]["uri"] = "data:application/octet-stream;base64," + Base64(bin);
  return gltf.dump();
}

// A 4 m square floor (two triangles), one spawn and two targets, one of them on a rail.
void MinimalLevel(json* gltf, std::string* bin) {
  const float positions[4][3] = {{-2, 0, -2}, {2, 0, -2}, {2, 0, 2}, {-2, 0, 2}};
  const float normals[4][3] = {{0, 1, 0}, {0, 1, 0}, {0, 1, 0}, {0, 1, 0}};
  const uint16_t indices[6] = {0, 2, 1, 0, 3, 2};
  bin->assign(reinterpret_cast<const char*>(positions), sizeof positions);
  bin->append(reinterpret_cast<const char*>(normals), sizeof normals);
  bin->append(reinterpret_cast<const char*>(indices), sizeof indices);
  *gltf = {
      {"asset", {{"version", "2.0"}}},
      {"scene", 0},
      {"scenes", {{{"nodes", {0, 1, 2, 3}}}}},
      {"nodes",
       {{{"name", "ground"}, {"mesh", 0}},
        {{"name", "spawn.00"}, {"translation", {0.0, 0.0, 1.0}}},
        {{"name", "target.00"}, {"translation", {0.0, 1.5, -1.5}}, {"extras", {{"radius", 0.4}}}},
        {{"name", "target.01"},
         {"translation", {1.0, 1.5, -1.5}},
         {"extras", {{"rail_end", {1.0, 1.5, 1.5}}, {"rail_period_s", 4.0}}}}}},
      {"meshes",
       {{{"name", "ground"},
         {"primitives",
          {{{"attributes", {{"POSITION", 0}, {"NORMAL", 1}}},
            {"indices", 2},
            {"material", 0},
            {"mode", 4}}}}}}},
      {"materials", {{{"pbrMetallicRoughness", {{"baseColorFactor", {0.5, 0.5, 0.5, 1.0}}}}}}},
      {"accessors",
       {{{"bufferView", 0},
         {"componentType", 5126},
         {"count", 4},
         {"type", "VEC3"},
         {"min", {-2.0, 0.0, -2.0}},
         {"max", {2.0, 0.0, 2.0}}},
        {{"bufferView", 1}, {"componentType", 5126}, {"count", 4}, {"type", "VEC3"}},
        {{"bufferView", 2}, {"componentType", 5123}, {"count", 6}, {"type", "SCALAR"}}}},
      {"bufferViews",
       {{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", 48}},
        {{"buffer", 0}, {"byteOffset", 48}, {"byteLength", 48}},
        {{"buffer", 0}, {"byteOffset", 96}, {"byteLength", 12}}}},
      {"buffers", {{{"byteLength", bin->size()}}}},
  };
}

bool WriteLevelSeeds(const fs::path& dir, const fs::path& source_dir) {
  json minimal;
  std::string minimal_bin;
  MinimalLevel(&minimal, &minimal_bin);
  bool ok = WriteText(dir / "minimal.glb", MakeGlb(minimal, minimal_bin));
  ok &= WriteText(dir / "minimal.gltf", MakeEmbeddedGltf(minimal, minimal_bin));

  std::string arena_text, arena_bin;
  const fs::path levels = source_dir / "assets/levels";
  if (!ReadFile(levels / "arena.gltf", &arena_text) || !ReadFile(levels / "arena.bin", &arena_bin))
    return false;
  const json arena = json::parse(arena_text, nullptr, false);
  if (arena.is_discarded() || !arena.contains("buffers") || arena["buffers"].size() != 1) {
    std::fprintf(stderr, "howl-fuzz-seeds: arena.gltf is not a one-buffer glTF\n");
    return false;
  }
  ok &= WriteText(dir / "arena.glb", MakeGlb(arena, arena_bin));
  ok &= WriteText(dir / "arena.gltf", MakeEmbeddedGltf(arena, arena_bin));
  return ok;
}

// ---------------------------------------------------------------------------------------------
// Skinned models

// Two joints (root, and a tip 1 m up +Y), one triangle: two vertices on the root, one on the
// tip; normals, UNSIGNED_BYTE joints, float weights, inverse bind matrices and indices.
void MinimalSkinnedModel(json* gltf, std::string* bin) {
  const float positions[3][3] = {{-0.1f, 0, 0}, {0.1f, 0, 0}, {0, 1, 0}};
  const float normals[3][3] = {{0, 0, 1}, {0, 0, 1}, {0, 0, 1}};
  const uint8_t joints[3][4] = {{0, 0, 0, 0}, {0, 0, 0, 0}, {1, 0, 0, 0}};
  const float weights[3][4] = {{1, 0, 0, 0}, {1, 0, 0, 0}, {1, 0, 0, 0}};
  // Column-major: identity for the root, a translation by -1 in y for the tip.
  const float inverse_bind[2][16] = {{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1},
                                     {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, -1, 0, 1}};
  const uint16_t indices[3] = {0, 1, 2};
  bin->assign(reinterpret_cast<const char*>(positions), sizeof positions);        // 0, 36 bytes
  bin->append(reinterpret_cast<const char*>(normals), sizeof normals);            // 36, 36
  bin->append(reinterpret_cast<const char*>(joints), sizeof joints);              // 72, 12
  bin->append(reinterpret_cast<const char*>(weights), sizeof weights);            // 84, 48
  bin->append(reinterpret_cast<const char*>(inverse_bind), sizeof inverse_bind);  // 132, 128
  bin->append(reinterpret_cast<const char*>(indices), sizeof indices);            // 260, 6
  *gltf = {
      {"asset", {{"version", "2.0"}}},
      {"scene", 0},
      {"scenes", {{{"nodes", {0, 2}}}}},
      {"nodes",
       {{{"name", "root"}, {"children", {1}}},
        {{"name", "tip"}, {"translation", {0.0, 1.0, 0.0}}},
        {{"name", "body"}, {"mesh", 0}, {"skin", 0}}}},
      {"skins", {{{"joints", {0, 1}}, {"inverseBindMatrices", 4}}}},
      {"meshes",
       {{{"name", "body"},
         {"primitives",
          {{{"attributes", {{"POSITION", 0}, {"NORMAL", 1}, {"JOINTS_0", 2}, {"WEIGHTS_0", 3}}},
            {"indices", 5},
            {"material", 0},
            {"mode", 4}}}}}}},
      {"materials", {{{"pbrMetallicRoughness", {{"baseColorFactor", {0.6, 0.4, 0.2, 1.0}}}}}}},
      {"accessors",
       {{{"bufferView", 0},
         {"componentType", 5126},
         {"count", 3},
         {"type", "VEC3"},
         {"min", {-0.1, 0.0, 0.0}},
         {"max", {0.1, 1.0, 0.0}}},
        {{"bufferView", 1}, {"componentType", 5126}, {"count", 3}, {"type", "VEC3"}},
        {{"bufferView", 2}, {"componentType", 5121}, {"count", 3}, {"type", "VEC4"}},
        {{"bufferView", 3}, {"componentType", 5126}, {"count", 3}, {"type", "VEC4"}},
        {{"bufferView", 4}, {"componentType", 5126}, {"count", 2}, {"type", "MAT4"}},
        {{"bufferView", 5}, {"componentType", 5123}, {"count", 3}, {"type", "SCALAR"}}}},
      {"bufferViews",
       {{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", 36}},
        {{"buffer", 0}, {"byteOffset", 36}, {"byteLength", 36}},
        {{"buffer", 0}, {"byteOffset", 72}, {"byteLength", 12}},
        {{"buffer", 0}, {"byteOffset", 84}, {"byteLength", 48}},
        {{"buffer", 0}, {"byteOffset", 132}, {"byteLength", 128}},
        {{"buffer", 0}, {"byteOffset", 260}, {"byteLength", 6}}}},
      {"buffers", {{{"byteLength", bin->size()}}}},
  };
}

// A 2x2 RGB PNG: red, green / blue, white.
std::string TinyPng() {
  const uint8_t rgb[2 * 2 * 3] = {255, 0, 0, 0, 255, 0, 0, 0, 255, 255, 255, 255};
  std::string png;
  stbi_write_png_to_func(
      [](void* context, void* data, int size) {
        static_cast<std::string*>(context)->append(static_cast<const char*>(data),
                                                   static_cast<size_t>(size));
      },
      &png, 2, 2, 3, rgb, 2 * 3);
  return png;
}

// The same pixels as an 8x8 JPEG (each 2x2 colour spread over a 4x4 quadrant).
std::string TinyJpeg() {
  uint8_t rgb[8 * 8 * 3];
  const uint8_t quadrant[4][3] = {{255, 0, 0}, {0, 255, 0}, {0, 0, 255}, {255, 255, 255}};
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 8; ++x)
      for (int c = 0; c < 3; ++c)
        rgb[(y * 8 + x) * 3 + c] = quadrant[(y / 4) * 2 + x / 4][c];
  std::string jpeg;
  stbi_write_jpg_to_func(
      [](void* context, void* data, int size) {
        static_cast<std::string*>(context)->append(static_cast<const char*>(data),
                                                   static_cast<size_t>(size));
      },
      &jpeg, 8, 8, 3, rgb, 90);
  return jpeg;
}

// The minimal model with float TEXCOORD_0, normalized unsigned byte COLOR_0 and a base colour
// texture whose image (`image`, of MIME type `mime`) is in buffer view 8.
void TexturedSkinnedModel(json* gltf, std::string* bin, const std::string& image = TinyPng(),
                          const char* mime = "image/png") {
  MinimalSkinnedModel(gltf, bin);
  const float uvs[3][2] = {{0, 0}, {1, 0}, {0.5f, 1}};
  const uint8_t colors[3][4] = {{255, 255, 255, 255}, {255, 128, 64, 255}, {32, 64, 128, 255}};
  while (bin->size() % 4 != 0)
    bin->push_back('\0');
  const size_t uv_offset = bin->size();
  bin->append(reinterpret_cast<const char*>(uvs), sizeof uvs);
  const size_t color_offset = bin->size();
  bin->append(reinterpret_cast<const char*>(colors), sizeof colors);
  const size_t image_offset = bin->size();
  bin->append(image);
  json& views = (*gltf)["bufferViews"];
  views.push_back({{"buffer", 0}, {"byteOffset", uv_offset}, {"byteLength", sizeof uvs}});
  views.push_back({{"buffer", 0}, {"byteOffset", color_offset}, {"byteLength", sizeof colors}});
  views.push_back({{"buffer", 0}, {"byteOffset", image_offset}, {"byteLength", image.size()}});
  json& accessors = (*gltf)["accessors"];
  accessors.push_back({{"bufferView", 6}, {"componentType", 5126}, {"count", 3}, {"type", "VEC2"}});
  accessors.push_back({{"bufferView", 7},
                       {"componentType", 5121},
                       {"normalized", true},
                       {"count", 3},
                       {"type", "VEC4"}});
  json& attributes = (*gltf)["meshes"][0]["primitives"][0]["attributes"];
  attributes["TEXCOORD_0"] = 6;
  attributes["COLOR_0"] = 7;
  (*gltf)["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"] = {{"index", 0}};
  (*gltf)["textures"] = {{{"sampler", 0}, {"source", 0}}};
  (*gltf)["images"] = {{{"bufferView", 8}, {"mimeType", mime}}};
  (*gltf)["samplers"] = {{{"wrapS", 33071}, {"wrapT", 10497}}};
  (*gltf)["buffers"][0]["byteLength"] = bin->size();
}

bool WriteSkinnedModelSeeds(const fs::path& dir) {
  json minimal;
  std::string minimal_bin;
  MinimalSkinnedModel(&minimal, &minimal_bin);
  bool ok = WriteText(dir / "minimal.glb", MakeGlb(minimal, minimal_bin));
  ok &= WriteText(dir / "minimal.gltf", MakeEmbeddedGltf(minimal, minimal_bin));
  json textured;
  std::string textured_bin;
  TexturedSkinnedModel(&textured, &textured_bin);
  ok &= WriteText(dir / "textured.glb", MakeGlb(textured, textured_bin));
  ok &= WriteText(dir / "textured.gltf", MakeEmbeddedGltf(textured, textured_bin));
  json data_uri = textured;
  data_uri["images"][0] = {{"uri", "data:image/png;base64," + Base64(TinyPng())}};
  ok &= WriteText(dir / "textured-data-uri.gltf", MakeEmbeddedGltf(data_uri, textured_bin));
  json empty_idat;
  std::string empty_idat_bin;
  TexturedSkinnedModel(&empty_idat, &empty_idat_bin, howl::test::WithEmptyFirstIdat(TinyPng()));
  ok &= WriteText(dir / "textured-empty-idat.glb", MakeGlb(empty_idat, empty_idat_bin));
  json jpeg;
  std::string jpeg_bin;
  TexturedSkinnedModel(&jpeg, &jpeg_bin, TinyJpeg(), "image/jpeg");
  ok &= WriteText(dir / "textured-jpeg.glb", MakeGlb(jpeg, jpeg_bin));
  return ok;
}

// ---------------------------------------------------------------------------------------------
// Rig profiles

// fuzz_rig_profile resolves even-length inputs against the wolf and odd-length ones against the
// quadruped; a trailing space gives each seed the parity of its own skeleton.
std::string WithParity(std::string text, bool even) {
  if ((text.size() % 2 == 0) != even) text.push_back(' ');
  return text;
}

bool WriteRigProfileSeeds(const fs::path& dir, const fs::path& source_dir) {
  bool ok = true;
  for (const char* name : {"wolf", "quadruped"}) {
    std::string text;
    if (!ReadFile(source_dir / "assets/characters" / (std::string(name) + ".rig.json"), &text))
      return false;
    const json profile = json::parse(text, nullptr, false);
    if (profile.is_discarded()) {
      std::fprintf(stderr, "howl-fuzz-seeds: %s.rig.json is not JSON\n", name);
      return false;
    }
    ok &= WriteText(dir / (std::string(name) + ".rig.json"),
                    WithParity(profile.dump(), std::string(name) == "wolf"));
  }
  const json minimal = {{"model", "wolf.gltf"}, {"pelvis", "pelvis"}, {"legs", json::array()}};
  ok &= WriteText(dir / "minimal.rig.json", WithParity(minimal.dump(), true));
  return ok;
}

// ---------------------------------------------------------------------------------------------
// Server queries

bool WriteQuerySeeds(const fs::path& dir) {
  auto write = [&](const char* name, const std::vector<uint8_t>& bytes) {
    return WriteBytes(dir / name, bytes.data(), bytes.size());
  };
  howl::ServerInfo info;
  info.name = "howl";
  info.map = "arena";
  info.version = std::to_string(howl::kProtocolVersion);
  info.players = 2;
  info.max_players = 16;
  info.bots = 2;
  info.game_port = howl::kDefaultPort;
  info.player_list = {{0, "bot-0", 4, 30.5f, true}, {1, "bot-1", 2, 29.0f, true}};
  info.rules = {{"tick_rate", "60"}, {"snapshot_rate", "30"}, {"round", "2"}};
  bool ok =
      write("info_request", howl::BuildQueryRequest(howl::QueryKind::kInfo, howl::kNoChallenge));
  ok &=
      write("info_request_challenge", howl::BuildQueryRequest(howl::QueryKind::kInfo, 0x12345678));
  ok &= write("players_request",
              howl::BuildQueryRequest(howl::QueryKind::kPlayers, howl::kNoChallenge));
  ok &= write("rules_request", howl::BuildQueryRequest(howl::QueryKind::kRules, 0x12345678));
  ok &= write("challenge_reply", howl::BuildChallengeReply(0x12345678));
  ok &= write("info_reply", howl::BuildInfoReply(info));
  ok &= write("players_reply", howl::BuildPlayersReply(info));
  ok &= write("rules_reply", howl::BuildRulesReply(info));
  ok &= write("discovery_ping", howl::BuildDiscoveryPing(0x12345678));
  howl::DiscoveryAnswer answer = howl::AnswerFromInfo(info, 0x0123456789ABCDEFull, 2);
  answer.nonce = 0x12345678;
  ok &= write("discovery_answer", howl::BuildDiscoveryAnswer(answer));
  return ok;
}

}  // namespace

// Demos of real messages: a connect, the Welcome, a full and a delta snapshot, a score and a
// round, and a disconnect; the same cut short inside a packet; one with no records.
bool WriteDemoSeeds(const fs::path& dir) {
  howl::Demo demo;
  demo.header.protocol_version = howl::kProtocolVersion;
  demo.header.level = "arena.gltf";
  demo.header.tick_rate = howl::fuzz::kTickRate;
  demo.header.snapshot_rate = 30;
  demo.header.player_name = "wolf";
  demo.header.rigs = {"characters/wolf.rig.json"};
  const std::vector<uint8_t> empty = howl::SerializeDemo(demo);
  bool ok = WriteBytes(dir / "no_records", empty.data(), empty.size());
  auto add = [&](uint64_t time_us, howl::NetEvent::Kind kind, std::vector<uint8_t> bytes,
                 int channel) {
    howl::NetEvent e;
    e.kind = kind;
    e.channel = channel;
    e.bytes = std::move(bytes);
    demo.records.push_back({time_us, std::move(e)});
  };
  add(0, howl::NetEvent::Kind::kConnect, {}, 0);
  howl::Welcome welcome;
  welcome.player_id = howl::fuzz::kOwnId;
  welcome.level = "arena.gltf";
  welcome.roster = {{1, "bot-0", 2}};
  add(20000, howl::NetEvent::Kind::kReceive, howl::Encode(welcome), howl::kChannelReliable);
  const howl::SnapshotFrame baseline = howl::fuzz::BaselineFrame();
  add(40000, howl::NetEvent::Kind::kReceive, howl::Encode(MakeSnapshot(baseline, nullptr)),
      howl::kChannelUnreliable);
  add(73000, howl::NetEvent::Kind::kReceive,
      howl::Encode(MakeSnapshot(NextFrame(howl::fuzz::kBaselineTick + 2), &baseline)),
      howl::kChannelUnreliable);
  howl::ScoreEvent score;
  score.player = 1;
  score.target = 3;
  score.score = 3;
  add(80000, howl::NetEvent::Kind::kReceive, howl::Encode(score), howl::kChannelReliable);
  howl::RoundEvent round;
  round.round = 1;
  round.phase = howl::RoundPhase::kIntermission;
  round.scores = {{howl::fuzz::kOwnId, "wolf", 1}, {1, "bot-0", 3}};
  add(90000, howl::NetEvent::Kind::kReceive, howl::Encode(round), howl::kChannelReliable);
  add(95000, howl::NetEvent::Kind::kDisconnect, {}, 0);
  demo.records.back().event.data = 1;
  const std::vector<uint8_t> bytes = howl::SerializeDemo(demo);
  ok &= WriteBytes(dir / "match", bytes.data(), bytes.size());
  ok &= WriteBytes(dir / "match_cut_short", bytes.data(), bytes.size() * 2 / 3);
  return ok;
}

// ---------------------------------------------------------------------------------------------
// Sounds and config

void Put16(std::string* out, uint32_t v) {
  out->push_back(static_cast<char>(v & 0xff));
  out->push_back(static_cast<char>((v >> 8) & 0xff));
}
void Put32(std::string* out, uint32_t v) {
  Put16(out, v & 0xffff);
  Put16(out, v >> 16);
}

// RIFF WAVE, one channel, 16 bits, 22050 Hz, 64 samples of a ramp; `extensible` writes the fmt
// chunk as WAVE_FORMAT_EXTENSIBLE with the PCM subformat and puts a LIST chunk before the data.
std::string Wav(bool extensible) {
  std::string fmt;
  Put16(&fmt, extensible ? 0xfffe : 1);
  Put16(&fmt, 1);          // channels
  Put32(&fmt, 22050);      // sample rate
  Put32(&fmt, 22050 * 2);  // bytes per second
  Put16(&fmt, 2);          // block align
  Put16(&fmt, 16);         // bits per sample
  if (extensible) {
    Put16(&fmt, 22);   // extension size
    Put16(&fmt, 16);   // valid bits
    Put32(&fmt, 0x4);  // channel mask: front centre
    // KSDATAFORMAT_SUBTYPE_PCM
    const uint8_t guid[16] = {1, 0, 0, 0, 0, 0, 0x10, 0, 0x80, 0, 0, 0xaa, 0, 0x38, 0x9b, 0x71};
    fmt.append(reinterpret_cast<const char*>(guid), sizeof guid);
  }
  std::string data;
  for (int i = 0; i < 64; ++i)
    Put16(&data, static_cast<uint16_t>(static_cast<int16_t>(i * 512 - 16384)));
  std::string body = "WAVE";
  body += "fmt ";
  Put32(&body, static_cast<uint32_t>(fmt.size()));
  body += fmt;
  if (extensible) {
    body += "LIST";
    Put32(&body, 4);
    body += "INFO";
  }
  body += "data";
  Put32(&body, static_cast<uint32_t>(data.size()));
  body += data;
  std::string wav = "RIFF";
  Put32(&wav, static_cast<uint32_t>(body.size()));
  return wav + body;
}

bool WriteWavSeeds(const fs::path& dir) {
  return WriteText(dir / "ramp.wav", Wav(false)) && WriteText(dir / "extensible.wav", Wav(true));
}

bool WriteConfigSeeds(const fs::path& dir) {
  const json saved = {{"mouse_sensitivity", 1.0},
                      {"edge_pan_speed", 1.5},
                      {"fov_deg", 70.0},
                      {"invert_y", false},
                      {"fullscreen", false},
                      {"vsync", true},
                      {"volume", 0.8},
                      {"mute", false},
                      {"keys",
                       {{"forward", 87},
                        {"back", 83},
                        {"left", 65},
                        {"right", 68},
                        {"scoreboard", 258},
                        {"debug_view", 290},
                        {"net_graph", 291},
                        {"swap_shoulder", 81},
                        {"fidelity", 292}}}};
  const json odd = {{"mouse_sensitivity", 1e9},
                    {"fov_deg", -5},
                    {"volume", "loud"},
                    {"vsync", 1},
                    {"keys", {{"forward", 1.5}, {"back", 100000}, {"left", nullptr}}}};
  return WriteText(dir / "saved.json", saved.dump(2) + "\n") &&
         WriteText(dir / "odd.json", odd.dump());
}

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: howl-fuzz-seeds OUT_DIR\n");
    return 2;
  }
  const fs::path out = argv[1];
  const fs::path source_dir = HOWL_SOURCE_DIR;
  bool ok = true;
  for (const char* harness : {"fuzz_protocol", "fuzz_query", "fuzz_level", "fuzz_rig_profile",
                              "fuzz_skinned_model", "fuzz_demo", "fuzz_wav", "fuzz_config"})
    fs::create_directories(out / harness);
  ok &= WriteProtocolSeeds(out / "fuzz_protocol");
  ok &= WriteQuerySeeds(out / "fuzz_query");
  ok &= WriteLevelSeeds(out / "fuzz_level", source_dir);
  ok &= WriteRigProfileSeeds(out / "fuzz_rig_profile", source_dir);
  ok &= WriteSkinnedModelSeeds(out / "fuzz_skinned_model");
  ok &= WriteDemoSeeds(out / "fuzz_demo");
  ok &= WriteWavSeeds(out / "fuzz_wav");
  ok &= WriteConfigSeeds(out / "fuzz_config");
  return ok ? 0 : 1;
}
