// Generates assets/characters/badger.gltf (+ .bin): a short-legged, long-bodied four-legged rig
// (a badger's build) with a stub tail and a head that looks around. Its model space is +Y up,
// facing +X, in millimetres, with lower-case, side-prefixed bone names. The rig profile
// (badger.rig.json) is written by hand from `howl-rig skeleton`. Usage: howl-gen-badger <dir>
#include <cstdio>
#include <string>
#include <vector>

#include "common/anim/skinned_gltf_writer.hpp"

namespace {

using howl::gen::Joint;
using howl::gen::MeshBuilder;
using howl::gen::W;

constexpr float kUnitsPerMetre = 1000.0f;

// Character space (+Y up, +Z forward, +X = cross(up, forward), metres) to this file's model
// space (+Y up, +X forward, millimetres): character +X is model -Z.
glm::vec3 M(float x, float y, float z) {
  return glm::vec3(z, y, -x) * kUnitsPerMetre;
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
  const int hips = add("hips", -1, M(0, 0.23f, -0.28f));
  const int spine = add("spine_mid", hips, M(0, 0.25f, 0.0f));
  const int chest = add("chest", spine, M(0, 0.24f, 0.26f));
  const int neck = add("neck", chest, M(0, 0.26f, 0.38f));
  const int head = add("head", neck, M(0, 0.25f, 0.48f));
  const int nose = add("nose", head, M(0, 0.20f, 0.62f));
  // Legs: hip/shoulder, elbow/knee, wrist/ankle (the IK chain), then the toes. The front legs
  // have a long upper bone and bend back; the hind legs a short thigh, a long shank and bend
  // forward.
  struct Leg {
    const char* prefix;
    float x, z;
    int parent;
    float knee_y, knee_z;  // knee, character metres (z relative to the hip)
  };
  const Leg legs[4] = {{"l_fore", 0.09f, 0.26f, chest, 0.11f, -0.10f},
                       {"r_fore", -0.09f, 0.26f, chest, 0.11f, -0.10f},
                       {"l_hind", 0.09f, -0.28f, hips, 0.14f, 0.10f},
                       {"r_hind", -0.09f, -0.28f, hips, 0.14f, 0.10f}};
  int upper[4], lower[4], foot[4], toes[4];
  for (int i = 0; i < 4; ++i) {
    const Leg& l = legs[i];
    const std::string p = l.prefix;
    upper[i] = add(p + "_upper", l.parent, M(l.x, 0.20f, l.z));
    lower[i] = add(p + "_lower", upper[i], M(l.x, l.knee_y, l.z + l.knee_z));
    foot[i] = add(p + "_foot", lower[i], M(l.x, 0.035f, l.z));
    toes[i] = add(p + "_toes", foot[i], M(l.x, 0.012f, l.z + 0.06f));
  }
  const int tail0 = add("tail_0", hips, M(0, 0.24f, -0.36f));
  const int tail1 = add("tail_1", tail0, M(0, 0.23f, -0.45f));
  const int tail2 = add("tail_2", tail1, M(0, 0.21f, -0.53f));

  MeshBuilder m({{"coat", {0.32f, 0.31f, 0.30f, 1}},
                 {"stripe", {0.92f, 0.91f, 0.88f, 1}},
                 {"dark", {0.08f, 0.07f, 0.07f, 1}}});
  auto P = [&](int k) { return j[k].position; };
  auto half = [](int a, int b) { return W(a, 0.5f, b, 0.5f); };
  const float mm = kUnitsPerMetre;
  // A wide, low body: squashed in height.
  const glm::vec3 flat = glm::vec3(1.0f, 0.75f, 1.0f);
  m.Prism(0, P(hips) - M(0, 0, 0.10f), P(spine), 0.12f * mm, 0.13f * mm, 8, W(hips),
          half(hips, spine), W(spine), flat);
  m.Prism(0, P(spine), P(chest) + M(0, 0, 0.06f), 0.13f * mm, 0.11f * mm, 8, W(spine),
          half(spine, chest), W(chest), flat);
  m.Prism(0, P(chest), P(neck), 0.09f * mm, 0.075f * mm, 6, W(chest), half(chest, neck),
          half(neck, head));
  m.Prism(1, P(head) - M(0, 0, 0.04f), P(nose), 0.07f * mm, 0.025f * mm, 6, W(head), W(head),
          W(head));
  m.Prism(2, P(nose) - M(0, 0, 0.01f), P(nose) + M(0, -0.005f, 0.015f), 0.02f * mm, 0.012f * mm, 6,
          W(head), W(head), W(head));
  for (int i = 0; i < 4; ++i) {
    const int parent = legs[i].parent;
    m.Prism(0, P(upper[i]), P(lower[i]), 0.04f * mm, 0.032f * mm, 6, half(parent, upper[i]),
            W(upper[i]), half(upper[i], lower[i]));
    m.Prism(0, P(lower[i]), P(foot[i]), 0.032f * mm, 0.025f * mm, 6, half(upper[i], lower[i]),
            W(lower[i]), half(lower[i], foot[i]));
    m.Prism(2, P(foot[i]) - M(0, 0.01f, 0.02f), P(toes[i]), 0.028f * mm, 0.022f * mm, 6,
            half(lower[i], foot[i]), W(foot[i]), W(foot[i], 0.5f, toes[i], 0.5f));
  }
  m.Prism(0, P(tail0), P(tail1), 0.035f * mm, 0.03f * mm, 6, half(hips, tail0), W(tail0),
          half(tail0, tail1));
  m.Prism(0, P(tail1), P(tail2), 0.03f * mm, 0.012f * mm, 6, half(tail0, tail1), W(tail1),
          W(tail2));

  std::string error;
  if (!howl::gen::WriteSkinnedGltf(dir, "badger", j, m, &error)) {
    std::fprintf(stderr, "howl-gen-badger: %s\n", error.c_str());
    return 1;
  }
  return 0;
}
