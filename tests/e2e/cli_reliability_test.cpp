// Crash-safe outputs and bounded input through the real binary: a full disk (RLIMIT_FSIZE), kill
// -9 at several points, SIGTERM/SIGINT, --resume over broken frames, and the numeric and usage
// checks of the command line. The rule every case checks: a file under its final name is
// complete, and what --resume finishes is byte-identical to an uninterrupted run.
#include <csignal>
#include <fstream>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "image/image_io.h"
#include "support/gltf_json.h"
#include "support/run_command.h"
#include "support/temp_dir.h"
#include "support/test_paths.h"

namespace skinbake {
namespace {

using test::run_skinbake;

const std::string kTube = (test::source_dir() / "examples/tube/tube.gltf").string();

std::vector<std::filesystem::path> files_in(const std::filesystem::path& dir) {
  std::vector<std::filesystem::path> files;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec))
    if (e.is_regular_file()) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

int temporaries_in(const std::filesystem::path& dir) {
  int n = 0;
  for (const auto& f : files_in(dir))
    n += f.filename().string().find(".skinbake-") != std::string::npos;
  return n;
}

// Every frame_*.png in `dir` is a complete size x size image.
void expect_complete_frames(const std::filesystem::path& dir, int size) {
  for (const auto& f : files_in(dir)) {
    const std::string name = f.filename().string();
    if (name.rfind("frame_", 0) != 0) continue;
    EXPECT_EQ(check_image_file(f, size, size), std::nullopt) << name << " is broken";
  }
}

// The example at `fps` (its 2 s clip: 2 fps + 1 frames), `size` pixels square.
std::vector<std::string> render_args(const std::filesystem::path& out, int size = 96,
                                     int fps = 30) {
  return {"render",
          kTube,
          out.string(),
          "--size",
          fmt::format("{0}x{0}", size),
          "--fps",
          std::to_string(fps),
          "--quiet"};
}

size_t frames_in(const std::filesystem::path& dir) {
  size_t n = 0;
  for (const auto& f : files_in(dir)) n += f.filename().string().rfind("frame_", 0) == 0;
  return n;
}

TEST(CliReliability, FullDiskFailsEveryWriterWithExitFourAndNoBrokenFile) {
  test::TempDir dir;
  struct Case {
    std::string name;
    std::vector<std::string> args;
    std::filesystem::path out;
  };
  std::vector<Case> cases = {
      {"render", render_args(dir / "render"), dir / "render"},
      {"weights",
       {"weights", kTube, (dir / "weights").string(), "--joint", "0", "--size", "96x96",
        "--animate", "--quiet"},
       dir / "weights"},
  };
  for (const char* format : {"pc2", "mdd", "npy", "obj", "usda"})
    cases.push_back(
        {format,
         {"bake", kTube, (dir / fmt::format("bake_{0}/tube.{0}", format)).string(), "--quiet"},
         dir / fmt::format("bake_{}", format)});
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    std::filesystem::create_directories(c.out);
    // A 3,000-byte file-size limit: the first cache write or a few frames in, writing fails.
    std::vector<std::string> argv = {"/usr/bin/prlimit", "--fsize=3000", test::skinbake_binary()};
    argv.insert(argv.end(), c.args.begin(), c.args.end());
    const auto r = test::run_command(argv);
    EXPECT_EQ(r.exit_code, 4) << r.err;
    EXPECT_NE(r.err.find("File too large"), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_EQ(temporaries_in(c.out), 0);
    if (c.name == "render" || c.name == "weights") {
      expect_complete_frames(c.out, 96);
      EXPECT_FALSE(std::filesystem::exists(c.out / "manifest.json"));
    } else {
      for (const auto& f : files_in(c.out))  // no cache and no manifest under a final name
        EXPECT_EQ(f.extension(), ".obj") << f;
      EXPECT_TRUE(c.name == "obj" || files_in(c.out).empty());
    }
  }
}

TEST(CliReliability, KillNineLeavesNothingCompleteLookingAndResumeFinishesIdentically) {
  test::TempDir dir;
  const auto reference = dir / "reference";
  ASSERT_EQ(run_skinbake(render_args(reference, 96, 120)).exit_code, 0);
  int interrupted = 0;
  for (double after : {0.4, 0.8, 1.2, 1.6}) {
    SCOPED_TRACE(after);
    const auto out = dir / fmt::format("killed_{}", after);
    const auto killed = test::run_skinbake_then_signal(render_args(out, 96, 120), after, SIGKILL);
    interrupted += killed.exit_code == -1 && frames_in(out) < 241;
    expect_complete_frames(out, 96);
    const auto r = run_skinbake([&] {
      auto a = render_args(out, 96, 120);
      a.push_back("--resume");
      return a;
    }());
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(temporaries_in(out), 0) << "stale temporaries of the killed run are removed";
    const auto expected = files_in(reference), actual = files_in(out);
    ASSERT_EQ(expected.size(), actual.size());
    for (size_t i = 0; i < expected.size(); ++i) {
      if (expected[i].filename() == "manifest.json") continue;  // records --resume itself
      EXPECT_EQ(test::read_file(expected[i]), test::read_file(actual[i])) << expected[i].filename();
    }
    auto frames = [](const std::filesystem::path& p) {
      return nlohmann::json::parse(test::read_file(p / "manifest.json"))["frames"];
    };
    EXPECT_EQ(frames(reference), frames(out));
  }
  EXPECT_GE(interrupted, 1) << "no kill landed in the middle of a render";
  // A killed bake leaves only its temporary, which the next bake into the folder removes.
  const auto cache = dir / "bake" / "tube.pc2";
  std::filesystem::create_directories(cache.parent_path());
  std::ofstream(cache.parent_path() / ".tube.pc2.skinbake-999999.tmp") << "stale";
  ASSERT_EQ(run_skinbake({"bake", kTube, cache.string(), "--quiet"}).exit_code, 0);
  EXPECT_EQ(temporaries_in(cache.parent_path()), 0);
}

TEST(CliReliability, TermStopsAfterTheCurrentFrameWithAManifestOfWhatIsDone) {
  test::TempDir dir;
  const auto out = dir / "frames";
  const auto r = test::run_skinbake_then_signal(render_args(out, 160, 240), 0.5, SIGTERM,
                                                out / "frame_0160.png");
  ASSERT_EQ(r.exit_code, 143) << r.err;
  EXPECT_NE(r.err.find("stopped by SIGTERM"), std::string::npos) << r.err;
  EXPECT_EQ(temporaries_in(out), 0);
  expect_complete_frames(out, 160);
  const auto manifest = nlohmann::json::parse(test::read_file(out / "manifest.json"));
  EXPECT_EQ(manifest["complete"], false);
  const size_t frames_on_disk = frames_in(out);
  EXPECT_EQ(manifest["frames"].size(), frames_on_disk);
  EXPECT_LT(frames_on_disk, 481u);
  auto resumed = render_args(out, 160, 240);
  resumed.push_back("--resume");
  const auto again = run_skinbake(resumed);
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_EQ(nlohmann::json::parse(test::read_file(out / "manifest.json"))["complete"], true);
  EXPECT_EQ(frames_in(out), 481u);
  // SIGINT on a bake: exit 130 and no cache, no manifest, no temporary.
  const auto bake_dir = dir / "bake";
  std::filesystem::create_directories(bake_dir);
  const auto b = test::run_skinbake_then_signal(
      {"bake", kTube, (bake_dir / "tube.obj").string(), "--frames", "0-2000", "--quiet"}, 0.05,
      SIGINT, bake_dir / "tube_0000.obj");
  EXPECT_EQ(b.exit_code, 130) << b.err;
  for (const auto& f : files_in(bake_dir)) EXPECT_EQ(f.extension(), ".obj") << f;  // whole frames
  EXPECT_EQ(temporaries_in(bake_dir), 0);
}

TEST(CliReliability, ResumeReRendersTruncatedZeroByteAndAlteredFrames) {
  test::TempDir dir;
  const auto out = dir / "frames";
  auto args = render_args(out);
  args.insert(args.end(), {"--frames", "0-4"});
  ASSERT_EQ(run_skinbake(args).exit_code, 0);
  std::map<std::string, std::string> original;
  for (const auto& f : files_in(out)) original[f.filename().string()] = test::read_file(f);
  std::filesystem::resize_file(out / "frame_0001.png", 100);  // truncated
  std::filesystem::resize_file(out / "frame_0002.png", 0);    // zero bytes
  {
    std::string bytes = original["frame_0003.png"];  // decodes, but is not what was written
    bytes[bytes.size() / 2] ^= 0x01;
    std::ofstream(out / "frame_0003.png", std::ios::binary) << bytes;
  }
  args.push_back("--resume");
  const auto r = run_skinbake(args);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("3 frames rendered, 2 skipped"), std::string::npos) << r.out;
  for (const auto& [name, bytes] : original)
    if (name != "manifest.json") {
      EXPECT_EQ(test::read_file(out / name), bytes) << name;
    }
}

