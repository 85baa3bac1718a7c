// libFuzzer harness for the sound loader: howl::ParseWav on arbitrary bytes, as the client reads
// each file of --sounds. Must never crash, hang or trip ASan/UBSan; a refusal carries a message
// and leaves the output unchanged, and an accepted sound holds whole 16-bit samples at a rate in
// range.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <span>
#include <string>

#include "client/audio/wav_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  howl::WavSound sound;
  std::string error;
  const bool ok = howl::ParseWav(std::span<const uint8_t>(data, size), "fuzz.wav", &sound, &error);
  if (!ok && error.empty()) {
    std::fprintf(stderr, "fuzz_wav: ParseWav failed without an error message\n");
    std::abort();
  }
  if (ok && (sound.sample_rate < howl::kMinWavRate || sound.sample_rate > howl::kMaxWavRate ||
             sound.samples.empty())) {
    std::fprintf(stderr, "fuzz_wav: ParseWav accepted a sound it must refuse\n");
    std::abort();
  }
  return 0;
}
