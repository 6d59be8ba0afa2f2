// Accessor reading on in-memory models: component conversions, strides and every bounds check.
#include "import/gltf_accessor.h"

#include <gtest/gtest.h>
#include <tiny_gltf.h>

#include "core/error.h"
#include "gltf_builder.h"

namespace skinbake::gltf {
namespace {

using authoring::GltfBuilder;

const std::string kSource = "mem.gltf";

TEST(GltfAccessor, NormalizedIntegersConvertPerTheSpec) {
  GltfBuilder b;
  const std::vector<std::int8_t> s8 = {127, -127, -128, 0};
  const std::vector<std::int16_t> s16 = {32767, -32768, 16384, 0};
  const std::vector<std::uint16_t> u16 = {65535, 0, 32768, 1};
  const int a8 =
      b.add_accessor(s8.data(), 4, 1, TINYGLTF_COMPONENT_TYPE_BYTE, TINYGLTF_TYPE_VEC4, true);
  const int a16 =
      b.add_accessor(s16.data(), 8, 1, TINYGLTF_COMPONENT_TYPE_SHORT, TINYGLTF_TYPE_VEC4, true);
  const int au16 = b.add_accessor(u16.data(), 8, 1, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT,
                                  TINYGLTF_TYPE_VEC4, true);
  FloatData d = read_floats({b.model, kSource, a8, "s8"}, 4);
  EXPECT_FLOAT_EQ(d.values[0], 1.0f);
  EXPECT_FLOAT_EQ(d.values[1], -1.0f);
  EXPECT_FLOAT_EQ(d.values[2], -1.0f);  // -128 clamps to -1
  d = read_floats({b.model, kSource, a16, "s16"}, 4);
  EXPECT_FLOAT_EQ(d.values[1], -1.0f);
  EXPECT_FLOAT_EQ(d.values[2], 16384 / 32767.0f);
  d = read_floats({b.model, kSource, au16, "u16"}, 4);
  EXPECT_FLOAT_EQ(d.values[2], 32768 / 65535.0f);
  // Non-normalized integers are not floats.
  b.model.accessors[au16].normalized = false;
  EXPECT_THROW(read_floats({b.model, kSource, au16, "u16"}, 4), InputError);
  EXPECT_EQ(read_uints({b.model, kSource, au16, "u16"}, 4).values[2], 32768u);
}

TEST(GltfAccessor, TypeAndIndexAreChecked) {
  GltfBuilder b;
  const int a = b.add_vec3({{1, 2, 3}});
  EXPECT_THROW(read_floats({b.model, kSource, a, "x"}, 4), InputError);
  EXPECT_THROW(read_floats({b.model, kSource, 7, "x"}, 3), InputError);
  EXPECT_THROW(read_floats({b.model, kSource, -1, "x"}, 3), InputError);
  EXPECT_THROW(read_uints({b.model, kSource, a, "x"}, 3),
               InputError);  // float data are not indices
}

TEST(GltfAccessor, StrideAndOffsetsAreBoundsChecked) {
  GltfBuilder b;
  const std::vector<float> data(12, 1.0f);  // 48 bytes
  const int view = b.add_view(data.data(), 48, 16);
  tinygltf::Accessor a;
  a.bufferView = view;
  a.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
  a.type = TINYGLTF_TYPE_VEC3;
  a.count = 3;  // 2 * 16 + 12 = 44 bytes: fits
  b.model.accessors.push_back(a);
  const int index = static_cast<int>(b.model.accessors.size()) - 1;
  EXPECT_EQ(read_floats({b.model, kSource, index, "x"}, 3).count, 3);
  b.model.accessors[index].byteOffset = 8;  // 8 + 44 = 52 > 48
  try {
    read_floats({b.model, kSource, index, "POSITION of test"}, 3);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("mem.gltf: accessor"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("POSITION of test"), std::string::npos) << e.what();
  }
  b.model.accessors[index].byteOffset = 0;
  b.model.bufferViews[view].byteStride = 8;  // smaller than a VEC3 of floats
  EXPECT_THROW(read_floats({b.model, kSource, index, "x"}, 3), InputError);
  b.model.bufferViews[view].byteStride = 16;
  b.model.bufferViews[view].byteLength = 1000;  // the view runs past the buffer
  EXPECT_THROW(read_floats({b.model, kSource, index, "x"}, 3), InputError);
  b.model.bufferViews[view].byteLength = 48;
  b.model.accessors[index].count = (size_t{1} << 40);  // absurd counts do not overflow the checks
  EXPECT_THROW(read_floats({b.model, kSource, index, "x"}, 3), InputError);
}

TEST(GltfAccessor, SparseWithoutBufferViewStartsFromZeros) {
  GltfBuilder b;
  const std::vector<std::uint8_t> idx = {3};
  const std::vector<float> values = {5.0f};
  tinygltf::Accessor a;
  a.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
  a.type = TINYGLTF_TYPE_SCALAR;
  a.count = 5;
  a.sparse.isSparse = true;
  a.sparse.count = 1;
  a.sparse.indices.bufferView = b.add_view(idx.data(), 1);
  a.sparse.indices.byteOffset = 0;
  a.sparse.indices.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE;
  a.sparse.values.bufferView = b.add_view(values.data(), 4);
  a.sparse.values.byteOffset = 0;
  b.model.accessors.push_back(a);
  const FloatData d = read_floats({b.model, kSource, 0, "x"}, 1);
  EXPECT_EQ(d.values, (std::vector<float>{0, 0, 0, 5, 0}));
  b.model.buffers[0].data[0] = 9;  // sparse index past the accessor
  EXPECT_THROW(read_floats({b.model, kSource, 0, "x"}, 1), InputError);
  b.model.buffers[0].data[0] = 3;
  b.model.accessors[0].sparse.count = 2;  // two sparse values, but the views hold one
  EXPECT_THROW(read_floats({b.model, kSource, 0, "x"}, 1), InputError);
}

}  // namespace
}  // namespace skinbake::gltf
