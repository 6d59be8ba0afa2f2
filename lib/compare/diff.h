// `skinbake diff`: compares expected outputs (goldens) with actual ones — images, vertex caches
// and manifests, file against file or folder against folder (matched by file name) — with
// OpenImageIO idiff-style thresholds, and builds the report.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace skinbake {

struct DiffOptions {
  double fail = 1e-3;         // per-channel difference (0..1 values) above which a pixel fails
  double fail_percent = 0.0;  // a frame fails when more than this % of pixels fail
  double warn = 1.0;          // likewise for warnings (off by default)
  double warn_percent = 0.0;
  double hard_fail = 1.0;         // any pixel above this fails the frame, whatever the percent
  double cache_tolerance = 1e-5;  // max per-vertex distance relative to the frame's diagonal
};

enum class Verdict { kPass, kWarn, kFail };

struct FileDiff {
  std::string name;  // file name (relative to the folders), or the file path
  std::string kind;  // "image", "cache", "manifest", "missing", "extra", "unreadable"
  Verdict verdict = Verdict::kPass;
  std::string reason;  // one line, for warnings and failures
  nlohmann::json metrics;
  double score =
      0.0;  // the metric the summary ranks by (share of failing pixels, relative distance)
};

struct DiffResult {
  std::vector<FileDiff> files;
  int passed = 0, warned = 0, failed = 0;
  nlohmann::json report() const;  // every file's metrics and verdict, and the summary
  std::string junit_xml() const;  // one <testcase> per file
  std::string summary() const;    // the one-screen text summary
  int exit_code() const { return failed ? 1 : 0; }
};

// Compares EXPECTED and ACTUAL (two files or two folders); `diff_dir`, when not empty, receives
// a heat map of each failing image. Throws InputError when a path does not exist or the two are
// not both files or both folders.
DiffResult diff_paths(const std::filesystem::path& expected, const std::filesystem::path& actual,
                      const DiffOptions& options, const std::filesystem::path& diff_dir = {});

}  // namespace skinbake
