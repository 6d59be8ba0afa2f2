#include "import/gltf_accessor.h"

#include <cstring>
#include <limits>

#include <fmt/format.h>
#include <tiny_gltf.h>

#include "core/error.h"

namespace skinbake::gltf {
namespace {

[[noreturn]] void fail(const AccessorRef& ref, const std::string& what) {
  throw InputError(fmt::format("{}: accessor {} ({}): {}", ref.source, ref.index, ref.role, what));
}

const tinygltf::Accessor& get_accessor(const AccessorRef& ref) {
  if (ref.index < 0 || ref.index >= static_cast<int>(ref.model.accessors.size()))
    fail(ref, fmt::format("no such accessor (the file has {})", ref.model.accessors.size()));
  return ref.model.accessors[ref.index];
}

int component_size(int component_type) {
  switch (component_type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return 1;
    case TINYGLTF_COMPONENT_TYPE_SHORT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
      return 2;
    case TINYGLTF_COMPONENT_TYPE_INT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
    case TINYGLTF_COMPONENT_TYPE_FLOAT:
      return 4;
    default:
      return 0;
  }
}

int type_components(int type) {
  switch (type) {
    case TINYGLTF_TYPE_SCALAR:
      return 1;
    case TINYGLTF_TYPE_VEC2:
      return 2;
    case TINYGLTF_TYPE_VEC3:
      return 3;
    case TINYGLTF_TYPE_VEC4:
      return 4;
    case TINYGLTF_TYPE_MAT2:
      return 4;
    case TINYGLTF_TYPE_MAT3:
      return 9;
    case TINYGLTF_TYPE_MAT4:
      return 16;
    default:
      return 0;
  }
}

const char* type_name(int components) {
  switch (components) {
    case 1:
      return "SCALAR";
    case 2:
      return "VEC2";
    case 3:
      return "VEC3";
    case 4:
      return "VEC4";
    case 16:
      return "MAT4";
    default:
      return "?";
  }
}

// A checked window into a buffer: `count` elements of `element_size` bytes, `stride` apart.
struct ByteRange {
  const unsigned char* base = nullptr;
  size_t stride = 0;
};

ByteRange check_view(const AccessorRef& ref, int view_index, size_t byte_offset, size_t count,
                     size_t element_size, size_t explicit_stride, const char* what) {
  const tinygltf::Model& model = ref.model;
  if (view_index < 0 || view_index >= static_cast<int>(model.bufferViews.size()))
    fail(ref, fmt::format("{} bufferView {} does not exist", what, view_index));
  const tinygltf::BufferView& view = model.bufferViews[view_index];
  if (view.buffer < 0 || view.buffer >= static_cast<int>(model.buffers.size()))
    fail(ref, fmt::format("bufferView {} points to a missing buffer {}", view_index, view.buffer));
  const tinygltf::Buffer& buffer = model.buffers[view.buffer];
  if (view.byteOffset > buffer.data.size() ||
      view.byteLength > buffer.data.size() - view.byteOffset)
    fail(ref, fmt::format(
                  "bufferView {} (offset {}, length {}) runs past the end of buffer {} ({} bytes)",
                  view_index, view.byteOffset, view.byteLength, view.buffer, buffer.data.size()));
  const size_t stride =
      explicit_stride ? explicit_stride : (view.byteStride ? view.byteStride : element_size);
  if (stride < element_size)
    fail(ref,
         fmt::format("byteStride {} is smaller than the element size {}", stride, element_size));
  if (count > 0) {
    // Needs byte_offset + (count - 1) * stride + element_size <= byteLength, without overflow.
    const bool fits = byte_offset <= view.byteLength &&
                      element_size <= view.byteLength - byte_offset &&
                      (count - 1) <= (view.byteLength - byte_offset - element_size) / stride;
    if (!fits)
      fail(ref, fmt::format(
                    "{} {} elements of {} bytes at offset {} (stride {}) run past the end of "
                    "bufferView {} ({} bytes)",
                    what, count, element_size, byte_offset, stride, view_index, view.byteLength));
  }
  return ByteRange{buffer.data.data() + view.byteOffset + byte_offset, stride};
}

template <typename T>
T load(const unsigned char* p) {
  T value;
  std::memcpy(&value, p, sizeof(T));
  return value;
}

double component_value(const unsigned char* p, int component_type, bool normalized) {
  switch (component_type) {
    case TINYGLTF_COMPONENT_TYPE_FLOAT:
      return load<float>(p);
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return normalized ? load<std::uint8_t>(p) / 255.0 : load<std::uint8_t>(p);
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
      return normalized ? load<std::uint16_t>(p) / 65535.0 : load<std::uint16_t>(p);
    case TINYGLTF_COMPONENT_TYPE_BYTE:
      return normalized ? std::max(load<std::int8_t>(p) / 127.0, -1.0) : load<std::int8_t>(p);
    case TINYGLTF_COMPONENT_TYPE_SHORT:
      return normalized ? std::max(load<std::int16_t>(p) / 32767.0, -1.0) : load<std::int16_t>(p);
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
      return load<std::uint32_t>(p);
    default:
      return 0.0;
  }
}

// Reads all elements (dense, then sparse substitution) as doubles.
std::vector<double> read_elements(const AccessorRef& ref, const tinygltf::Accessor& accessor,
                                  int components) {
  const int csize = component_size(accessor.componentType);
  if (csize == 0) fail(ref, fmt::format("unknown componentType {}", accessor.componentType));
  const size_t count = static_cast<size_t>(accessor.count);
  const size_t element_size = static_cast<size_t>(csize) * components;
  // Without a bufferView the data are zeros (then sparse values), so nothing bounds the count.
  constexpr size_t kMaxValues = size_t{1} << 28;
  if (count * components > kMaxValues)
    fail(ref, fmt::format("count {} is implausibly large", count));

  ByteRange range;
  if (accessor.bufferView >= 0)
    range =
        check_view(ref, accessor.bufferView, accessor.byteOffset, count, element_size, 0, "data");
  std::vector<double> out(count * components, 0.0);
  if (accessor.bufferView >= 0) {
    for (size_t i = 0; i < count; ++i)
      for (int c = 0; c < components; ++c)
        out[i * components + c] = component_value(range.base + i * range.stride + c * csize,
                                                  accessor.componentType, accessor.normalized);
  } else if (!accessor.sparse.isSparse && count > 0) {
    fail(ref, "has neither a bufferView nor sparse values");
  }

  if (accessor.sparse.isSparse) {
    const auto& sparse = accessor.sparse;
    if (sparse.count < 1 || static_cast<size_t>(sparse.count) > accessor.count)
      fail(ref, fmt::format("sparse count {} is outside 1..{}", sparse.count, accessor.count));
    const int isize = component_size(sparse.indices.componentType);
    if (sparse.indices.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
        sparse.indices.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
        sparse.indices.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
      fail(ref, "sparse indices must be unsigned byte, short or int");
    const size_t n = static_cast<size_t>(sparse.count);
    ByteRange indices = check_view(ref, sparse.indices.bufferView, sparse.indices.byteOffset, n,
                                   isize, isize, "sparse indices");
    ByteRange values = check_view(ref, sparse.values.bufferView, sparse.values.byteOffset, n,
                                  element_size, element_size, "sparse values");
    for (size_t s = 0; s < n; ++s) {
      const double target =
          component_value(indices.base + s * isize, sparse.indices.componentType, false);
      if (target >= static_cast<double>(count))
        fail(ref, fmt::format("sparse index {} is out of range ({} elements)", target, count));
      const size_t t = static_cast<size_t>(target);
      for (int c = 0; c < components; ++c)
        out[t * components + c] = component_value(values.base + s * element_size + c * csize,
                                                  accessor.componentType, accessor.normalized);
    }
  }
  return out;
}

void check_type(const AccessorRef& ref, const tinygltf::Accessor& accessor, int components) {
  if (type_components(accessor.type) != components || accessor.type == TINYGLTF_TYPE_MAT2)
    fail(ref, fmt::format("expected type {}", type_name(components)));
}

}  // namespace

int accessor_count(const AccessorRef& ref) {
  const size_t count = get_accessor(ref).count;
  if (count > (size_t{1} << 28)) fail(ref, fmt::format("count {} is implausibly large", count));
  return static_cast<int>(count);
}

FloatData read_floats(const AccessorRef& ref, int components) {
  const tinygltf::Accessor& accessor = get_accessor(ref);
  check_type(ref, accessor, components);
  const bool is_float = accessor.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT;
  if (!is_float && !accessor.normalized)
    fail(ref, "integer components must be normalized to be read as floats");
  if (!is_float && accessor.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
    fail(ref, "unsigned int components cannot be normalized");
  if (components == 16 && !is_float) fail(ref, "matrices must have float components");
  std::vector<double> elements = read_elements(ref, accessor, components);
  FloatData data{static_cast<int>(accessor.count), components, {}};
  data.values.assign(elements.begin(), elements.end());
  return data;
}

UintData read_uints(const AccessorRef& ref, int components) {
  const tinygltf::Accessor& accessor = get_accessor(ref);
  check_type(ref, accessor, components);
  if (accessor.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
      accessor.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
      accessor.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
    fail(ref, "expected unsigned byte, short or int components");
  std::vector<double> elements = read_elements(ref, accessor, components);
  UintData data{static_cast<int>(accessor.count), components, {}};
  data.values.reserve(elements.size());
  for (double v : elements) data.values.push_back(static_cast<std::uint32_t>(v));
  return data;
}

}  // namespace skinbake::gltf
