// Deliberately broken glTF and COLLADA files, one per kind of bad input, shared by the importer's
// unit tests and the end-to-end exit-code tests. Each case writes its file into a folder and says
// what the error message must mention.
#pragma once

#include <filesystem>
#include <functional>
#include <ostream>
#include <string>
#include <vector>

namespace skinbake::test {

struct BrokenAsset {
  std::string name;  // test name
  std::string file;  // file name written in the folder
  std::function<void(const std::filesystem::path& path)>
      write;           // writes the broken file (may write nothing)
  std::string expect;  // a phrase the one-line error must contain (besides the file path)
};

std::vector<BrokenAsset> broken_assets();

// gtest prints parameters with this instead of a byte dump.
inline void PrintTo(const BrokenAsset& asset, std::ostream* os) {
  *os << asset.name;
}

// The hand-written COLLADA rig in tests/data.
std::filesystem::path collada_rig();

// A small valid skinned, animated rig (two joints, three vertices) as .gltf or .glb.
void write_valid_rig(const std::filesystem::path& path, bool binary = false);

}  // namespace skinbake::test
