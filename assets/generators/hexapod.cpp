// Generates assets/characters/hexapod.gltf (+ .bin): a six-legged walker (a beetle's build) with
// three-joint legs spread to the sides, knees high, and a head that looks around. Its model
// space is +Z up, facing +X, in inches, with numbered legs (L1 front left ... R3 hind right)
// named after insect leg segments. The rig profile (hexapod.rig.json, a tripod gait) is written
// by hand from `howl-rig skeleton`. Usage: howl-gen-hexapod <output-dir>
#include <cstdio>
#include <string>
#include <vector>

#include "common/anim/skinned_gltf_writer.hpp"

namespace {

using howl::gen::Joint;
using howl::gen::MeshBuilder;
using howl::gen::W;

constexpr float kUnitsPerMetre = 1.0f / 0.0254f;

// Character space (+Y up, +Z forward, +X = cross(up, forward), metres) to this file's model
// space (+Z up, +X forward, inches): character +X is model +Y.
glm::vec3 M(float x, float y, float z) {
  return glm::vec3(z, x, y) * kUnitsPerMetre;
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
  const int thorax = add("Thorax", -1, M(0, 0.30f, 0.0f));
  const int abdomen = add("Abdomen", thorax, M(0, 0.31f, -0.20f));
  const int abdomen_tip = add("AbdomenTip", abdomen, M(0, 0.27f, -0.48f));
  const int head = add("Head", thorax, M(0, 0.32f, 0.22f));
  const int mandibles = add("Mandibles", head, M(0, 0.28f, 0.34f));
  // Per leg: where it joins the thorax (z), and where its foot rests (x out, z).
  struct Leg {
    const char* name;
    float side;  // +1 left (+X), -1 right
    float z, foot_z;
  };
  const Leg legs[6] = {{"L1", 1, 0.13f, 0.30f},   {"L2", 1, 0.0f, 0.0f},
                       {"L3", 1, -0.13f, -0.30f}, {"R1", -1, 0.13f, 0.30f},
                       {"R2", -1, 0.0f, 0.0f},    {"R3", -1, -0.13f, -0.30f}};
  int coxa[6], femur[6], tibia[6], tarsus[6];
  for (int i = 0; i < 6; ++i) {
    const Leg& l = legs[i];
    const std::string n = l.name;
    // Coxa joint on the thorax's side, the femur rising out to a high knee, the tibia down to
    // the foot; the tarsus is the foot's tip.
    coxa[i] = add(n + "_Coxa", thorax, M(0.09f * l.side, 0.30f, l.z));
    const float knee_z = l.z + 0.5f * (l.foot_z - l.z);
    femur[i] = add(n + "_Femur", coxa[i], M(0.27f * l.side, 0.40f, knee_z));
    tibia[i] = add(n + "_Tibia", femur[i], M(0.40f * l.side, 0.03f, l.foot_z));
    tarsus[i] = add(n + "_Tarsus", tibia[i], M(0.44f * l.side, 0.008f, l.foot_z));
  }

  MeshBuilder m({{"shell", {0.10f, 0.22f, 0.16f, 1}},
                 {"legs", {0.06f, 0.06f, 0.05f, 1}},
                 {"eyes", {0.75f, 0.55f, 0.10f, 1}}});
  auto P = [&](int k) { return j[k].position; };
  auto half = [](int a, int b) { return W(a, 0.5f, b, 0.5f); };
  const float in = kUnitsPerMetre;
  // Flattened body segments: squashed along model +Z (up).
  const glm::vec3 flat(1.0f, 1.0f, 0.7f);
  m.Prism(0, P(thorax) - M(0, 0, 0.16f), P(thorax) + M(0, 0, 0.16f), 0.10f * in, 0.09f * in, 8,
          W(thorax), W(thorax), W(thorax), flat);
  m.Prism(0, P(abdomen) + M(0, 0, 0.04f), P(abdomen_tip), 0.14f * in, 0.05f * in, 8,
          half(thorax, abdomen), W(abdomen), W(abdomen, 0.5f, abdomen_tip, 0.5f), flat);
  m.Prism(0, P(head) - M(0, 0, 0.04f), P(mandibles), 0.07f * in, 0.035f * in, 6, W(head), W(head),
          W(mandibles));
  m.Box(2, P(head) + M(0.045f, 0.025f, 0.04f), glm::vec3(0.015f * in), W(head));
  m.Box(2, P(head) + M(-0.045f, 0.025f, 0.04f), glm::vec3(0.015f * in), W(head));
  for (int i = 0; i < 6; ++i) {
    m.Prism(1, P(coxa[i]), P(femur[i]), 0.025f * in, 0.02f * in, 6, half(thorax, coxa[i]),
            W(coxa[i]), half(coxa[i], femur[i]));
    m.Prism(1, P(femur[i]), P(tibia[i]), 0.02f * in, 0.012f * in, 6, half(coxa[i], femur[i]),
            W(femur[i]), half(femur[i], tibia[i]));
    m.Prism(1, P(tibia[i]) + M(0, 0.02f, 0), P(tarsus[i]), 0.012f * in, 0.008f * in, 6, W(tibia[i]),
            W(tibia[i]), W(tibia[i], 0.5f, tarsus[i], 0.5f));
  }

  std::string error;
  if (!howl::gen::WriteSkinnedGltf(dir, "hexapod", j, m, &error)) {
    std::fprintf(stderr, "howl-gen-hexapod: %s\n", error.c_str());
    return 1;
  }
  return 0;
}
