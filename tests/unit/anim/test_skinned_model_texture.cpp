// The skinned-model loader's base colour: TEXCOORD_0, COLOR_0, material factors and textures
// (buffer-view, data-URI and external images, .gltf and .glb) of the committed quadruped, and
// refusals of bad ones that name the file and the problem.
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "common/anim/skinned_model.hpp"
#include "tests/support/png_chunks.hpp"

namespace howl {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const std::string kChars = std::string(HOWL_SOURCE_DIR) + "/assets/characters/";
constexpr int kFurSide = 128;  // pixels, the quadruped generator's texture

std::string ReadFile(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
}

void WriteFile(const fs::path& p, const std::string& data) {
  std::ofstream f(p, std::ios::binary);
  f << data;
}

std::string Base64(const std::string& bytes) {
  static const char kDigits[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const uint32_t v =
        (uint8_t(bytes[i]) << 16) | (uint8_t(bytes[i + 1]) << 8) | uint8_t(bytes[i + 2]);
    for (int k = 3; k >= 0; --k)
      out += kDigits[(v >> (6 * k)) & 63];
  }
  if (i + 1 == bytes.size()) {
    const uint32_t v = uint8_t(bytes[i]) << 16;
    out += std::string{kDigits[v >> 18], kDigits[(v >> 12) & 63], '=', '='};
  } else if (i + 2 == bytes.size()) {
    const uint32_t v = (uint8_t(bytes[i]) << 16) | (uint8_t(bytes[i + 1]) << 8);
    out += std::string{kDigits[v >> 18], kDigits[(v >> 12) & 63], kDigits[(v >> 6) & 63], '='};
  }
  return out;
}

// A scratch folder holding edited copies of the committed quadruped (its .bin beside them).
class QuadrupedCopy : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("howl-anim-texture-" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + "-" +
            std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    fs::copy_file(kChars + "quadruped.bin", dir_ / "quadruped.bin");
    gltf_ = json::parse(ReadFile(kChars + "quadruped.gltf"));
  }
  void TearDown() override { fs::remove_all(dir_); }

  // The committed PNG of the fur texture, as the .bin holds it.
  std::string FurPng() const {
    const json& view = gltf_["bufferViews"][gltf_["images"][0]["bufferView"].get<int>()];
    return ReadFile(kChars + "quadruped.bin")
        .substr(view.value("byteOffset", size_t{0}), view["byteLength"].get<size_t>());
  }
  std::string Write(const json& gltf, const std::string& name = "model.gltf") const {
    const fs::path path = dir_ / name;
    WriteFile(path, gltf.dump(1));
    return path.string();
  }
  // Loads `gltf`, expects a refusal and returns its message.
  std::string Refusal(const json& gltf) const {
    const std::string path = Write(gltf);
    SkinnedModel model;
    std::string error;
    EXPECT_FALSE(LoadSkinnedModel(path, &model, &error));
    EXPECT_EQ(error.rfind(path + ": ", 0), 0u) << "does not name the file: " << error;
    return error;
  }
  json& Coat() { return gltf_["materials"][0]["pbrMetallicRoughness"]; }
  json& Attributes(int primitive) {
    return gltf_["meshes"][0]["primitives"][primitive]["attributes"];
  }

  fs::path dir_;
  json gltf_;
};

