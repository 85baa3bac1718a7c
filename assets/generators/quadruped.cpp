// Generates assets/characters/quadruped.gltf (+ .bin) and quadruped.rig.json: a small four-legged
// test rig with a tail, built the way many exporters leave a model: Z up, facing -Y, in
// centimetres, with its own bone names. Its profile maps it onto the same animation code as the
// wolf. Its coat has a base colour texture (a striped fur pattern made here, embedded in the .bin
// as a PNG) on TEXCOORD_0 and a darker back in COLOR_0, as textured models from elsewhere do.
// Usage: howl-gen-quadruped <output-dir>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#define STB_IMAGE_WRITE_STATIC
#define STB_IMAGE_WRITE_IMPLEMENTATION
#include <stb_image_write.h>

#include "common/anim/skinned_gltf_writer.hpp"

namespace {

using howl::gen::Joint;
using howl::gen::MeshBuilder;
using howl::gen::W;

// Character space (+Y up, +Z forward, metres) to this file's model space (+Z up, -Y forward,
// centimetres).
glm::vec3 M(float x, float y, float z) {
  return glm::vec3(x, -z, y) * 100.0f;
}

constexpr int kFurSize = 128;  // texture side, pixels

// A hash of a texel (integers only, so every machine makes the same pattern), in [0, 1).
float Hash(uint32_t x, uint32_t y) {
  uint32_t h = x * 374761393u + y * 668265263u;
  h = (h ^ (h >> 13)) * 1274126177u;
  return static_cast<float>((h ^ (h >> 16)) & 0xffffu) / 65536.0f;
}

// The coat texture, sRGB bytes, rows top to bottom: a tawny coat with dark, wavy stripes across
// the body (u runs from tail to nose, v from the back down) and fine fur grain; encoded as PNG.
std::vector<unsigned char> FurPng() {
  std::vector<unsigned char> rgb(kFurSize * kFurSize * 3);
  for (int y = 0; y < kFurSize; ++y) {
    for (int x = 0; x < kFurSize; ++x) {
      const float u = static_cast<float>(x) / kFurSize;
      const float v = static_cast<float>(y) / kFurSize;
      // Seven stripes along the body, waving with height; the wave and the hash give each its
      // ragged edge.
      const float wave = 0.035f * static_cast<float>(std::sin(v * 2.0 * 3.14159265358979 * 1.5));
      const float phase = (u + wave) * 7.0f;
      const float across = std::abs(phase - std::floor(phase) - 0.5f);  // 0 mid-stripe
      const float grain = Hash(static_cast<uint32_t>(x), static_cast<uint32_t>(y / 2));
      const bool stripe = across < 0.13f + 0.06f * grain;
      const float shade = 0.86f + 0.14f * grain;
      const float coat[3] = {205.0f, 152.0f, 96.0f};
      const float dark[3] = {62.0f, 40.0f, 26.0f};
      for (int c = 0; c < 3; ++c) {
        const float value = (stripe ? dark[c] : coat[c]) * shade;
        rgb[(y * kFurSize + x) * 3 + c] = static_cast<unsigned char>(value + 0.5f);
      }
    }
  }
  std::vector<unsigned char> png;
  stbi_write_png_to_func(
      [](void* context, void* data, int size) {
        auto* out = static_cast<std::vector<unsigned char>*>(context);
        const auto* bytes = static_cast<const unsigned char*>(data);
        out->insert(out->end(), bytes, bytes + size);
      },
      &png, kFurSize, kFurSize, 3, rgb.data(), kFurSize * 3);
  return png;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s <output-dir>\n", argv[0]);
    return 2;
  }
  const std::string dir = argv[1];
  std::vector<Joint> j;
  auto add = [&](const std::string& name, int parent, glm::vec3 p) {
    j.push_back({name, parent, p});
    return static_cast<int>(j.size()) - 1;
  };
  const int hips = add("Hips", -1, M(0, 0.55f, -0.22f));
  const int chest = add("Chest", hips, M(0, 0.57f, 0.22f));
  const int neck = add("NeckBase", chest, M(0, 0.66f, 0.32f));
  const int skull = add("Skull", neck, M(0, 0.76f, 0.40f));
  struct Leg {
    const char* name;
    float x, z;
    int parent;
    float knee_z;  // knee offset along +Z (forward)
  };
  const Leg legs[4] = {{"FrontLeft", 0.1f, 0.22f, chest, -0.08f},
                       {"FrontRight", -0.1f, 0.22f, chest, -0.08f},
                       {"HindLeft", 0.1f, -0.22f, hips, 0.09f},
                       {"HindRight", -0.1f, -0.22f, hips, 0.09f}};
  int upper[4], lower[4], foot[4], toe[4];
  for (int i = 0; i < 4; ++i) {
    const Leg& l = legs[i];
    const std::string n = l.name;
    upper[i] = add(n + "_Upper", l.parent, M(l.x, 0.52f, l.z));
    lower[i] = add(n + "_Lower", upper[i], M(l.x, 0.29f, l.z + l.knee_z));
    foot[i] = add(n + "_Foot", lower[i], M(l.x, 0.04f, l.z));
    toe[i] = add(n + "_Toe", foot[i], M(l.x, 0.015f, l.z + 0.07f));
  }
  int tail[5];
  for (int i = 0; i < 5; ++i) {
    const float t = static_cast<float>(i);
    tail[i] = add("Tail" + std::string(1, static_cast<char>('A' + i)), i == 0 ? hips : tail[i - 1],
                  M(0, 0.58f - 0.02f * t, -0.28f - 0.08f * t));
  }

