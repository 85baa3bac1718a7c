#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "common/demo/demo_file.hpp"
#include "common/net/protocol.hpp"

namespace howl {
namespace {

Demo SampleDemo() {
  Demo demo;
  demo.header.protocol_version = kProtocolVersion;
  demo.header.level = "arena.gltf";
  demo.header.level_checksum = 0x12345678u;
  demo.header.tick_rate = 60;
  demo.header.snapshot_rate = 30;
  demo.header.player_name = "wolf";
  demo.header.rigs = {"characters/wolf.rig.json"};
  NetEvent connect;
  connect.kind = NetEvent::Kind::kConnect;
  demo.records.push_back({0, connect});
  for (int i = 0; i < 5; ++i) {
    NetEvent receive;
    receive.kind = NetEvent::Kind::kReceive;
    receive.channel = i % kChannelCount;
    receive.bytes.assign(static_cast<size_t>(10 + i), static_cast<uint8_t>(i));
    demo.records.push_back({static_cast<uint64_t>(1000 * (i + 1)), receive});
  }
  NetEvent leave;
  leave.kind = NetEvent::Kind::kDisconnect;
  leave.data = 7;
  demo.records.push_back({9000, leave});
  return demo;
}

TEST(DemoFile, RoundTrips) {
  const Demo demo = SampleDemo();
  const std::vector<uint8_t> bytes = SerializeDemo(demo);
  Demo back;
  std::string error;
  ASSERT_TRUE(ParseDemo(bytes, &back, &error)) << error;
  EXPECT_EQ(back.header.level, "arena.gltf");
  EXPECT_EQ(back.header.level_checksum, 0x12345678u);
  EXPECT_EQ(back.header.tick_rate, 60);
  EXPECT_EQ(back.header.snapshot_rate, 30);
  EXPECT_EQ(back.header.player_name, "wolf");
  EXPECT_EQ(back.header.rigs, demo.header.rigs);
  ASSERT_EQ(back.records.size(), demo.records.size());
  for (size_t i = 0; i < demo.records.size(); ++i) {
    EXPECT_EQ(back.records[i].time_us, demo.records[i].time_us);
    EXPECT_EQ(back.records[i].event.kind, demo.records[i].event.kind);
    EXPECT_EQ(back.records[i].event.channel, demo.records[i].event.channel);
    EXPECT_EQ(back.records[i].event.bytes, demo.records[i].event.bytes);
    EXPECT_EQ(back.records[i].event.data, demo.records[i].event.data);
  }
  EXPECT_DOUBLE_EQ(back.DurationS(), 0.009);
}

TEST(DemoFile, WriterWritesWhatParseReads) {
  const Demo demo = SampleDemo();
  const std::string path =
      (std::filesystem::temp_directory_path() / "howl_test_demo_writer.howldemo").string();
  DemoWriter writer;
  std::string error;
  ASSERT_TRUE(writer.Open(path, demo.header, &error)) << error;
  for (const DemoRecord& r : demo.records)
    writer.Write(r.time_us, r.event);
  ASSERT_TRUE(writer.Close(&error)) << error;
  Demo back;
  ASSERT_TRUE(LoadDemo(path, &back, &error)) << error;
  EXPECT_EQ(SerializeDemo(back), SerializeDemo(demo));
  std::filesystem::remove(path);
}

// A recording whose writer was killed: every prefix of a demo that holds the header parses, keeps
// the records it holds whole, and says where it was cut; a shorter one is refused.
TEST(DemoFile, ATruncatedFileKeepsItsWholeRecordsAndSaysWhereItWasCut) {
  const Demo whole = SampleDemo();
  const std::vector<uint8_t> bytes = SerializeDemo(whole);
  // Where the header and then each record end: SerializeDemo's bytes of the first k records,
  // without the end record it adds (u8 kind, u32 count).
  constexpr size_t kEndRecordBytes = 5;
  std::vector<size_t> ends;
  Demo partial = whole;
  partial.records.clear();
  ends.push_back(SerializeDemo(partial).size() - kEndRecordBytes);
  for (const DemoRecord& r : whole.records) {
    partial.records.push_back(r);
    ends.push_back(SerializeDemo(partial).size() - kEndRecordBytes);
  }
  for (size_t n = 0; n < bytes.size(); ++n) {
    Demo demo;
    std::string error;
    const bool ok = ParseDemo(std::span<const uint8_t>(bytes.data(), n), &demo, &error);
    if (n < ends[0]) {
      ASSERT_FALSE(ok) << "a header of " << n << " bytes";
      EXPECT_FALSE(error.empty());
      EXPECT_EQ(error.find('\n'), std::string::npos) << error;
      continue;
    }
    ASSERT_TRUE(ok) << "prefix of " << n << " bytes: " << error;
    size_t kept = 0;
    while (kept + 1 < ends.size() && ends[kept + 1] <= n)
      ++kept;
    EXPECT_EQ(demo.records.size(), kept) << "prefix of " << n << " bytes";
    EXPECT_NE(demo.cut_short.find("cut short at byte " + std::to_string(ends[kept]) + " after " +
                                  std::to_string(kept) + " records"),
              std::string::npos)
        << demo.cut_short;
    EXPECT_EQ(demo.cut_short.find('\n'), std::string::npos);
  }
  Demo demo;
  std::string error;
  ASSERT_TRUE(ParseDemo(bytes, &demo, &error)) << error;
  EXPECT_TRUE(demo.cut_short.empty()) << demo.cut_short;
}

TEST(DemoFile, GarbageIsNotADemo) {
  std::vector<uint8_t> garbage(4096);
  for (size_t i = 0; i < garbage.size(); ++i)
    garbage[i] = static_cast<uint8_t>(i * 131 + 7);
  Demo demo;
  std::string error;
  ASSERT_FALSE(ParseDemo(garbage, &demo, &error));
  EXPECT_EQ(error, "not a howl demo (no HOWLDEMO header)");
}

TEST(DemoFile, AnotherProtocolVersionIsNamed) {
  Demo old = SampleDemo();
  old.header.protocol_version = kProtocolVersion - 1;
  Demo demo;
  std::string error;
  ASSERT_FALSE(ParseDemo(SerializeDemo(old), &demo, &error));
  EXPECT_EQ(error, "recorded with protocol version " + std::to_string(kProtocolVersion - 1) +
                       "; this build plays version " + std::to_string(kProtocolVersion));
}

TEST(DemoFile, AnotherFormatVersionIsNamed) {
  Demo other = SampleDemo();
  other.header.format_version = kDemoFormatVersion + 1;
  Demo demo;
  std::string error;
  ASSERT_FALSE(ParseDemo(SerializeDemo(other), &demo, &error));
  EXPECT_NE(error.find("demo format version"), std::string::npos) << error;
}

TEST(DemoFile, BoundsAreHeld) {
  Demo demo;
  std::string error;
  {
    // A packet larger than the protocol allows.
    Demo big = SampleDemo();
    big.records[1].event.bytes.assign(kMaxPacketBytes + 1, 0);
    ASSERT_FALSE(ParseDemo(SerializeDemo(big), &demo, &error));
    EXPECT_NE(error.find("limit"), std::string::npos) << error;
  }
  {
    // Time running backwards.
    Demo back = SampleDemo();
    back.records[3].time_us = 10;
    ASSERT_FALSE(ParseDemo(SerializeDemo(back), &demo, &error));
    EXPECT_NE(error.find("backwards"), std::string::npos) << error;
  }
  {
    // Bytes after the end record, and an end record that miscounts.
    std::vector<uint8_t> bytes = SerializeDemo(SampleDemo());
    bytes.push_back(0);
    ASSERT_FALSE(ParseDemo(bytes, &demo, &error));
    bytes.pop_back();
    bytes.back() ^= 1;
    ASSERT_FALSE(ParseDemo(bytes, &demo, &error));
    EXPECT_NE(error.find("end record counts"), std::string::npos) << error;
  }
}

TEST(DemoFile, LoadNamesTheFileAndRefusesFolders) {
  Demo demo;
  std::string error;
  ASSERT_FALSE(LoadDemo("/nonexistent/x.howldemo", &demo, &error));
  EXPECT_EQ(error.rfind("/nonexistent/x.howldemo: ", 0), 0u) << error;
  ASSERT_FALSE(LoadDemo(std::filesystem::temp_directory_path().string(), &demo, &error));
  EXPECT_FALSE(error.empty());
}

}  // namespace
}  // namespace howl