TEST(CliReliability, NumericBoundsAndUsageErrorsAreOneLineWithNoOutput) {
  test::TempDir dir;
  const std::vector<std::vector<std::string>> bad = {
      {"info", kTube, "--fps", "1e300"},
      {"bake", kTube, (dir / "a.pc2").string(), "--fps", "1e300"},
      {"render", kTube, (dir / "r").string(), "--fps", "1e300"},
      {"bake", kTube, (dir / "b.pc2").string(), "--frames", "0-99999999"},
      {"bake", kTube, (dir / "c.pc2").string(), "--frames", "-5--2"},
      {},
      {"bake", kTube, (dir / "d.pc2").string(), "--no-such-option"},
  };
  for (const auto& args : bad) {
    SCOPED_TRACE(fmt::format("{}", fmt::join(args, " ")));
    const auto r = run_skinbake(args);
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_EQ(r.err.rfind("skinbake: error: ", 0), 0u) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
  EXPECT_TRUE(files_in(dir.path()).empty());
  EXPECT_FALSE(std::filesystem::exists(dir / "r/manifest.json"));
  // A bake into an existing folder named like a cache: exit 4 and no orphan manifest.
  std::filesystem::create_directories(dir / "x.pc2");
  const auto r = run_skinbake({"bake", kTube, (dir / "x.pc2").string()});
  EXPECT_EQ(r.exit_code, 4) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "x.pc2.json"));
}

