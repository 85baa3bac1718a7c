// libFuzzer harness for the rig profile loader: howl::ParseRigProfile on arbitrary JSON text,
// resolved against the skeletons of the committed characters (a profile's joint names only get
// far if they match a real skeleton). Must never crash, hang or trip ASan/UBSan.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "common/anim/rig_profile.hpp"
#include "common/anim/skinned_model.hpp"

namespace {

struct Skeletons {
  howl::SkinnedModel wolf;
  howl::SkinnedModel quadruped;
};

// Loaded from inside the characters folder by relative names, so the model paths that reach
// ParseRigProfile (and its string comparisons, which steer libFuzzer) are the same in any
// checkout.
const Skeletons& LoadSkeletons() {
  static const Skeletons* skeletons = [] {
    auto* s = new Skeletons;
    const std::string dir = std::string(HOWL_SOURCE_DIR) + "/assets/characters";
    std::string error;
    if (chdir(dir.c_str()) != 0) {
      std::fprintf(stderr, "fuzz_rig_profile: cannot enter %s\n", dir.c_str());
      std::abort();
    }
    if (!howl::LoadSkinnedModel("wolf.gltf", &s->wolf, &error) ||
        !howl::LoadSkinnedModel("quadruped.gltf", &s->quadruped, &error)) {
      std::fprintf(stderr, "fuzz_rig_profile: %s\n", error.c_str());
      std::abort();
    }
    return s;
  }();
  return *skeletons;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const Skeletons& skeletons = LoadSkeletons();
  const std::string text(reinterpret_cast<const char*>(data), size);
  // The length's parity picks the skeleton: one parse per input, and a single inserted byte
  // moves an input to the other skeleton.
  const howl::SkinnedModel& model = size % 2 == 0 ? skeletons.wolf : skeletons.quadruped;
  howl::RigProfile profile;
  std::string error;
  if (!howl::ParseRigProfile(text, "fuzz.rig.json", model.skeleton, model.path, &profile, &error)) {
    if (error.empty()) {
      std::fprintf(stderr, "fuzz_rig_profile: refused without an error message\n");
      std::abort();
    }
  }
  return 0;
}
