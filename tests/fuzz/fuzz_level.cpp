// libFuzzer harness for the level loader: howl::LoadLevel (tinygltf, then the node, mesh,
// target and spawn walk) on an arbitrary file. LoadLevel only takes a path, so each input is
// written to a scratch file first. Must never crash, hang or trip ASan/UBSan.
//
// LoadLevel picks the binary (GLB) or the JSON (glTF) parser from the file's first four bytes,
// not from its extension, so one file per input reaches both parsers; it is still named .glb or
// .gltf to match its contents, in case the choice ever moves to the extension.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "common/world/level.hpp"

namespace {

// A folder of this process's own (parallel jobs must not share files), in memory when /dev/shm
// exists so the file round trip costs little. A relative buffer URI in an input resolves here.
const std::string& ScratchDir() {
  static const std::string dir = [] {
    const char* base = access("/dev/shm", W_OK) == 0 ? "/dev/shm" : std::getenv("TMPDIR");
    std::string pattern = std::string(base != nullptr ? base : "/tmp") + "/howl-fuzz-level-XXXXXX";
    if (mkdtemp(pattern.data()) == nullptr) {
      std::perror("fuzz_level: mkdtemp");
      std::abort();
    }
    return pattern;
  }();
  static const bool cleanup = [] {
    std::atexit([] { rmdir(dir.c_str()); });
    return true;
  }();
  (void)cleanup;
  return dir;
}

bool WriteFile(const std::string& path, const uint8_t* data, size_t size) {
  FILE* file = std::fopen(path.c_str(), "wb");
  if (file == nullptr) return false;
  const bool ok = size == 0 || std::fwrite(data, 1, size, file) == size;
  return std::fclose(file) == 0 && ok;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const bool binary = size >= 4 && std::memcmp(data, "glTF", 4) == 0;
  const std::string path = ScratchDir() + (binary ? "/level.glb" : "/level.gltf");
  if (!WriteFile(path, data, size)) {
    std::perror("fuzz_level: cannot write the scratch file");
    std::abort();
  }
  howl::Level level;
  std::string error;
  if (!howl::LoadLevel(path, &level, &error) && error.empty()) {
    std::fprintf(stderr, "fuzz_level: LoadLevel failed without an error message\n");
    std::abort();
  }
  std::remove(path.c_str());
  return 0;
}
