// Vertex-cache layouts byte for byte: a 3-vertex, 2-frame cache against hand-written bytes for
// PC2 (little-endian) and MDD (big-endian); NPY header and data; OBJ text; atomic output.
#include "cache/cache_writer.h"

#include <cstring>

#include <gtest/gtest.h>

#include "core/error.h"
#include "support/temp_dir.h"

namespace skinbake {
namespace {

const std::vector<glm::vec3> kFrame0 = {{1, 2, 3}, {-1, 0, 0.5f}, {0, 0, 0}};
const std::vector<glm::vec3> kFrame1 = {{2, 2, 3}, {-1, 1, 0.5f}, {0, 0, -2}};

CacheLayout three_vertices() {
  CacheLayout layout;
  layout.vertices = 3;
  layout.first_frame = 10;
  layout.frame_count = 2;
  layout.fps = 25.0;
  layout.meshes.push_back({"tri", 0, 3, {0, 1, 2}, {}});
  return layout;
}

void write(CacheFormat format, const std::filesystem::path& path,
           CacheLayout layout = three_vertices()) {
  auto writer = open_cache_writer(format, path, layout);
  writer->write_frame(10, 0.4, kFrame0, {});
  writer->write_frame(11, 0.44, kFrame1, {});
  writer->finish();
}

// IEEE-754 single bits, written out by hand.
std::string le(std::initializer_list<unsigned> bytes) {
  return std::string(bytes.begin(), bytes.end());
}

TEST(CacheWriter, Pc2BytesMatchTheLayout) {
  test::TempDir dir;
  write(CacheFormat::kPc2, dir / "c.pc2");
  std::string expected("POINTCACHE2\0", 12);
  expected += le({1, 0, 0, 0});                                         // version 1
  expected += le({3, 0, 0, 0});                                         // 3 points
  expected += le({0x00, 0x00, 0x20, 0x41});                             // start frame 10.0f
  expected += le({0x00, 0x00, 0x80, 0x3f});                             // sample rate 1.0f
  expected += le({2, 0, 0, 0});                                         // 2 samples
  expected += le({0, 0, 0x80, 0x3f, 0, 0, 0, 0x40, 0, 0, 0x40, 0x40});  // (1, 2, 3)
  expected += le({0, 0, 0x80, 0xbf, 0, 0, 0, 0, 0, 0, 0, 0x3f});        // (-1, 0, 0.5)
  expected += std::string(12, '\0');                                    // (0, 0, 0)
  expected += le({0, 0, 0, 0x40, 0, 0, 0, 0x40, 0, 0, 0x40, 0x40});     // (2, 2, 3)
  expected += le({0, 0, 0x80, 0xbf, 0, 0, 0x80, 0x3f, 0, 0, 0, 0x3f});  // (-1, 1, 0.5)
  expected += le({0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0xc0});              // (0, 0, -2)
  EXPECT_EQ(test::read_file(dir / "c.pc2"), expected);
}

TEST(CacheWriter, MddBytesMatchTheLayout) {
  test::TempDir dir;
  write(CacheFormat::kMdd, dir / "c.mdd");
  std::string expected;
  expected += le({0, 0, 0, 2});              // 2 frames, big-endian
  expected += le({0, 0, 0, 3});              // 3 points
  expected += le({0x3e, 0xcc, 0xcc, 0xcd});  // frame 10 / 25 fps = 0.4f
  expected += le({0x3e, 0xe1, 0x47, 0xae});  // frame 11 / 25 fps = 0.44f
  expected += le({0x3f, 0x80, 0, 0, 0x40, 0, 0, 0, 0x40, 0x40, 0, 0});
  expected += le({0xbf, 0x80, 0, 0, 0, 0, 0, 0, 0x3f, 0, 0, 0});
  expected += std::string(12, '\0');
  expected += le({0x40, 0, 0, 0, 0x40, 0, 0, 0, 0x40, 0x40, 0, 0});
  expected += le({0xbf, 0x80, 0, 0, 0x3f, 0x80, 0, 0, 0x3f, 0, 0, 0});
  expected += le({0, 0, 0, 0, 0, 0, 0, 0, 0xc0, 0, 0, 0});
  EXPECT_EQ(test::read_file(dir / "c.mdd"), expected);
}

TEST(CacheWriter, NpyHasANumpyHeaderAndLittleEndianData) {
  test::TempDir dir;
  CacheLayout layout = three_vertices();
  layout.normals = true;
  auto writer = open_cache_writer(CacheFormat::kNpy, dir / "c.npy", layout);
  writer->write_frame(10, 0.4, kFrame0, kFrame1);
  writer->write_frame(11, 0.44, kFrame1, kFrame0);
  writer->finish();
  const std::string npy = test::read_file(dir / "c.npy");
  ASSERT_GE(npy.size(), 10u);
  EXPECT_EQ(npy.substr(0, 8), std::string("\x93NUMPY\x01\x00", 8));
  const size_t header_length =
      static_cast<unsigned char>(npy[8]) | (static_cast<unsigned char>(npy[9]) << 8);
  EXPECT_EQ((10 + header_length) % 64, 0u);  // data aligned as NumPy writes it
  const std::string header = npy.substr(10, header_length);
  EXPECT_EQ(header.rfind("{'descr': '<f4', 'fortran_order': False, 'shape': (2, 3, 3), }", 0), 0u)
      << header;
  EXPECT_EQ(header.back(), '\n');
  ASSERT_EQ(npy.size(), 10 + header_length + 2 * 3 * 3 * 4);
  float values[18];
  std::memcpy(values, npy.data() + 10 + header_length, sizeof(values));
  EXPECT_EQ(values[0], 1.0f);
  EXPECT_EQ(values[5], 0.5f);
  EXPECT_EQ(values[9], 2.0f);
  EXPECT_EQ(values[17], -2.0f);
  const std::string normals = test::read_file(dir / "c_normals.npy");  // the second array
  std::memcpy(values, normals.data() + 10 + header_length, sizeof(values));
  EXPECT_EQ(values[0], 2.0f);
  EXPECT_EQ(values[9], 1.0f);
}

TEST(CacheWriter, ObjSequenceHasOneFilePerFrameWithFaces) {
  test::TempDir dir;
  CacheLayout layout = three_vertices();
  layout.meshes[0].uvs = {{0, 0}, {1, 0}, {0, 0.25f}};
  write(CacheFormat::kObj, dir / "seq.obj", layout);
  const std::string obj = test::read_file(dir / "seq_0011.obj");
  EXPECT_NE(obj.find("o tri\n"), std::string::npos) << obj;
  EXPECT_NE(obj.find("v 2 2 3\nv -1 1 0.5\nv 0 0 -2\n"), std::string::npos) << obj;
  EXPECT_NE(obj.find("vt 0 0.75\n"), std::string::npos) << obj;  // OBJ's V is flipped from glTF's
  EXPECT_NE(obj.find("f 1/1 2/2 3/3\n"), std::string::npos) << obj;
  EXPECT_TRUE(std::filesystem::exists(dir / "seq_0010.obj"));
  EXPECT_FALSE(std::filesystem::exists(dir / "seq.obj"));
}

TEST(CacheWriter, NothingCompleteLookingRemainsWithoutFinish) {
  test::TempDir dir;
  {
    auto writer = open_cache_writer(CacheFormat::kPc2, dir / "c.pc2", three_vertices());
    writer->write_frame(10, 0.4, kFrame0, {});
  }  // abandoned: no finish()
  EXPECT_TRUE(std::filesystem::is_empty(dir.path()));
  EXPECT_THROW(open_cache_writer(CacheFormat::kPc2, dir / "missing/dir/c.pc2", three_vertices()),
               OutputError);
}

TEST(CacheWriter, FormatsFromNamesAndExtensions) {
  EXPECT_EQ(cache_format_of("a/b.PC2"), CacheFormat::kPc2);
  EXPECT_EQ(cache_format_of("x.mdd"), CacheFormat::kMdd);
  EXPECT_EQ(cache_format_of("x.npy"), CacheFormat::kNpy);
  EXPECT_EQ(cache_format_of("x.obj"), CacheFormat::kObj);
  EXPECT_THROW(cache_format_of("x.abc"), InputError);
  EXPECT_THROW(parse_cache_format("alembic"), InputError);
}

}  // namespace
}  // namespace skinbake
