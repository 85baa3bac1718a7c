// Generates assets/characters/wolf.gltf (+ .bin) and wolf.rig.json: an anthropomorphic low-poly
// wolf with digitigrade legs, arms holding a laser gun in the right hand, an eight-joint tail and
// a head with snout and ears. Model space is character space: +Y up, +Z forward, metres, feet
// on the origin; +X is the wolf's left. Usage: howl-gen-wolf <output-dir>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/anim/skinned_gltf_writer.hpp"

namespace {

using howl::gen::Joint;
using howl::gen::MeshBuilder;
using howl::gen::W;
using howl::gen::Weights;

enum Mat { kFur, kBelly, kDark, kGun, kLaser, kEye };

struct Builder {
  std::vector<Joint> joints;
  int Add(const std::string& name, int parent, glm::vec3 p) {
    joints.push_back({name, parent, p});
    return static_cast<int>(joints.size()) - 1;
  }
  glm::vec3 P(int j) const { return joints[j].position; }
};

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s <output-dir>\n", argv[0]);
    return 2;
  }
  const std::string dir = argv[1];
  Builder b;
  const int pelvis = b.Add("pelvis", -1, {0, 0.95f, 0});
  const int spine = b.Add("spine", pelvis, {0, 1.12f, 0.01f});
  const int chest = b.Add("chest", spine, {0, 1.30f, 0.03f});
  const int neck = b.Add("neck", chest, {0, 1.45f, 0.05f});
  const int head = b.Add("head", neck, {0, 1.56f, 0.07f});
  const int snout = b.Add("snout", head, {0, 1.56f, 0.15f});
  const int ear_l = b.Add("ear_L", head, {0.06f, 1.64f, 0.05f});
  const int ear_r = b.Add("ear_R", head, {-0.06f, 1.64f, 0.05f});
  int clav[2], upper[2], fore[2], hand[2], thigh[2], shin[2], hock[2], paw[2], toe[2];
  for (int s = 0; s < 2; ++s) {
    const float x = s == 0 ? 1.0f : -1.0f;  // +X is the wolf's left
    const std::string side = s == 0 ? "_L" : "_R";
    clav[s] = b.Add("clavicle" + side, chest, {0.06f * x, 1.38f, 0.03f});
    upper[s] = b.Add("upperarm" + side, clav[s], {0.17f * x, 1.38f, 0.02f});
    fore[s] = b.Add("forearm" + side, upper[s], {0.21f * x, 1.10f, 0.0f});
    hand[s] = b.Add("hand" + side, fore[s], {0.22f * x, 0.84f, 0.04f});
    thigh[s] = b.Add("thigh" + side, pelvis, {0.11f * x, 0.93f, 0.0f});
    shin[s] = b.Add("shin" + side, thigh[s], {0.12f * x, 0.53f, 0.14f});
    hock[s] = b.Add("hock" + side, shin[s], {0.12f * x, 0.24f, -0.08f});
    paw[s] = b.Add("paw" + side, hock[s], {0.12f * x, 0.05f, 0.0f});
    toe[s] = b.Add("toe" + side, paw[s], {0.12f * x, 0.025f, 0.12f});
  }
  // The tail leaves the rump rising, arches out behind and curves down toward its tip, as a
  // wolf carries it: each 0.1 m segment points 0.15 rad further below the horizontal than the
  // one before, the first 0.4 rad above it.
  int tail[8];
  glm::vec3 tail_at(0.0f, 0.93f, -0.12f);
  for (int i = 0; i < 8; ++i) {
    tail[i] = b.Add("tail_" + std::to_string(i), i == 0 ? pelvis : tail[i - 1], tail_at);
    const float below = -0.4f + 0.15f * static_cast<float>(i);  // radians below the horizon
    tail_at += glm::vec3(0.0f, -std::sin(below), -std::cos(below)) * 0.1f;
  }

  MeshBuilder m({{"fur", {0.40f, 0.40f, 0.45f, 1}},
                 {"belly", {0.78f, 0.74f, 0.66f, 1}},
                 {"dark", {0.10f, 0.10f, 0.12f, 1}},
                 {"gun", {0.16f, 0.17f, 0.20f, 1}},
                 {"laser", {0.95f, 0.10f, 0.08f, 1}},
                 {"eye", {1.0f, 0.80f, 0.15f, 1}}});
  auto half = [](int a, int c) { return W(a, 0.5f, c, 0.5f); };

  // Torso and neck.
  m.Prism(kFur, b.P(pelvis) + glm::vec3(0, -0.06f, 0), b.P(spine), 0.15f, 0.14f, 8, W(pelvis),
          W(pelvis), half(pelvis, spine), {1.0f, 1.0f, 0.8f});
  m.Prism(kFur, b.P(spine), b.P(chest), 0.14f, 0.18f, 8, half(pelvis, spine), W(spine),
          half(spine, chest), {1.0f, 1.0f, 0.75f});
  m.Prism(kFur, b.P(chest), b.P(neck), 0.18f, 0.08f, 8, half(spine, chest), W(chest),
          half(chest, neck), {1.0f, 1.0f, 0.8f});
  m.Box(kBelly, b.P(chest) + glm::vec3(0, -0.02f, 0.11f), {0.09f, 0.1f, 0.03f}, W(chest));
  m.Prism(kFur, b.P(neck), b.P(head), 0.08f, 0.08f, 6, half(chest, neck), W(neck),
          half(neck, head));
  // Head: skull, snout, nose, eyes, ears.
  m.Box(kFur, b.P(head) + glm::vec3(0, 0.02f, 0.0f), {0.085f, 0.075f, 0.09f}, W(head));
  m.Prism(kFur, b.P(snout), b.P(snout) + glm::vec3(0, -0.03f, 0.17f), 0.06f, 0.03f, 6,
          half(head, snout), W(snout), W(snout), {1.0f, 0.8f, 1.0f});
  m.Box(kDark, b.P(snout) + glm::vec3(0, -0.01f, 0.175f), {0.02f, 0.015f, 0.012f}, W(snout));
  for (float x : {0.045f, -0.045f}) {
    m.Box(kEye, b.P(head) + glm::vec3(x, 0.045f, 0.09f), {0.015f, 0.01f, 0.004f}, W(head));
  }
  for (int ear : {ear_l, ear_r}) {
    const glm::vec3 base = b.P(ear);
    m.Pyramid(kFur, base, base + glm::vec3(base.x * 0.4f, 0.13f, -0.02f), 0.035f, half(head, ear),
              W(ear));
  }
  // Arms and hands.
  for (int s = 0; s < 2; ++s) {
    m.Prism(kFur, b.P(clav[s]), b.P(upper[s]), 0.06f, 0.055f, 6, half(chest, clav[s]), W(clav[s]),
            half(clav[s], upper[s]));
    m.Prism(kFur, b.P(upper[s]), b.P(fore[s]), 0.055f, 0.045f, 6, half(clav[s], upper[s]),
            W(upper[s]), half(upper[s], fore[s]));
    m.Prism(kFur, b.P(fore[s]), b.P(hand[s]), 0.045f, 0.035f, 6, half(upper[s], fore[s]),
            W(fore[s]), half(fore[s], hand[s]));
    m.Box(kDark, b.P(hand[s]) + glm::vec3(0, -0.04f, 0.0f), {0.03f, 0.045f, 0.035f}, W(hand[s]));
  }
  // Laser gun in the right hand; its barrel points along +Z (the muzzle socket's forward).
  const int gun_hand = hand[1];
  const glm::vec3 gh = b.P(gun_hand);
  m.Box(kGun, gh + glm::vec3(0, -0.02f, 0.0f), {0.02f, 0.05f, 0.025f}, W(gun_hand));
  m.Box(kGun, gh + glm::vec3(0, 0.04f, 0.15f), {0.03f, 0.035f, 0.19f}, W(gun_hand));
  m.Box(kLaser, gh + glm::vec3(0, 0.04f, 0.35f), {0.018f, 0.018f, 0.012f}, W(gun_hand));
  // Digitigrade legs.
  for (int s = 0; s < 2; ++s) {
    m.Prism(kFur, b.P(thigh[s]), b.P(shin[s]), 0.085f, 0.06f, 6, half(pelvis, thigh[s]),
            W(thigh[s]), half(thigh[s], shin[s]));
    m.Prism(kFur, b.P(shin[s]), b.P(hock[s]), 0.06f, 0.04f, 6, half(thigh[s], shin[s]), W(shin[s]),
            half(shin[s], hock[s]));
    m.Prism(kFur, b.P(hock[s]), b.P(paw[s]), 0.04f, 0.035f, 6, half(shin[s], hock[s]), W(hock[s]),
            half(hock[s], paw[s]));
    m.Prism(kDark, b.P(paw[s]) + glm::vec3(0, -0.015f, -0.03f), b.P(toe[s]), 0.045f, 0.035f, 6,
            half(hock[s], paw[s]), W(paw[s]), half(paw[s], toe[s]), {1.0f, 0.55f, 1.0f});
  }
  // Tail: thick at the base, a light tip.
  for (int i = 0; i + 1 < 8; ++i) {
    const float r0 = 0.07f - 0.007f * static_cast<float>(i);
    const float r1 = 0.07f - 0.007f * static_cast<float>(i + 1);
    const int parent = i == 0 ? pelvis : tail[i - 1];
    m.Prism(i >= 5 ? kBelly : kFur, b.P(tail[i]), b.P(tail[i + 1]), r0, r1, 6,
            half(parent, tail[i]), W(tail[i]), half(tail[i], tail[i + 1]));
  }

  std::string error;
  if (!howl::gen::WriteSkinnedGltf(dir, "wolf", b.joints, m, &error)) {
    std::fprintf(stderr, "howl-gen-wolf: %s\n", error.c_str());
    return 1;
  }

  // Rig profile: model space already is character space.
  using nlohmann::ordered_json;
  ordered_json rig;
  rig["model"] = "wolf.gltf";
  rig["model_space"] = {{"up", {0, 1, 0}}, {"forward", {0, 0, 1}}, {"metres_per_unit", 1.0}};
  rig["pelvis"] = "pelvis";
  ordered_json legs = ordered_json::array();
  for (int s = 0; s < 2; ++s) {
    const std::string side = s == 0 ? "_L" : "_R";
    ordered_json leg;
    leg["name"] = "leg" + side;
    leg["joints"] = {"thigh" + side, "shin" + side, "hock" + side, "paw" + side};
    leg["phase_group"] = s;
    // In front of and below the hip: the knee bends forward, the hock (bend sign -1) back.
    leg["pole"] = {0.0, -0.35, 0.8};
    leg["bend_signs"] = {1, -1};
    leg["toe"] = "toe" + side;
    leg["tolerance"] = 0.0002;
    leg["max_iterations"] = 20;
    legs.push_back(leg);
  }
  rig["legs"] = legs;
  rig["gait"] = {{"step_height", 0.12}, {"swing_time_slow", 0.34}, {"swing_time_fast", 0.17},
                 {"run_speed", 5.0},    {"idle_threshold", 0.12},  {"body_rate", 12.0},
                 {"max_lift", 0.4},     {"max_drop", 0.45},        {"fall_speed", 2.5},
                 {"reach", 0.97}};
  rig["aim_arm"] = {{"joints", {"upperarm_R", "forearm_R", "hand_R"}},
                    {"pole", {-0.4, -0.5, -0.2}},
                    {"tolerance", 0.0005},
                    {"max_iterations", 10},
                    {"reach", 0.85}};
  rig["muzzle"] = {{"joint", "hand_R"}, {"offset", {0.0, 0.04, 0.362}}, {"forward", {0, 0, 1}}};
  // The support hand cups the gun under and just ahead of the trigger hand; the clavicle in its
  // chain gives the reach across the chest for aims off to the right.
  rig["support_arm"] = {{"joints", {"clavicle_L", "upperarm_L", "forearm_L", "hand_L"}},
                        {"pole", {0.4, -0.5, -0.2}},
                        {"tolerance", 0.001},
                        {"max_iterations", 10},
                        {"grip", {{"joint", "hand_R"}, {"offset", {0.0, -0.03, 0.07}}}}};
  rig["tail"] = {
      {"joints", {"tail_0", "tail_1", "tail_2", "tail_3", "tail_4", "tail_5", "tail_6", "tail_7"}},
      {"tolerance", 0.001},
      {"max_iterations", 10},
      {"stiffness", 250.0},
      {"damping", 12.0},
      {"max_deflection", 0.06},
      {"gravity", 0.4},
      {"vertical_inertia", 0.3},
      {"clearance", 0.02}};
  // The upper body takes 45% of the aim's turn, bringing the shoulders round to the gun.
  rig["spine"] = {{"joints", {"spine", "chest"}},
                  {"weights", {0.2, 0.25}},
                  {"max_yaw_deg", 45.0},
                  {"max_pitch_deg", 35.0}};
  rig["look"] = {{"joints", {"neck", "head"}},
                 {"weights", {0.4, 0.6}},
                 {"max_yaw_deg", 75.0},
                 {"max_pitch_deg", 45.0}};
  if (!howl::gen::WriteText(dir + "/wolf.rig.json", rig.dump(2) + "\n", &error)) {
    std::fprintf(stderr, "howl-gen-wolf: %s\n", error.c_str());
    return 1;
  }
  return 0;
}
