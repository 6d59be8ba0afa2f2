// Bounds-checked reading of glTF accessors (tinygltf parses the JSON but leaves most range
// checks to the caller). Every read checks accessor, buffer view and buffer ranges, byteStride
// and sparse substitution before touching a byte; a violation throws InputError naming the
// file, the accessor and its role.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace tinygltf {
class Model;
}

namespace skinbake::gltf {

// Which accessor is being read, for error messages: "file.gltf: accessor 7 (POSITION of mesh 'x')".
struct AccessorRef {
  const tinygltf::Model& model;
  const std::string& source;  // the asset path, as given by the user
  int index = -1;
  std::string role;
};

// Element data of one accessor, flattened: count * components values, element-major.
struct FloatData {
  int count = 0;
  int components = 0;
  std::vector<float> values;
};

// Reads a float-valued accessor of `components` per element (1 SCALAR, 2 VEC2, 3 VEC3, 4 VEC4,
// 16 MAT4). FLOAT components are read as is; integer components must be `normalized` and are
// converted as the glTF spec says (e.g. unsigned byte c -> c / 255).
FloatData read_floats(const AccessorRef& ref, int components);

// Reads an integer accessor (indices, JOINTS_n) of UNSIGNED_BYTE/SHORT/INT components.
struct UintData {
  int count = 0;
  int components = 0;
  std::vector<std::uint32_t> values;
};
UintData read_uints(const AccessorRef& ref, int components);

// The accessor's element count after checking that the index is valid.
int accessor_count(const AccessorRef& ref);

}  // namespace skinbake::gltf
