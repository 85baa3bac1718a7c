// libFuzzer harness for the demo file parser (common/demo/demo_file.hpp): howl::ParseDemo on an
// arbitrary file, as howl-demo and howl --demo read one.
//
// Beyond "never crashes": a refusal carries a one-line message, and a parsed demo serializes to
// exactly the bytes it came from (the format has one spelling of each demo, so nothing a reader
// accepts can mean two things).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <span>
#include <string>
#include <vector>

#include "common/demo/demo_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::span<const uint8_t> bytes(data, size);
  howl::Demo demo;
  std::string error;
  if (!howl::ParseDemo(bytes, &demo, &error)) {
    if (error.empty() || error.find('\n') != std::string::npos) {
      std::fprintf(stderr, "fuzz_demo: a refusal without a one-line message\n");
      std::abort();
    }
    return 0;
  }
  const std::vector<uint8_t> again = howl::SerializeDemo(demo);
  if (demo.cut_short.empty()) {
    if (again.size() != size || std::memcmp(again.data(), data, size) != 0) {
      std::fprintf(stderr, "fuzz_demo: a parsed demo does not serialize to its bytes\n");
      std::abort();
    }
    return 0;
  }
  // Cut short: what was kept, without the end record SerializeDemo adds (u8 kind, u32 count),
  // is the file's beginning, and the message is one line.
  constexpr size_t kEndRecordBytes = 5;
  const size_t kept = again.size() - kEndRecordBytes;
  if (kept > size || std::memcmp(again.data(), data, kept) != 0 ||
      demo.cut_short.find('\n') != std::string::npos) {
    std::fprintf(stderr, "fuzz_demo: a demo cut short keeps other bytes than its beginning\n");
    std::abort();
  }
  return 0;
}