TEST(SkinnedModelTexture, QuadrupedHasUvsColoursAndAStripedTexture) {
  SkinnedModel model;
  std::string error;
  ASSERT_TRUE(LoadSkinnedModel(kChars + "quadruped.gltf", &model, &error)) << error;
  const SkinnedMesh& m = model.mesh;
  ASSERT_FALSE(m.positions.empty());
  ASSERT_EQ(m.uvs.size(), m.positions.size());
  ASSERT_EQ(m.colors.size(), m.positions.size());
  for (const glm::vec2& uv : m.uvs) {
    EXPECT_GE(uv.x, -0.05f);
    EXPECT_LE(uv.x, 1.05f);
    EXPECT_GE(uv.y, -0.05f);
    EXPECT_LE(uv.y, 1.05f);
  }
  // COLOR_0 (normalized bytes): in [0, 1], opaque, darker on the back than on the legs.
  float darkest = 1.0f, lightest = 0.0f;
  for (const glm::vec4& c : m.colors) {
    for (int k = 0; k < 4; ++k) {
      EXPECT_GE(c[k], 0.0f);
      EXPECT_LE(c[k], 1.0f);
    }
    EXPECT_EQ(c.w, 1.0f);
    darkest = std::min(darkest, c.x);
    lightest = std::max(lightest, c.x);
  }
  EXPECT_LT(darkest, 0.8f);
  EXPECT_EQ(lightest, 1.0f);

  ASSERT_EQ(m.primitives.size(), 2u);
  const SkinnedPrimitive& coat = m.primitives[0];
  const SkinnedPrimitive& paws = m.primitives[1];
  EXPECT_EQ(coat.texture, 0);
  EXPECT_EQ(coat.base_color, glm::vec4(1.0f));
  EXPECT_EQ(paws.texture, -1);
  EXPECT_NEAR(paws.base_color.x, 0.12f, 1e-6f);

  ASSERT_EQ(m.textures.size(), 1u);
  const SkinnedTexture& fur = m.textures[0];
  EXPECT_EQ(fur.width, kFurSide);
  EXPECT_EQ(fur.height, kFurSide);
  ASSERT_EQ(fur.rgba.size(), size_t{kFurSide} * kFurSide * 4);
  EXPECT_EQ(fur.wrap_s, 10497);
  EXPECT_EQ(fur.wrap_t, 10497);
  // Stripes: dark and light texels, many shades of each; the RGB PNG decodes as opaque.
  std::set<uint32_t> shades;
  int dark = 0;
  for (size_t i = 0; i < fur.rgba.size(); i += 4) {
    EXPECT_EQ(fur.rgba[i + 3], 255);
    shades.insert(fur.rgba[i] | (fur.rgba[i + 1] << 8) | (fur.rgba[i + 2] << 16));
    if (fur.rgba[i] < 100) ++dark;
  }
  EXPECT_GT(shades.size(), 20u);
  const int texels = kFurSide * kFurSide;
  EXPECT_GT(dark, texels / 8);
  EXPECT_LT(dark, texels / 2);
}

TEST(SkinnedModelTexture, WolfHasNoTextureAndWhiteVertexColours) {
  SkinnedModel model;
  std::string error;
  ASSERT_TRUE(LoadSkinnedModel(kChars + "wolf.gltf", &model, &error)) << error;
  EXPECT_TRUE(model.mesh.textures.empty());
  EXPECT_EQ(model.mesh.uvs.size(), model.mesh.positions.size());
  ASSERT_EQ(model.mesh.colors.size(), model.mesh.positions.size());
  for (const glm::vec4& c : model.mesh.colors)
    EXPECT_EQ(c, glm::vec4(1.0f));
  std::set<float> reds;
  for (const SkinnedPrimitive& p : model.mesh.primitives) {
    EXPECT_EQ(p.texture, -1);
    reds.insert(p.base_color.x);
  }
  EXPECT_GT(reds.size(), 1u);  // per-primitive base colours
}

TEST_F(QuadrupedCopy, ExternalAndDataUriImagesDecodeToTheSameTexels) {
  SkinnedModel committed;
  std::string error;
  ASSERT_TRUE(LoadSkinnedModel(kChars + "quadruped.gltf", &committed, &error)) << error;
  const std::string png = FurPng();
  ASSERT_EQ(png.substr(1, 3), "PNG");

  WriteFile(dir_ / "fur texture.png", png);
  json external = gltf_;
  external["images"][0] = json{{"uri", "fur%20texture.png"}};
  SkinnedModel a;
  ASSERT_TRUE(LoadSkinnedModel(Write(external), &a, &error)) << error;
  ASSERT_EQ(a.mesh.textures.size(), 1u);
  EXPECT_TRUE(a.mesh.textures[0].rgba == committed.mesh.textures[0].rgba);

  json data_uri = gltf_;
  data_uri["images"][0] = json{{"uri", "data:image/png;base64," + Base64(png)}};
  SkinnedModel b;
  ASSERT_TRUE(LoadSkinnedModel(Write(data_uri), &b, &error)) << error;
  ASSERT_EQ(b.mesh.textures.size(), 1u);
  EXPECT_TRUE(b.mesh.textures[0].rgba == committed.mesh.textures[0].rgba);
}