  // The coat's colour comes from the texture; the paws keep a plain dark base colour.
  MeshBuilder m({{"coat", {1, 1, 1, 1}, 0}, {"dark", {0.12f, 0.09f, 0.07f, 1}}});
  // A side projection (model space: -Y forward, +Z up, centimetres) maps the stripes across the
  // flanks and over the back; the back is darker than the belly.
  m.SetSurface(
      [](glm::vec3 p, glm::vec3) { return glm::vec2((60.0f - p.y) / 120.0f, 1.0f - p.z / 90.0f); },
      [](glm::vec3 p) {
        const float back = std::fmin(std::fmax((p.z - 45.0f) / 30.0f, 0.0f), 1.0f);
        return glm::vec4(1.0f - 0.30f * back, 1.0f - 0.36f * back, 1.0f - 0.40f * back, 1.0f);
      });
  auto P = [&](int k) { return j[k].position; };
  auto half = [](int a, int b) { return W(a, 0.5f, b, 0.5f); };
  m.Prism(0, P(hips) - M(0, 0, 0.08f), P(chest) + M(0, 0, 0.06f), 14.0f, 15.0f, 8, W(hips),
          half(hips, chest), W(chest));
  m.Prism(0, P(chest), P(neck), 9.0f, 7.0f, 6, W(chest), half(chest, neck), half(neck, skull));
  m.Prism(0, P(skull) - M(0, 0, 0.05f), P(skull) + M(0, -0.02f, 0.14f), 8.0f, 4.0f, 6, W(skull),
          W(skull), W(skull));
  for (int i = 0; i < 4; ++i) {
    const int parent = legs[i].parent;
    m.Prism(0, P(upper[i]), P(lower[i]), 5.5f, 4.0f, 6, half(parent, upper[i]), W(upper[i]),
            half(upper[i], lower[i]));
    m.Prism(0, P(lower[i]), P(foot[i]), 4.0f, 3.0f, 6, half(upper[i], lower[i]), W(lower[i]),
            half(lower[i], foot[i]));
    m.Prism(1, P(foot[i]) - M(0, 0.02f, 0.02f), P(toe[i]), 3.5f, 3.0f, 6, half(lower[i], foot[i]),
            W(foot[i]), W(foot[i], 0.5f, toe[i], 0.5f));
  }
  for (int i = 0; i + 1 < 5; ++i) {
    const int parent = i == 0 ? hips : tail[i - 1];
    m.Prism(0, P(tail[i]), P(tail[i + 1]), 3.5f - 0.6f * static_cast<float>(i),
            2.9f - 0.6f * static_cast<float>(i), 6, half(parent, tail[i]), W(tail[i]),
            half(tail[i], tail[i + 1]));
  }

  std::string error;
  const std::vector<unsigned char> fur = FurPng();
  if (fur.empty()) {
    std::fprintf(stderr, "howl-gen-quadruped: PNG encoding of the fur texture failed\n");
    return 1;
  }
  if (!howl::gen::WriteSkinnedGltf(dir, "quadruped", j, m, &error, {fur})) {
    std::fprintf(stderr, "howl-gen-quadruped: %s\n", error.c_str());
    return 1;
  }
  using nlohmann::ordered_json;
  ordered_json rig;
  rig["model"] = "quadruped.gltf";
  rig["model_space"] = {{"up", {0, 0, 1}}, {"forward", {0, -1, 0}}, {"metres_per_unit", 0.01}};
  rig["pelvis"] = "Hips";
  ordered_json leg_list = ordered_json::array();
  for (int i = 0; i < 4; ++i) {
    const std::string n = legs[i].name;
    const bool front = i < 2;
    ordered_json leg;
    leg["name"] = n;
    leg["joints"] = {n + "_Upper", n + "_Lower", n + "_Foot"};
    // Diagonal pairs step together: front left with hind right.
    leg["phase_group"] = (i == 0 || i == 3) ? 0 : 1;
    // Front elbows point back, hind knees forward.
    leg["pole"] = {0.0, -0.2, front ? -0.6 : 0.6};
    leg["toe"] = n + "_Toe";
    leg["tolerance"] = 0.0002;
    leg["max_iterations"] = 20;
    leg_list.push_back(leg);
  }
  rig["legs"] = leg_list;
  rig["gait"] = {{"step_height", 0.07},     {"swing_time_slow", 0.26},
                 {"swing_time_fast", 0.14}, {"run_speed", 3.0},
                 {"idle_threshold", 0.07},  {"max_lift", 0.25},
                 {"max_drop", 0.25},        {"reach", 0.97}};
  rig["tail"] = {{"joints", {"TailA", "TailB", "TailC", "TailD", "TailE"}},
                 {"stiffness", 250.0},
                 {"damping", 12.0},
                 {"max_deflection", 0.05},
                 {"gravity", 0.4},
                 {"vertical_inertia", 0.3},
                 {"clearance", 0.02}};
  rig["look"] = {{"joints", {"NeckBase", "Skull"}},
                 {"weights", {0.5, 0.5}},
                 {"max_yaw_deg", 60.0},
                 {"max_pitch_deg", 30.0}};
  if (!howl::gen::WriteText(dir + "/quadruped.rig.json", rig.dump(2) + "\n", &error)) {
    std::fprintf(stderr, "howl-gen-quadruped: %s\n", error.c_str());
    return 1;
  }
  return 0;
}
