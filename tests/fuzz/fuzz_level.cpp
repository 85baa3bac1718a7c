// libFuzzer harness for the level loader: howl::LoadLevel (ReadGltfFile, then the node, mesh,
// target and spawn walk) on an arbitrary file. LoadLevel only takes a path, so each input is
// written to a scratch file first. Must never crash, hang or trip ASan/UBSan.
//
// ReadGltfFile picks the binary (GLB) or the JSON (glTF) parser from the file's first four
// bytes, not from its extension, so one file per input reaches both parsers; it is still named
// .glb or .gltf to match its contents, in case the choice ever moves to the extension.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "common/world/level.hpp"
#include "tests/fuzz/fuzz_scratch.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path =
      howl::fuzz::ScratchFile("fuzz_level", howl::fuzz::ScratchName("level", data, size));
  howl::fuzz::WriteScratchFile("fuzz_level", path, data, size);
  howl::Level level;
  std::string error;
  if (!howl::LoadLevel(path, &level, &error) && error.empty()) {
    std::fprintf(stderr, "fuzz_level: LoadLevel failed without an error message\n");
    std::abort();
  }
  std::remove(path.c_str());
  return 0;
}