// A PNG whose first IDAT chunk is empty is valid and holds the same pixels. It reached undefined
// behaviour in the earlier stb_image decoder (a null pointer passed to memcpy), as found by
// fuzz_skinned_model; tests/fuzz/corpus/fuzz_skinned_model/textured-empty-idat.glb keeps it
// covered.
TEST_F(QuadrupedCopy, APngWithAnEmptyFirstIdatChunkDecodesToTheSameTexels) {
  SkinnedModel committed;
  std::string error;
  ASSERT_TRUE(LoadSkinnedModel(kChars + "quadruped.gltf", &committed, &error)) << error;
  const std::string png = test::WithEmptyFirstIdat(FurPng());
  ASSERT_FALSE(png.empty());
  ASSERT_EQ(png.size(), FurPng().size() + 12);  // the empty chunk: length, type and CRC
  json data_uri = gltf_;
  data_uri["images"][0] = json{{"uri", "data:image/png;base64," + Base64(png)}};
  SkinnedModel model;
  ASSERT_TRUE(LoadSkinnedModel(Write(data_uri), &model, &error)) << error;
  ASSERT_EQ(model.mesh.textures.size(), 1u);
  EXPECT_TRUE(model.mesh.textures[0].rgba == committed.mesh.textures[0].rgba);
}

TEST_F(QuadrupedCopy, GlbWithABufferViewImageLoads) {
  // The JSON without the buffer's uri, then the .bin as the binary chunk.
  json glb_json = gltf_;
  glb_json["buffers"][0].erase("uri");
  std::string text = glb_json.dump();
  while (text.size() % 4)
    text += ' ';
  std::string bin = ReadFile(dir_ / "quadruped.bin");
  while (bin.size() % 4)
    bin += '\0';
  auto u32 = [](uint32_t v) { return std::string(reinterpret_cast<const char*>(&v), 4); };
  const uint32_t total = 12 + 8 + text.size() + 8 + bin.size();
  const std::string glb = "glTF" + u32(2) + u32(total) + u32(text.size()) + "JSON" + text +
                          u32(bin.size()) + std::string("BIN\0", 4) + bin;
  const fs::path path = dir_ / "quadruped.glb";
  WriteFile(path, glb);
  SkinnedModel model;
  std::string error;
  ASSERT_TRUE(LoadSkinnedModel(path.string(), &model, &error)) << error;
  ASSERT_EQ(model.mesh.textures.size(), 1u);
  EXPECT_EQ(model.mesh.textures[0].width, kFurSide);
  EXPECT_EQ(model.mesh.primitives[0].texture, 0);
}

