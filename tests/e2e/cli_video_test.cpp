// render --video: MP4 (H.264), WebM (VP9) and GIF encoded as the frames are drawn, checked with
// Debian's ffprobe and ffmpeg (test-only tools, scripts/setup.sh --test): frame count, size and
// rate, and every decoded frame against the PNG frames of the same run (PSNR).
#include <filesystem>
#include <regex>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "support/run_command.h"
#include "support/temp_dir.h"
#include "support/test_paths.h"

namespace skinbake {
namespace {

namespace fs = std::filesystem;
using test::run_command;
using test::run_skinbake;

const std::string kTube = (test::source_dir() / "examples/tube/tube.gltf").string();

#define SKIP_WITHOUT_FFMPEG()                                         \
  if (run_command({"/usr/bin/ffprobe", "-version"}).exit_code != 0 || \
      run_command({"/usr/bin/ffmpeg", "-version"}).exit_code != 0)    \
  GTEST_SKIP() << "ffmpeg/ffprobe are not installed (scripts/setup.sh --test installs them)"

// ffprobe's view of the video stream: "codec,width,height,rate,frames".
std::string probe(const fs::path& video) {
  const auto r =
      run_command({"/usr/bin/ffprobe", "-v", "error", "-count_frames", "-select_streams", "v:0",
                   "-show_entries", "stream=codec_name,width,height,r_frame_rate,nb_read_frames",
                   "-of", "csv=p=0", video.string()});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return r.out.substr(0, r.out.find_first_of("\r\n"));
}

// The lowest per-frame PSNR (dB) of `video` against the PNG frames, paired by frame index (WebM
// keeps millisecond time stamps, so pairing by time would be off by one at times).
double min_psnr(const fs::path& video, const fs::path& frames, const std::string& fps) {
  const std::string pair = "settb=1/" + fps + ",setpts=N,format=rgb24";
  const auto r =
      run_command({"/usr/bin/ffmpeg", "-nostdin", "-i", video.string(), "-framerate", fps, "-i",
                   (frames / "frame_%04d.png").string(), "-lavfi",
                   "[0:v]" + pair + "[a];[1:v]" + pair + "[b];[a][b]psnr", "-f", "null", "-"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  std::smatch m;
  if (!std::regex_search(r.err, m, std::regex("PSNR .* min:([0-9.]+|inf)"))) {
    ADD_FAILURE() << r.err;
    return 0;
  }
  return m[1] == "inf" ? 1e9 : std::stod(m[1]);
}

TEST(CliVideo, Mp4WebmAndGifHoldEveryFrameAtTheRenderRateAndSize) {
  SKIP_WITHOUT_FFMPEG();
  for (const char* container : {"mp4", "webm", "gif"}) {
    SCOPED_TRACE(container);
    test::TempDir dir;
    const fs::path video = dir / (std::string("tube.") + container);
    const auto r =
        run_skinbake({"render", kTube, (dir / "frames").string(), "--size", "128x96", "--frames",
                      "0-29", "--fps", "24", "--video", video.string(), "--quiet"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const std::string codec = std::string(container) == "mp4"    ? "h264"
                              : std::string(container) == "webm" ? "vp9"
                                                                 : "gif";
    const std::string probed = probe(video);
    if (codec == "gif") {
      // GIF delays are whole hundredths of a second: 24 fps comes out as 4 and 5 cs, which
      // ffprobe reads as 24000/1001.
      std::smatch m;
      ASSERT_TRUE(std::regex_match(probed, m, std::regex("gif,128,96,([0-9]+)/([0-9]+),30")))
          << probed;
      EXPECT_NEAR(std::stod(m[1]) / std::stod(m[2]), 24.0, 0.1) << probed;
    } else {
      EXPECT_EQ(probed, codec + ",128,96,24/1,30");
    }
    if (std::string(container) != "gif") {
      // Measured: about 41 dB at the lowest frame for both (H.264 crf 23, VP9 crf 31).
      EXPECT_GE(min_psnr(video, dir / "frames", "24"), 35.0);
    }
    const nlohmann::json manifest =
        nlohmann::json::parse(test::read_file(dir / "frames/manifest.json"));
    EXPECT_EQ(manifest["video"]["frames"], 30);
    EXPECT_EQ(manifest["video"]["bytes"], fs::file_size(video));
  }
}

TEST(CliVideo, VideoOnlyWritesNoFramesAndBadRequestsAreRefused) {
  SKIP_WITHOUT_FFMPEG();
  test::TempDir dir;
  const fs::path video = dir / "tube.mp4";
  auto r =
      run_skinbake({"render", kTube, (dir / "out").string(), "--size", "64x64", "--frames", "0-9",
                    "--video", video.string(), "--video-only", "--crf", "18", "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(probe(video), "h264,64,64,30/1,10");
  EXPECT_FALSE(fs::exists(dir / "out/frame_0000.png"));
  EXPECT_TRUE(fs::exists(dir / "out/manifest.json"));
  for (const std::vector<std::string>& bad :
       {std::vector<std::string>{"--size", "65x64", "--video", (dir / "a.mp4").string()},
        {"--video", (dir / "a.avi").string()},
        {"--video", (dir / "a.webm").string(), "--crf", "64"},
        {"--video", (dir / "a.gif").string(), "--crf", "20"},
        {"--video", (dir / "a.mp4").string(), "--resume"},
        {"--video", (dir / "a.mp4").string(), "--shard", "0/2"},
        {"--video-only"}}) {
    std::vector<std::string> args = {"render", kTube, (dir / "bad").string()};
    args.insert(args.end(), bad.begin(), bad.end());
    r = run_skinbake(args);
    EXPECT_EQ(r.exit_code, 2) << ::testing::PrintToString(bad) << r.err;
  }
  EXPECT_FALSE(fs::exists(dir / "a.mp4"));
}

}  // namespace
}  // namespace skinbake
