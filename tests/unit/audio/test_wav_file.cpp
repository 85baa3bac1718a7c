// The WAV reader on good and bad bytes: every bad file is refused with a message naming the file
// and the problem, never read past its end.
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "client/audio/sound_id.hpp"
#include "client/audio/wav_file.hpp"

namespace howl {
namespace {

namespace fs = std::filesystem;

void Put16(std::vector<uint8_t>* b, uint32_t v) {
  b->push_back(static_cast<uint8_t>(v & 0xff));
  b->push_back(static_cast<uint8_t>((v >> 8) & 0xff));
}
void Put32(std::vector<uint8_t>* b, uint32_t v) {
  Put16(b, v & 0xffff);
  Put16(b, v >> 16);
}
void PutId(std::vector<uint8_t>* b, const char* id) {
  for (int i = 0; i < 4; ++i)
    b->push_back(static_cast<uint8_t>(id[i]));
}

struct Fmt {
  uint16_t format = 1;
  uint16_t channels = 1;
  uint32_t rate = 22050;
  uint16_t bits = 16;
  uint16_t block_align = 2;
};

std::vector<uint8_t> FmtChunk(const Fmt& f) {
  std::vector<uint8_t> b;
  PutId(&b, "fmt ");
  Put32(&b, 16);
  Put16(&b, f.format);
  Put16(&b, f.channels);
  Put32(&b, f.rate);
  Put32(&b, f.rate * f.block_align);
  Put16(&b, f.block_align);
  Put16(&b, f.bits);
  return b;
}

std::vector<uint8_t> DataChunk(const std::vector<int16_t>& samples) {
  std::vector<uint8_t> b;
  PutId(&b, "data");
  Put32(&b, static_cast<uint32_t>(samples.size() * 2));
  for (int16_t s : samples)
    Put16(&b, static_cast<uint16_t>(s));
  return b;
}

std::vector<uint8_t> Riff(const std::vector<std::vector<uint8_t>>& chunks) {
  std::vector<uint8_t> body;
  for (const auto& c : chunks)
    body.insert(body.end(), c.begin(), c.end());
  std::vector<uint8_t> b;
  PutId(&b, "RIFF");
  Put32(&b, static_cast<uint32_t>(4 + body.size()));
  PutId(&b, "WAVE");
  b.insert(b.end(), body.begin(), body.end());
  return b;
}

// Refused, with the file's name and `problem` in the message, and *out left alone.
void ExpectRefused(const std::vector<uint8_t>& bytes, const std::string& problem) {
  WavSound out;
  out.sample_rate = 123;
  std::string error;
  EXPECT_FALSE(ParseWav(bytes, "bad.wav", &out, &error));
  EXPECT_EQ(error.rfind("bad.wav: ", 0), 0u) << error;
  EXPECT_NE(error.find(problem), std::string::npos) << error;
  EXPECT_EQ(out.sample_rate, 123);
  EXPECT_TRUE(out.samples.empty());
}

TEST(WavFile, ReadsMono16BitPcm) {
  WavSound out;
  std::string error;
  ASSERT_TRUE(
      ParseWav(Riff({FmtChunk({}), DataChunk({1, -2, 32767, -32768})}), "ok.wav", &out, &error))
      << error;
  EXPECT_EQ(out.sample_rate, 22050);
  EXPECT_EQ(out.samples, (std::vector<int16_t>{1, -2, 32767, -32768}));
  EXPECT_FLOAT_EQ(out.DurationS(), 4.0f / 22050.0f);
}

TEST(WavFile, SkipsOtherChunksWithTheirPadding) {
  std::vector<uint8_t> list;
  PutId(&list, "LIST");
  Put32(&list, 3);  // odd: one pad byte follows
  list.insert(list.end(), {'a', 'b', 'c', 0});
  WavSound out;
  std::string error;
  ASSERT_TRUE(ParseWav(Riff({list, FmtChunk({}), list, DataChunk({7})}), "ok.wav", &out, &error))
      << error;
  EXPECT_EQ(out.samples, std::vector<int16_t>{7});
}

TEST(WavFile, ReadsExtensiblePcm) {
  std::vector<uint8_t> fmt;
  PutId(&fmt, "fmt ");
  Put32(&fmt, 40);
  Put16(&fmt, 0xfffe);
  Put16(&fmt, 1);
  Put32(&fmt, 44100);
  Put32(&fmt, 88200);
  Put16(&fmt, 2);
  Put16(&fmt, 16);
  Put16(&fmt, 22);  // extension size
  Put16(&fmt, 16);  // valid bits
  Put32(&fmt, 4);   // channel mask: front centre
  Put16(&fmt, 1);   // sub-format GUID, starting with the PCM tag
  for (int i = 0; i < 14; ++i)
    fmt.push_back(0);
  WavSound out;
  std::string error;
  ASSERT_TRUE(ParseWav(Riff({fmt, DataChunk({5, 6})}), "ext.wav", &out, &error)) << error;
  EXPECT_EQ(out.sample_rate, 44100);
  EXPECT_EQ(out.samples.size(), 2u);
}

TEST(WavFile, RefusesWhatIsNotAWavFile) {
  ExpectRefused({}, "not a WAV file");
  ExpectRefused({'R', 'I', 'F', 'F'}, "not a WAV file");
  std::vector<uint8_t> avi = Riff({FmtChunk({}), DataChunk({1})});
  avi[8] = 'A';
  ExpectRefused(avi, "not a WAV file");
  std::vector<uint8_t> text(64, 'x');
  ExpectRefused(text, "not a WAV file");
}

TEST(WavFile, RefusesChunksPastTheEnd) {
  std::vector<uint8_t> cut = Riff({FmtChunk({}), DataChunk({1, 2, 3, 4})});
  cut.resize(cut.size() - 3);
  ExpectRefused(cut, "chunk 'data' says 8 bytes, the file has 5");
  std::vector<uint8_t> huge = Riff({FmtChunk({})});
  PutId(&huge, "data");
  Put32(&huge, 0xffffffffu);  // a size that would wrap a careless bound
  ExpectRefused(huge, "chunk 'data' says 4294967295 bytes");
  std::vector<uint8_t> half_header = Riff({FmtChunk({})});
  half_header.insert(half_header.end(), {'d', 'a', 't'});
  ExpectRefused(half_header, "truncated chunk header");
}

TEST(WavFile, RefusesMissingOrMisplacedChunks) {
  ExpectRefused(Riff({}), "no fmt chunk");
  ExpectRefused(Riff({FmtChunk({})}), "no data chunk");
  ExpectRefused(Riff({DataChunk({1}), FmtChunk({})}), "data chunk before the fmt chunk");
  ExpectRefused(Riff({FmtChunk({}), DataChunk({})}), "no samples");
  std::vector<uint8_t> odd = DataChunk({1});
  odd[4] = 1;  // one byte of data
  odd.pop_back();
  ExpectRefused(Riff({FmtChunk({}), odd}), "odd number of bytes");
  std::vector<uint8_t> short_fmt;
  PutId(&short_fmt, "fmt ");
  Put32(&short_fmt, 8);
  for (int i = 0; i < 8; ++i)
    short_fmt.push_back(1);
  ExpectRefused(Riff({short_fmt, DataChunk({1})}), "fmt chunk too short");
}

TEST(WavFile, RefusesFormatsOtherThanMono16BitPcm) {
  Fmt f;
  f.format = 3;  // IEEE float
  f.bits = 32;
  f.block_align = 4;
  ExpectRefused(Riff({FmtChunk(f), DataChunk({1, 2})}), "format 3 is not PCM");
  f = {};
  f.channels = 2;
  f.block_align = 4;
  ExpectRefused(Riff({FmtChunk(f), DataChunk({1, 2})}), "2 channels; sounds must be mono");
  f = {};
  f.bits = 8;
  f.block_align = 1;
  ExpectRefused(Riff({FmtChunk(f), DataChunk({1})}), "8-bit samples");
  f = {};
  f.rate = 0;
  ExpectRefused(Riff({FmtChunk(f), DataChunk({1})}), "sample rate 0 Hz is outside 8000..192000");
  f.rate = 1000000;
  ExpectRefused(Riff({FmtChunk(f), DataChunk({1})}), "sample rate 1000000 Hz");
}

TEST(WavFile, EveryTruncationOfAGoodFileIsRefused) {
  const std::vector<uint8_t> good = Riff({FmtChunk({}), DataChunk({1, 2, 3})});
  for (size_t n = 0; n < good.size(); ++n) {
    WavSound out;
    std::string error;
    EXPECT_FALSE(ParseWav(std::span(good.data(), n), "cut.wav", &out, &error)) << n;
    EXPECT_FALSE(error.empty()) << n;
  }
}

TEST(WavFile, LoadRefusesMissingDirectoriesAndHugeFiles) {
  WavSound out;
  std::string error;
  EXPECT_FALSE(LoadWav("/nonexistent/shot.wav", &out, &error));
  EXPECT_EQ(error, "/nonexistent/shot.wav: no such file");
  const fs::path dir = fs::temp_directory_path() / "howl_wav_test";
  fs::create_directories(dir);
  EXPECT_FALSE(LoadWav(dir.string(), &out, &error));
  EXPECT_NE(error.find("no such file"), std::string::npos) << error;
  const fs::path big = dir / "big.wav";
  { std::ofstream(big, std::ios::binary) << "RIFF"; }
  fs::resize_file(big, kMaxWavBytes + 1);
  EXPECT_FALSE(LoadWav(big.string(), &out, &error));
  EXPECT_NE(error.find("more than the"), std::string::npos) << error;
  fs::remove_all(dir);
}

TEST(WavFile, EveryCommittedSoundLoads) {
  for (const SoundInfo& info : kSounds) {
    WavSound out;
    std::string error;
    const std::string path = std::string(HOWL_SOURCE_DIR) + "/assets/sounds/" + info.name + ".wav";
    ASSERT_TRUE(LoadWav(path, &out, &error)) << error;
    EXPECT_EQ(out.sample_rate, 22050) << info.name;
    EXPECT_GT(out.DurationS(), 0.03f) << info.name;
    EXPECT_LT(out.DurationS(), 1.0f) << info.name;
    int peak = 0;
    for (int16_t s : out.samples)
      peak = std::max(peak, std::abs(static_cast<int>(s)));
    EXPECT_GT(peak, 8000) << info.name << " is nearly silent";
    // The generator fades every sound out, so none ends in a click.
    EXPECT_LT(std::abs(static_cast<int>(out.samples.back())), 64) << info.name;
  }
}

}  // namespace
}  // namespace howl
