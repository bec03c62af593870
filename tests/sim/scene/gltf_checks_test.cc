#include "sim/scene/gltf_checks.h"

#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "sim/scene/gltf_io.h"
#include "slam/core/image_io.h"
#include "tests/testing/expect_input_error.h"

namespace ptisim::sim {
namespace {

namespace fs = std::filesystem;
using testing::ExpectInputError;

// One triangle's positions, (0 0 0) (1 0 0) (0 1 0) as float, in base64.
constexpr char kTriangleBase64[] = "AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAA";
// A PNG whose header claims 20000x20000 grey, without its pixels.
constexpr char kHugePngBase64[] =
    "iVBORw0KGgoAAAANSUhEUgAATiAAAE4gCAAAAADGGxnlAAAAC0lEQVR4nGNggAAAAAgAAbdYc5UAAAAASUVO"
    "RK5CYII=";

// A fresh folder for this test, removed afterwards.
class GltfChecks : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() /
            ("ptisim_gltf_checks_" + std::to_string(::getpid()) + "_" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    fs::create_directories(root_ / "model");
    fs::create_directories(root_ / "outside");
  }
  void TearDown() override { fs::remove_all(root_); }

  std::string Path(const std::string& name) const { return (root_ / name).string(); }
  void Write(const std::string& name, const std::string& bytes) const {
    std::ofstream(Path(name), std::ios::binary) << bytes;
  }
  // A valid triangle buffer (36 bytes) at `name`.
  void WriteTriangleBin(const std::string& name) const {
    const float p[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    Write(name, std::string(reinterpret_cast<const char*>(p), sizeof(p)));
  }
  // model/model.gltf: one node with `node_extras` drawing a triangle from a
  // buffer at `buffer_uri`, with `images` as its images array ("" for none).
  std::string WriteModel(const std::string& buffer_uri, const std::string& images = "",
                         const std::string& node_extras = "{}") const {
    Write("model/model.gltf",
          R"({"asset": {"version": "2.0"}, "scenes": [{"nodes": [0]}],
  "nodes": [{"name": "thing", "mesh": 0, "extras": )" +
              node_extras + R"(}],
  "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
  "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3"}],
  "bufferViews": [{"buffer": 0, "byteLength": 36}],
  "buffers": [{"uri": ")" +
              buffer_uri + R"(", "byteLength": 36}])" +
              (images.empty() ? "" : ", \"images\": " + images) + "}");
    return Path("model/model.gltf");
  }
  // Imports `path` into an empty scene.
  static Scene Import(const std::string& path) {
    Scene scene;
    ImportGltf(path, GltfImportOptions(), &scene);
    return scene;
  }

  fs::path root_;
};

std::string Nested(int depth) {
  return std::string(depth, '[') + std::string(depth, ']');
}

