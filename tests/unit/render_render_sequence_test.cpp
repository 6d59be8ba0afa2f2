// render_sequence() options that no command line reaches: write_frames, render_bench's
// drawing-speed reference, must draw every frame and write none.
#include "render/render_sequence.h"

#include <filesystem>

#include <gtest/gtest.h>

#include "import/load_scene.h"
#include "support/temp_dir.h"
#include "support/test_paths.h"

namespace skinbake {
namespace {

// The image files in `dir` and below.
int image_files(const std::filesystem::path& dir) {
  int count = 0;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(dir)) {
    const std::string ext = entry.path().extension().string();
    count += ext == ".png" || ext == ".exr";
  }
  return count;
}

TEST(RenderSequence, WithoutWritingFramesEveryFrameIsDrawnAndNoneIsWritten) {
  Diagnostics diagnostics;
  const Scene scene =
      load_scene((test::source_dir() / "examples/tube/tube.gltf").string(), diagnostics);
  test::TempDir dir;
  RenderSequenceOptions options;
  options.frames = "0-4";
  options.settings.width = options.settings.height = 32;
  options.settings.passes.depth = true;

  options.output_dir = dir / "written";
  const RenderSequenceReport written = render_sequence(scene, options, diagnostics);
  EXPECT_EQ(written.rendered, 5);
  EXPECT_EQ(image_files(options.output_dir), 10);  // each frame and its depth pass
  EXPECT_EQ(written.manifest["frames"].size(), 5u);

  options.output_dir = dir / "dropped";
  options.write_frames = false;
  const RenderSequenceReport dropped = render_sequence(scene, options, diagnostics);
  EXPECT_EQ(dropped.rendered, 5);
  EXPECT_EQ(image_files(options.output_dir), 0);
  EXPECT_TRUE(dropped.manifest["frames"].empty());  // it lists only frames whose files exist
}

}  // namespace
}  // namespace skinbake
