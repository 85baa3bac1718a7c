// glTF image decoding (PNG through libpng, JPEG through libjpeg-turbo) to 8-bit RGBA: channel
// layouts an exporter may write, files that are valid but unusual, and refusals that say why.
#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#define STB_IMAGE_WRITE_STATIC
#define STB_IMAGE_WRITE_IMPLEMENTATION
#include <stb_image_write.h>

#include "common/world/image_decode.hpp"
#include "tests/support/png_chunks.hpp"

namespace howl {
namespace {

void Append(void* context, void* data, int size) {
  static_cast<std::string*>(context)->append(static_cast<const char*>(data),
                                             static_cast<size_t>(size));
}

// `channels` per pixel: 1 grey, 2 grey + alpha, 3 RGB, 4 RGBA.
std::string Png(int width, int height, int channels, const std::vector<uint8_t>& pixels) {
  std::string png;
  stbi_write_png_to_func(Append, &png, width, height, channels, pixels.data(), width * channels);
  return png;
}

std::string Jpeg(int width, int height, const std::vector<uint8_t>& rgb) {
  std::string jpeg;
  stbi_write_jpg_to_func(Append, &jpeg, width, height, 3, rgb.data(), 100);
  return jpeg;
}

bool Decode(const std::string& bytes, Rgba8Image* out, std::string* why, int max_side = 64) {
  return DecodeImageRgba8(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size(), max_side,
                          out, why);
}

const std::vector<uint8_t> kRgb2x2 = {255, 0, 0, 0, 255, 0, 0, 0, 255, 255, 255, 255};
const std::vector<uint8_t> kRgba2x2 = {255, 0, 0,   255, 0,   255, 0,   255,
                                       0,   0, 255, 255, 255, 255, 255, 255};

TEST(ImageDecode, RgbPngBecomesOpaqueRgbaRowsTopToBottom) {
  Rgba8Image image;
  std::string why;
  ASSERT_TRUE(Decode(Png(2, 2, 3, kRgb2x2), &image, &why)) << why;
  EXPECT_EQ(image.width, 2);
  EXPECT_EQ(image.height, 2);
  EXPECT_EQ(image.rgba, kRgba2x2);
}

TEST(ImageDecode, GreyAndGreyAlphaPngsSpreadTheGreyOverRgb) {
  Rgba8Image image;
  std::string why;
  ASSERT_TRUE(Decode(Png(2, 1, 1, {10, 200}), &image, &why)) << why;
  EXPECT_EQ(image.rgba, (std::vector<uint8_t>{10, 10, 10, 255, 200, 200, 200, 255}));
  ASSERT_TRUE(Decode(Png(2, 1, 2, {10, 0, 200, 128}), &image, &why)) << why;
  EXPECT_EQ(image.rgba, (std::vector<uint8_t>{10, 10, 10, 0, 200, 200, 200, 128}));
}

// The reproducer of a fuzz finding: stb_image passed a null pointer to memcpy on a first IDAT
// chunk of length zero, undefined behaviour that UBSan reports. The file is valid PNG.
TEST(ImageDecode, PngWithAnEmptyFirstIdatChunkDecodes) {
  const std::string png = test::WithEmptyFirstIdat(Png(2, 2, 3, kRgb2x2));
  ASSERT_FALSE(png.empty());
  Rgba8Image image;
  std::string why;
  ASSERT_TRUE(Decode(png, &image, &why)) << why;
  EXPECT_EQ(image.rgba, kRgba2x2);
}

TEST(ImageDecode, JpegDecodesCloseToItsColours) {
  // 16x16 in four flat quadrants, so the 8x8 blocks hold one colour each.
  std::vector<uint8_t> rgb(16 * 16 * 3);
  const uint8_t quadrant[4][3] = {{200, 30, 30}, {30, 200, 30}, {30, 30, 200}, {220, 220, 220}};
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 16; ++x)
      for (int c = 0; c < 3; ++c)
        rgb[(y * 16 + x) * 3 + c] = quadrant[(y / 8) * 2 + x / 8][c];
  Rgba8Image image;
  std::string why;
  ASSERT_TRUE(Decode(Jpeg(16, 16, rgb), &image, &why)) << why;
  ASSERT_EQ(image.width, 16);
  ASSERT_EQ(image.height, 16);
  int worst = 0;  // 8-bit levels
  for (int i = 0; i < 16 * 16; ++i) {
    for (int c = 0; c < 3; ++c)
      worst = std::max(worst, std::abs(image.rgba[i * 4 + c] - rgb[i * 3 + c]));
    EXPECT_EQ(image.rgba[i * 4 + 3], 255);
  }
  // Quality 100 with 4:2:0 chroma subsampling: the chroma blur at the quadrant borders stays
  // within a few levels.
  EXPECT_LE(worst, 12);
}

TEST(ImageDecode, PeekReadsTheSize) {
  const std::string png = Png(2, 2, 3, kRgb2x2);
  int width = 0, height = 0;
  std::string why;
  ASSERT_TRUE(PeekImageSize(reinterpret_cast<const uint8_t*>(png.data()), png.size(), &width,
                            &height, &why))
      << why;
  EXPECT_EQ(width, 2);
  EXPECT_EQ(height, 2);
  std::vector<uint8_t> rgb(5 * 3 * 3, 100);
  const std::string jpeg = Jpeg(5, 3, rgb);
  ASSERT_TRUE(PeekImageSize(reinterpret_cast<const uint8_t*>(jpeg.data()), jpeg.size(), &width,
                            &height, &why))
      << why;
  EXPECT_EQ(width, 5);
  EXPECT_EQ(height, 3);
}

TEST(ImageDecode, BadBytesAreRefusedWithAReason) {
  Rgba8Image image;
  std::string why;
  EXPECT_FALSE(DecodeImageRgba8(nullptr, 0, 64, &image, &why));
  EXPECT_EQ(why, "no image bytes");

  EXPECT_FALSE(Decode("GIF89a and more", &image, &why));
  EXPECT_NE(why.find("not a PNG or JPEG image"), std::string::npos) << why;

  const std::string png = Png(2, 2, 3, kRgb2x2);
  EXPECT_FALSE(Decode(png.substr(0, 20), &image, &why));  // the signature, half an IHDR
  EXPECT_NE(why.find("not a PNG or JPEG image (libpng: "), std::string::npos) << why;
  EXPECT_FALSE(Decode(png.substr(0, png.size() - 20), &image, &why));  // the pixels cut short
  EXPECT_NE(why.find("image does not decode (libpng: "), std::string::npos) << why;

  std::string bad_crc = png;
  bad_crc[png.find("IDAT") + 6] ^= 0x40;  // a byte of the compressed data
  EXPECT_FALSE(Decode(bad_crc, &image, &why));
  EXPECT_FALSE(why.empty());

  // Noise, so that the entropy-coded data, not the tables, fills most of the file.
  std::vector<uint8_t> rgb(64 * 64 * 3);
  uint32_t state = 12345;
  for (uint8_t& v : rgb) {
    state = state * 1664525u + 1013904223u;
    v = static_cast<uint8_t>(state >> 24);
  }
  const std::string jpeg = Jpeg(64, 64, rgb);
  EXPECT_FALSE(Decode(jpeg.substr(0, jpeg.size() * 3 / 4), &image, &why));
  EXPECT_NE(why.find("image does not decode (libjpeg-turbo: "), std::string::npos) << why;
  EXPECT_FALSE(Decode(jpeg.substr(0, 4), &image, &why));
  EXPECT_NE(why.find("not a PNG or JPEG image (libjpeg-turbo: "), std::string::npos) << why;
}

TEST(ImageDecode, SidesOverTheLimitAreRefusedBeforeThePixelsAreRead) {
  // A header that claims 100000 x 2 pixels, with a correct CRC, and no pixel data to back it.
  std::string png = Png(2, 2, 3, kRgb2x2);
  const size_t ihdr = png.find("IHDR");
  const uint32_t width = 100000;
  for (int i = 0; i < 4; ++i)
    png[ihdr + 4 + i] = static_cast<char>((width >> (24 - 8 * i)) & 0xff);
  const uint32_t crc = test::PngCrc(png.substr(ihdr, 4 + 13));
  for (int i = 0; i < 4; ++i)
    png[ihdr + 17 + i] = static_cast<char>((crc >> (24 - 8 * i)) & 0xff);
  Rgba8Image image;
  std::string why;
  EXPECT_FALSE(Decode(png, &image, &why, 16384));
  EXPECT_EQ(why, "100000x2 pixels, at most 16384 on a side are read");
  EXPECT_TRUE(image.rgba.empty());

  std::vector<uint8_t> rgb(40 * 8 * 3, 90);
  EXPECT_FALSE(Decode(Jpeg(40, 8, rgb), &image, &why, 32));
  EXPECT_EQ(why, "40x8 pixels, at most 32 on a side are read");
}

}  // namespace
}  // namespace howl