TEST_F(GltfChecks, JsonDepthCountsBracketsOutsideStringsOnly) {
  const std::string at_limit = Nested(gltf::kMaxJsonDepth);
  gltf::CheckJsonDepth(at_limit.data(), at_limit.size(), "a.gltf");
  const std::string deeper = Nested(gltf::kMaxJsonDepth + 1);
  ExpectInputError([&] { gltf::CheckJsonDepth(deeper.data(), deeper.size(), "a.gltf"); },
                   {"a.gltf", "nest deeper than 256 levels"});
  // Brackets in strings, after an escaped quote, and a string ending in an
  // escaped backslash, do not nest.
  const std::string strings =
      R"({"s": "[[[\"{{{", "t": "\\", "u": ")" + std::string(1000, '[') + R"("})";
  gltf::CheckJsonDepth(strings.data(), strings.size(), "a.gltf");
}

TEST_F(GltfChecks, DeepJsonIsRefusedInsteadOfOverflowingTheStack) {
  // 30,000 levels in extras: tinygltf's recursive reader died of SIGSEGV.
  const std::string extras = Nested(30000);
  ExpectInputError(
      [&] {
        Import(WriteModel(
            std::string("data:application/octet-stream;base64,") + kTriangleBase64, "",
            extras));
      },
      {Path("model/model.gltf"), "nest deeper than 256 levels"});
  // The same JSON as a GLB's JSON chunk.
  std::string json = R"({"asset": {"version": "2.0"}, "extras": )" + extras + "}";
  json.resize((json.size() + 3) / 4 * 4, ' ');
  const uint32_t header[5] = {0x46546C67, 2, static_cast<uint32_t>(20 + json.size()),
                              static_cast<uint32_t>(json.size()), 0x4E4F534A};
  Write("deep.glb", std::string(reinterpret_cast<const char*>(header), 20) + json);
  ExpectInputError([&] { Import(Path("deep.glb")); },
                   {Path("deep.glb"), "nest deeper than 256 levels"});
}

TEST_F(GltfChecks, UrisInsideTheModelFolderAndDataUrisLoad) {
  WriteTriangleBin("model/tri.bin");
  fs::create_directories(Path("model/sub"));
  for (const std::string& uri : std::vector<std::string>{
           "tri.bin", "sub/../tri.bin", "./tri.bin",
           std::string("data:application/octet-stream;base64,") + kTriangleBase64}) {
    SCOPED_TRACE(uri);
    EXPECT_EQ(Import(WriteModel(uri)).meshes.size(), 1u);
  }
}

TEST_F(GltfChecks, UrisLeavingTheModelFolderAreRefused) {
  // A valid buffer outside: it loaded before, as did /etc/passwd's bytes.
  WriteTriangleBin("outside/tri.bin");
  fs::create_symlink(Path("outside/tri.bin"), Path("model/link.bin"));
  for (const std::string uri :
       {"../outside/tri.bin", "%2e%2e/outside/tri.bin", "sub/../../outside/tri.bin",
        "link.bin", "../../../../../../../../etc/passwd"}) {
    SCOPED_TRACE(uri);
    ExpectInputError([&] { Import(WriteModel(uri)); },
                     {Path("model/model.gltf"), "field 'buffers[0].uri'",
                      "outside the model's folder"});
  }
  ExpectInputError([&] { Import(WriteModel(Path("outside/tri.bin"))); },
                   {"field 'buffers[0].uri'", "absolute path"});
  WriteTriangleBin("model/tri.bin");
  ExpectInputError(
      [&] { Import(WriteModel("tri.bin", R"([{"uri": "../outside/tex.png"}])")); },
      {"field 'images[0].uri'", "outside the model's folder"});
}

TEST_F(GltfChecks, TheWorkingFolderIsNotSearched) {
  // tinygltf looks for a file missing next to the model in the working
  // folder too; that one is outside the model's folder and stays unread.
  WriteTriangleBin("only_here.bin");
  const fs::path cwd = fs::current_path();
  fs::current_path(root_);
  const std::string model = WriteModel("only_here.bin");
  ExpectInputError([&] { Import(model); }, {model, "only_here.bin"});
  fs::current_path(cwd);
}

TEST_F(GltfChecks, ImageHeadersGiveTheSizeBeforeDecoding) {
  slam::WriteImage(Path("deep.png"), cv::Mat(5, 7, CV_16UC1, cv::Scalar(1)));
  std::ifstream in(Path("deep.png"), std::ios::binary);
  const std::vector<unsigned char> png{std::istreambuf_iterator<char>(in), {}};
  const auto deep = gltf::ReadImageHeader(png.data(), png.size());
  ASSERT_TRUE(deep.has_value());
  EXPECT_EQ(deep->width, 7u);
  EXPECT_EQ(deep->height, 5u);
  EXPECT_EQ(deep->bytes_per_sample, 2);
  // SOI, an APP0 segment, then SOF0: 8-bit, 48 rows, 64 columns.
  const unsigned char jpeg[] = {0xFF, 0xD8, 0xFF, 0xE0, 0x00, 0x04, 0x4A, 0x46, 0xFF,
                                0xC0, 0x00, 0x11, 0x08, 0x00, 0x30, 0x00, 0x40, 0x03};
  const auto j = gltf::ReadImageHeader(jpeg, sizeof(jpeg));
  ASSERT_TRUE(j.has_value());
  EXPECT_EQ(j->width, 64u);
  EXPECT_EQ(j->height, 48u);
  EXPECT_EQ(j->bytes_per_sample, 1);
  EXPECT_FALSE(gltf::ReadImageHeader(jpeg, 9).has_value());  // cut before SOF
  const unsigned char bmp[] = {'B', 'M', 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
                               0,   0,   0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
  EXPECT_FALSE(gltf::ReadImageHeader(bmp, sizeof(bmp)).has_value());
}

TEST_F(GltfChecks, TextureRefusalBoundsSidesAndTheScenesTotal) {
  uint64_t bytes = 0;
  EXPECT_EQ(gltf::TextureRefusal(gltf::ImageHeader{8192, 8192, 1}, &bytes), "");
  EXPECT_EQ(bytes, uint64_t{8192} * 8192 * 11);
  EXPECT_NE(gltf::TextureRefusal(gltf::ImageHeader{8193, 16, 1}, &bytes)
                .find("8193x16 pixels; textures may have at most 8192 pixels a side"),
            std::string::npos);
  EXPECT_EQ(gltf::TextureRefusal(gltf::ImageHeader{8192, 8192, 1}, &bytes), "");
  // The third 8192x8192 texture takes the scene past 2 GiB.
  EXPECT_NE(gltf::TextureRefusal(gltf::ImageHeader{8192, 8192, 1}, &bytes)
                .find("at most 2048 MiB"),
            std::string::npos);
  EXPECT_NE(gltf::TextureRefusal(std::nullopt, &bytes).find("not a PNG or JPEG"),
            std::string::npos);
}

TEST_F(GltfChecks, A20000PixelTextureIsRefusedFromItsHeader) {
  WriteTriangleBin("model/tri.bin");
  const std::string images =
      std::string(R"([{"uri": "data:image/png;base64,)") + kHugePngBase64 + R"("}])";
  ExpectInputError([&] { Import(WriteModel("tri.bin", images)); },
                   {"field 'images[0]'", "20000x20000 pixels", "at most 8192"});
}

TEST_F(GltfChecks, APngChunkLongerThanTheFileIsRefusedBeforeDecoding) {
  // The fuzzer's finding: a 4.4 KB GLB whose 8x8 PNG has an IDAT chunk
  // claiming 1.85 GB made stb_image reserve that much before reading it.
  slam::WriteImage(Path("model/tex.png"), cv::Mat(8, 8, CV_8UC1, cv::Scalar(7)));
  std::ifstream in(Path("model/tex.png"), std::ios::binary);
  std::vector<unsigned char> png{std::istreambuf_iterator<char>(in), {}};
  EXPECT_EQ(gltf::PngChunkRefusal(png.data(), png.size()), "");
  const std::string text(png.begin(), png.end());
  ASSERT_NE(text.find("IDAT"), std::string::npos);
  const size_t idat = text.find("IDAT") - 4;                // the chunk's length field
  const unsigned char claim[4] = {0x6E, 0x74, 0x22, 0x18};  // 1,853,104,664
  std::memcpy(png.data() + idat, claim, 4);
  const std::string refusal = gltf::PngChunkRefusal(png.data(), png.size());
  EXPECT_NE(refusal.find("PNG chunk 'IDAT' at byte " + std::to_string(idat) +
                         " claims 1853104664 bytes"),
            std::string::npos)
      << refusal;
  // Cut anywhere inside a chunk, the image is refused too.
  std::vector<unsigned char> cut(png.begin(), png.begin() + 40);
  EXPECT_NE(gltf::PngChunkRefusal(cut.data(), cut.size()), "");
  // Through the importer: the field and the reason, no allocation.
  Write("model/tex.png", std::string(png.begin(), png.end()));
  WriteTriangleBin("model/tri.bin");
  ExpectInputError([&] { Import(WriteModel("tri.bin", R"([{"uri": "tex.png"}])")); },
                   {"field 'images[0]'", "truncated or corrupt"});
}

TEST_F(GltfChecks, InstanceIdsMustFitSixteenBits) {
  WriteTriangleBin("model/tri.bin");
  EXPECT_EQ(Import(WriteModel("tri.bin", "", R"({"ptisim_instance": 65535})"))
                .meshes[0]
                .instance_id,
            65535u);
  ExpectInputError(
      [&] { Import(WriteModel("tri.bin", "", R"({"ptisim_instance": 65536})")); },
      {"field 'nodes[0].extras.ptisim_instance'", "[0, 65535]"});
  // A new id after the scene's 65535th: wrapped to 0 in the 16-bit masks before.
  Scene scene;
  scene.meshes.emplace_back().instance_id = kMaxInstanceId;
  ExpectInputError(
      [&] { ImportGltf(WriteModel("tri.bin"), GltfImportOptions(), &scene); },
      {"field 'nodes[0]'", "more than 65535 instance ids"});
  EXPECT_EQ(scene.meshes.size(), 1u);
}

TEST_F(GltfChecks, TrianglesBeyondTheSceneBudgetAreRefused) {
  WriteTriangleBin("model/tri.bin");
  Scene scene;
  scene.meshes.emplace_back().triangles.resize(kMaxSceneTriangles);
  ExpectInputError(
      [&] { ImportGltf(WriteModel("tri.bin"), GltfImportOptions(), &scene); },
      {"field 'meshes[0].primitives[0]'", "at most 10000000"});
}

}  // namespace
}  // namespace ptisim::sim