TEST_F(QuadrupedCopy, ShortUvsAndFloatRgbColoursAreRead) {
  // An extra buffer gives the paws TEXCOORD_0 as normalized unsigned shorts and COLOR_0 as float
  // RGB; both read back as written.
  const int paws_count = gltf_["accessors"][Attributes(1)["POSITION"].get<int>()]["count"];
  std::string extra;
  for (int v = 0; v < paws_count; ++v) {
    const uint16_t uv[2] = {static_cast<uint16_t>(v * 7), 65535};
    extra.append(reinterpret_cast<const char*>(uv), sizeof uv);
  }
  const size_t colour_offset = extra.size();
  for (int v = 0; v < paws_count; ++v) {
    const float rgb[3] = {0.25f, 0.5f, v % 2 ? 1.0f : 0.0f};
    extra.append(reinterpret_cast<const char*>(rgb), sizeof rgb);
  }
  WriteFile(dir_ / "extra.bin", extra);
  gltf_["buffers"].push_back(json{{"byteLength", extra.size()}, {"uri", "extra.bin"}});
  const int buffer = static_cast<int>(gltf_["buffers"].size()) - 1;
  const int views = static_cast<int>(gltf_["bufferViews"].size());
  gltf_["bufferViews"].push_back(
      json{{"buffer", buffer}, {"byteOffset", 0}, {"byteLength", colour_offset}});
  gltf_["bufferViews"].push_back(json{{"buffer", buffer},
                                      {"byteOffset", colour_offset},
                                      {"byteLength", extra.size() - colour_offset}});
  const int accessors = static_cast<int>(gltf_["accessors"].size());
  gltf_["accessors"].push_back(json{{"bufferView", views},
                                    {"componentType", 5123},
                                    {"normalized", true},
                                    {"count", paws_count},
                                    {"type", "VEC2"}});
  gltf_["accessors"].push_back(json{
      {"bufferView", views + 1}, {"componentType", 5126}, {"count", paws_count}, {"type", "VEC3"}});
  Attributes(1)["TEXCOORD_0"] = accessors;
  Attributes(1)["COLOR_0"] = accessors + 1;
  SkinnedModel model;
  std::string error;
  ASSERT_TRUE(LoadSkinnedModel(Write(gltf_), &model, &error)) << error;
  const SkinnedPrimitive& paws = model.mesh.primitives[1];
  const uint32_t first_vertex = model.mesh.indices[paws.first_index];
  ASSERT_EQ(first_vertex + paws_count, model.mesh.positions.size());
  for (int v = 0; v < paws_count; ++v) {
    const glm::vec2 uv = model.mesh.uvs[first_vertex + v];
    EXPECT_FLOAT_EQ(uv.x, static_cast<float>(v * 7) / 65535.0f);
    EXPECT_FLOAT_EQ(uv.y, 1.0f);
    EXPECT_EQ(model.mesh.colors[first_vertex + v], glm::vec4(0.25f, 0.5f, v % 2 ? 1.0f : 0.0f, 1));
  }
}

TEST_F(QuadrupedCopy, TextureAndMaterialIndicesOutOfRangeAreRefused) {
  json bad_texture = gltf_;
  bad_texture["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"]["index"] = 7;
  EXPECT_NE(Refusal(bad_texture).find("texture 7 does not exist"), std::string::npos);

  json huge = gltf_;
  huge["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"]["index"] = 1 << 30;
  EXPECT_NE(Refusal(huge).find("does not exist"), std::string::npos);

  json bad_source = gltf_;
  bad_source["textures"][0]["source"] = 3;
  EXPECT_NE(Refusal(bad_source).find("names image 3"), std::string::npos);

  json bad_sampler = gltf_;
  bad_sampler["textures"][0]["sampler"] = 2;
  EXPECT_NE(Refusal(bad_sampler).find("names sampler 2"), std::string::npos);

  json bad_wrap = gltf_;
  bad_wrap["samplers"][0]["wrapS"] = 1234;
  EXPECT_NE(Refusal(bad_wrap).find("unknown wrap mode"), std::string::npos);

  json bad_material = gltf_;
  bad_material["meshes"][0]["primitives"][1]["material"] = 9;
  EXPECT_NE(Refusal(bad_material).find("material 9"), std::string::npos);

  json bad_set = gltf_;
  bad_set["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"]["texCoord"] = 1;
  EXPECT_NE(Refusal(bad_set).find("no TEXCOORD_1"), std::string::npos);
}

