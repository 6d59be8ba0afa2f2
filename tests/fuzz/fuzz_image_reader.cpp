// Images as `skinbake diff` reads them (OpenImageIO behind skinbake's size budget): a file
// compared with itself. The first byte picks the extension.
#include "compare/diff.h"
#include "core/error.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  if (size == 0) return 0;
  static const char* const extensions[] = {".png", ".exr", ".tif", ".jpg"};
  const auto path = skinbake::fuzz::input_file(extensions[data[0] % 4], data + 1, size - 1);
  try {
    skinbake::diff_paths(path, path, skinbake::DiffOptions{}, {});
  } catch (const skinbake::Error&) {
  }
  return 0;
}
