// libFuzzer harness for the player's config file: howl::LoadSettings on arbitrary bytes, written
// to a scratch file first as in fuzz_level. Must never crash, hang, throw or trip ASan/UBSan; a
// refusal carries a message, and whatever it loads lies in the ranges the game clamps to.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "client/app/settings.hpp"
#include "tests/fuzz/fuzz_scratch.hpp"

namespace {

bool InRange(const howl::Settings& s) {
  const auto key = [](int k) { return k >= howl::kMinKeyCode && k <= howl::kMaxKeyCode; };
  const howl::KeyBindings& b = s.keys;
  return s.camera.fov_deg >= howl::kMinFovDeg && s.camera.fov_deg <= howl::kMaxFovDeg &&
         s.camera.sensitivity >= howl::kMinSensitivity &&
         s.camera.sensitivity <= howl::kMaxSensitivity && s.camera.edge_pan_speed >= 0.0f &&
         s.camera.edge_pan_speed <= howl::kMaxEdgePanSpeed && s.volume >= howl::kMinVolume &&
         s.volume <= howl::kMaxVolume && key(b.forward) && key(b.back) && key(b.left) &&
         key(b.right) && key(b.scoreboard) && key(b.debug_view) && key(b.net_graph) &&
         key(b.fidelity) && key(b.swap_shoulder);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = howl::fuzz::ScratchFile("fuzz_config", "config.json");
  howl::fuzz::WriteScratchFile("fuzz_config", path, data, size);
  howl::Settings settings;
  std::string error;
  std::vector<std::string> warnings;
  if (!howl::LoadSettings(path, &settings, &error, &warnings) && error.empty()) {
    std::fprintf(stderr, "fuzz_config: LoadSettings failed without an error message\n");
    std::abort();
  }
  if (!InRange(settings)) {
    std::fprintf(stderr, "fuzz_config: LoadSettings kept a value out of range\n");
    std::abort();
  }
  std::remove(path.c_str());
  return 0;
}