TEST_F(QuadrupedCopy, ImagesThatDoNotDecodeAreRefused) {
  // A buffer view holding index data, not an image.
  json indices = gltf_;
  indices["images"][0]["bufferView"] =
      gltf_["accessors"][gltf_["meshes"][0]["primitives"][0]["indices"].get<int>()]["bufferView"];
  EXPECT_NE(Refusal(indices).find("image 0: not a PNG or JPEG image"), std::string::npos);

  json garbage_uri = gltf_;
  garbage_uri["images"][0] =
      json{{"uri", "data:image/png;base64," + Base64("this is not a picture at all")}};
  EXPECT_NE(Refusal(garbage_uri).find("image 0: not a PNG or JPEG image"), std::string::npos);

  // A PNG cut short: the header parses, the pixels do not.
  const std::string png = FurPng();
  json cut = gltf_;
  cut["images"][0] =
      json{{"uri", "data:image/png;base64," + Base64(png.substr(0, png.size() / 2))}};
  EXPECT_NE(Refusal(cut).find("image 0: image does not decode"), std::string::npos);

  json outside = gltf_;
  const int view = gltf_["images"][0]["bufferView"];
  outside["bufferViews"][view]["byteLength"] = 1 << 28;
  EXPECT_NE(Refusal(outside).find("lies outside its buffer"), std::string::npos);

  json missing_view = gltf_;
  missing_view["images"][0]["bufferView"] = 999;
  EXPECT_NE(Refusal(missing_view).find("999"), std::string::npos);

  json missing_file = gltf_;
  missing_file["images"][0] = json{{"uri", "no-such-fur.png"}};
  EXPECT_NE(
      Refusal(missing_file).find("image 0 ('no-such-fur.png') of texture 0 could not be read"),
      std::string::npos);
}

TEST_F(QuadrupedCopy, UvAndColourAccessorsOfTheWrongShapeAreRefused) {
  // Primitive 1's TEXCOORD_0 has its own vertex count, not primitive 0's.
  json uv_count = gltf_;
  uv_count["meshes"][0]["primitives"][0]["attributes"]["TEXCOORD_0"] = Attributes(1)["TEXCOORD_0"];
  EXPECT_NE(Refusal(uv_count).find("TEXCOORD_0 holds"), std::string::npos);

  json colour_count = gltf_;
  colour_count["meshes"][0]["primitives"][0]["attributes"]["COLOR_0"] = Attributes(1)["COLOR_0"];
  EXPECT_NE(Refusal(colour_count).find("COLOR_0 holds"), std::string::npos);

  json uv_vec3 = gltf_;
  uv_vec3["meshes"][0]["primitives"][0]["attributes"]["TEXCOORD_0"] = Attributes(0)["POSITION"];
  EXPECT_NE(Refusal(uv_vec3).find("TEXCOORD_0 must be a VEC2"), std::string::npos);

  // JOINTS_0: unsigned shorts that are not normalized.
  json colour_ints = gltf_;
  colour_ints["meshes"][0]["primitives"][0]["attributes"]["COLOR_0"] = Attributes(0)["JOINTS_0"];
  EXPECT_NE(Refusal(colour_ints).find("COLOR_0 must be a VEC3 or VEC4"), std::string::npos);

  json colour_vec2 = gltf_;
  colour_vec2["meshes"][0]["primitives"][0]["attributes"]["COLOR_0"] = Attributes(0)["TEXCOORD_0"];
  EXPECT_NE(Refusal(colour_vec2).find("COLOR_0 must be a VEC3 or VEC4"), std::string::npos);

  json no_uvs = gltf_;
  no_uvs["meshes"][0]["primitives"][0]["attributes"].erase("TEXCOORD_0");
  EXPECT_NE(Refusal(no_uvs).find("has a base colour texture but no TEXCOORD_0"), std::string::npos);

  json uv_past_end = gltf_;
  const int uv_accessor = Attributes(0)["TEXCOORD_0"];
  uv_past_end["accessors"][uv_accessor]["byteOffset"] = 1 << 20;
  EXPECT_NE(Refusal(uv_past_end).find("reads past its buffer"), std::string::npos);
}

}  // namespace
}  // namespace howl
