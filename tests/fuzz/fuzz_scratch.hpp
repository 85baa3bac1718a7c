// Scratch files for the harnesses whose loader only takes a path (fuzz_level,
// fuzz_skinned_model): each input is written to a file in a folder of this process's own first.
// The process works inside that folder and names the file relative to it, so the loader sees the
// same path string on every machine and in every run: the folder's random name never reaches the
// code under test, whose string comparisons steer libFuzzer's mutations.
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace howl::fuzz {

// A folder of this process's own (parallel jobs must not share files), in memory when /dev/shm
// exists so the file round trip costs little; removed at exit. A relative buffer URI in an input
// resolves here. `harness` names the folder and any error.
inline const std::string& ScratchDirPath(const char* harness) {
  static const std::string dir = [harness] {
    const char* base = access("/dev/shm", W_OK) == 0 ? "/dev/shm" : std::getenv("TMPDIR");
    std::string pattern =
        std::string(base != nullptr ? base : "/tmp") + "/howl-" + harness + "-XXXXXX";
    if (mkdtemp(pattern.data()) == nullptr) {
      std::fprintf(stderr, "%s: mkdtemp: ", harness);
      std::perror(nullptr);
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

// Makes the scratch folder the working directory (once) and returns `name`, the path the loader
// is given: relative, so the same bytes in any run give the same path.
inline std::string ScratchFile(const char* harness, const std::string& name) {
  static const bool entered = [harness] {
    if (chdir(ScratchDirPath(harness).c_str()) != 0) {
      std::fprintf(stderr, "%s: chdir: ", harness);
      std::perror(nullptr);
      std::abort();
    }
    return true;
  }();
  (void)entered;
  return name;
}

// Writes the input to `path`; aborts the run when it cannot (the harness would test nothing).
inline void WriteScratchFile(const char* harness, const std::string& path, const uint8_t* data,
                             size_t size) {
  FILE* file = std::fopen(path.c_str(), "wb");
  bool ok = file != nullptr;
  if (ok) ok = size == 0 || std::fwrite(data, 1, size, file) == size;
  if (file != nullptr) ok = std::fclose(file) == 0 && ok;
  if (!ok) {
    std::fprintf(stderr, "%s: cannot write the scratch file %s\n", harness, path.c_str());
    std::abort();
  }
}

// The scratch file's name: .glb for bytes that start with the GLB magic, else .gltf, so it
// matches its contents whichever way the loader picks its parser.
inline std::string ScratchName(const char* stem, const uint8_t* data, size_t size) {
  const bool binary =
      size >= 4 && data[0] == 'g' && data[1] == 'l' && data[2] == 'T' && data[3] == 'F';
  return std::string(stem) + (binary ? ".glb" : ".gltf");
}

}  // namespace howl::fuzz