TEST(CliReliability, MaxMemoryBudgetsTheImporter) {
  const std::string rig = (test::source_dir() / "tests/data/three_joint_rig.dae").string();
  const auto ok = run_skinbake({"info", rig, "--max-memory", "64"});
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
  const auto bad = run_skinbake({"info", rig, "--max-memory", "10"});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--max-memory"), std::string::npos) << bad.err;
}

TEST(CliReliability, MaxMemoryBudgetsDeclaredSizes) {
  test::TempDir dir;
  // The tube with one morph target whose sparse accessor declares 10 M zero deltas (120 MB).
  nlohmann::json j;
  std::ifstream(kTube) >> j;
  const int a = test::add_sparse_only_vec3_accessor(j, 10000000);
  j["meshes"][0]["primitives"][0]["targets"] = {{{"POSITION", a}}};
  const std::string declared = (dir / "declared.gltf").string();
  std::ofstream(declared) << j.dump();
  // Within the default budget the file gets as far as its real problem (the sparse indices are
  // other data) ...
  const auto within = run_skinbake({"info", declared});
  EXPECT_EQ(within.exit_code, 2);
  EXPECT_NE(within.err.find("morph target 0"), std::string::npos) << within.err;
  EXPECT_EQ(within.err.find("memory budget"), std::string::npos) << within.err;
  // ... and under --max-memory it is refused before that much is decoded.
  const auto beyond = run_skinbake({"info", declared, "--max-memory", "64"});
  EXPECT_EQ(beyond.exit_code, 2);
  EXPECT_NE(beyond.err.find("beyond the memory budget of 64 MiB (--max-memory)"), std::string::npos)
      << beyond.err;

  // diff's image reader checks the same budget (two 4096 x 2048 frames: 128 MiB of floats each).
  const auto render = run_skinbake({"render", kTube, (dir / "frames").string(), "--size",
                                    "4096x2048", "--frames", "0", "--msaa", "1", "--quiet"});
  ASSERT_EQ(render.exit_code, 0) << render.err;
  const std::string frame = (dir / "frames/frame_0000.png").string();
  EXPECT_EQ(run_skinbake({"diff", frame, frame}).exit_code, 0);
  // (diff reports an unreadable file as a failed comparison, exit 1, and names why.)
  const auto diff = run_skinbake({"diff", frame, frame, "--max-memory", "64"});
  EXPECT_EQ(diff.exit_code, 1);
  EXPECT_NE(diff.out.find("a 4096x2048x4 image: needs 128 MiB, beyond the memory budget of 64 MiB"),
            std::string::npos)
      << diff.out;
}

TEST(CliReliability, BytesFromAFileAreEscapedNotEchoed) {
  test::TempDir dir;
  std::string junk = "\x01\x02\xff\xfe{\x1b[31m red \xc3\x28";
  for (int i = 0; i < 64; ++i) junk += static_cast<char>(i * 37 % 256);
  std::ofstream(dir / "binary.gltf", std::ios::binary) << junk;
  const auto r = run_skinbake({"info", (dir / "binary.gltf").string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  for (size_t i = 0; i + 1 < r.err.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(r.err[i]);
    EXPECT_TRUE(c >= 0x20 && c != 0x7f) << "raw byte " << int(c) << " in: " << r.err;
  }
}

}  // namespace
}  // namespace skinbake
