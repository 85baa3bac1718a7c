// libFuzzer harness for the character loader: howl::LoadSkinnedModel (ReadGltfFile with its
// PNG/JPEG image decoding, then the skin, joint hierarchy, inverse bind matrices, skinned mesh and
// base colour: UVs, vertex colours, materials and textures) on an arbitrary file, written to a
// scratch file first as in fuzz_level. Must never crash, hang or trip ASan/UBSan.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "common/anim/skinned_model.hpp"
#include "tests/fuzz/fuzz_scratch.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path =
      howl::fuzz::ScratchFile("fuzz_skinned_model", howl::fuzz::ScratchName("model", data, size));
  howl::fuzz::WriteScratchFile("fuzz_skinned_model", path, data, size);
  howl::SkinnedModel model;
  std::string error;
  if (!howl::LoadSkinnedModel(path, &model, &error) && error.empty()) {
    std::fprintf(stderr, "fuzz_skinned_model: LoadSkinnedModel failed without an error message\n");
    std::abort();
  }
  std::remove(path.c_str());
  return 0;
}
