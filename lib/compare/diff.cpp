#include "compare/diff.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>

#include <fmt/format.h>

#include "cache/cache_reader.h"
#include "core/error.h"
#include "core/json_file.h"
#include "image/image_io.h"

namespace skinbake {
namespace {

const char* verdict_name(Verdict v) {
  return v == Verdict::kPass ? "pass" : v == Verdict::kWarn ? "warn" : "fail";
}

std::string lower_extension(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  return ext;
}

bool is_image(const std::filesystem::path& p) {
  const std::string e = lower_extension(p);
  return e == ".png" || e == ".exr" || e == ".tif" || e == ".tiff" || e == ".jpg" || e == ".jpeg";
}
bool is_cache(const std::filesystem::path& p) {
  const std::string e = lower_extension(p);
  return e == ".pc2" || e == ".mdd" || e == ".npy" || e == ".obj";
}

void diff_image(FileDiff& d, const std::filesystem::path& expected,
                const std::filesystem::path& actual, const DiffOptions& o,
                const std::filesystem::path& diff_dir) {
  d.kind = "image";
  const FileImage a = read_image_file(expected), b = read_image_file(actual);
  if (a.width != b.width || a.height != b.height || a.channels != b.channels) {
    d.verdict = Verdict::kFail;
    d.reason = fmt::format("size differs: expected {}x{}x{}, actual {}x{}x{}", a.width, a.height,
                           a.channels, b.width, b.height, b.channels);
    d.score = 1.0;
    return;
  }
  const size_t pixels = size_t(a.width) * a.height;
  std::vector<double> max_c(a.channels, 0.0), sum_c(a.channels, 0.0);
  double sum_sq = 0.0;
  size_t over_fail = 0, over_warn = 0, over_hard = 0;
  std::vector<float> heat(pixels, 0.0f);
  for (size_t p = 0; p < pixels; ++p) {
    double worst = 0.0;
    for (int c = 0; c < a.channels; ++c) {
      const double diff = std::abs(double(a.data[p * a.channels + c]) - b.data[p * a.channels + c]);
      max_c[c] = std::max(max_c[c], diff);
      sum_c[c] += diff;
      sum_sq += diff * diff;
      worst = std::max(worst, diff);
    }
    heat[p] = static_cast<float>(worst);
    over_fail += worst > o.fail, over_warn += worst > o.warn, over_hard += worst > o.hard_fail;
  }
  const double rms = std::sqrt(sum_sq / double(pixels * a.channels));
  const double fail_share = 100.0 * over_fail / pixels, warn_share = 100.0 * over_warn / pixels;
  nlohmann::json mean = nlohmann::json::array();
  for (double s : sum_c) mean.push_back(s / pixels);
  d.metrics = {
      {"max", max_c},
      {"mean", mean},
      {"rms", rms},
      {"psnr", rms > 0 ? nlohmann::json(20.0 * std::log10(1.0 / rms)) : nlohmann::json("inf")},
      {"percent_over_fail", fail_share},
      {"pixels_over_hardfail", over_hard}};
  d.score = fail_share;
  const double max_all = *std::max_element(max_c.begin(), max_c.end());
  if (over_hard > 0) {
    d.verdict = Verdict::kFail;
    d.reason = fmt::format("{} pixels differ by more than --hardfail {} (max {:.4g})", over_hard,
                           o.hard_fail, max_all);
  } else if (over_fail > 0 && fail_share > o.fail_percent) {
    d.verdict = Verdict::kFail;
    d.reason =
        fmt::format("{:.3g}% of pixels differ by more than --fail {} (allowed {}%, max {:.4g})",
                    fail_share, o.fail, o.fail_percent, max_all);
  } else if (over_warn > 0 && warn_share > o.warn_percent) {
    d.verdict = Verdict::kWarn;
    d.reason = fmt::format("{:.3g}% of pixels differ by more than --warn {}", warn_share, o.warn);
  }
  if (d.verdict == Verdict::kFail && !diff_dir.empty()) {
    // Heat map: black = equal, white = at or beyond --fail x 10 (so small drifts show).
    Image image;
    image.width = a.width;
    image.height = a.height;
    image.rgba.resize(pixels * 4);
    const double scale = std::max(o.fail * 10.0, 1e-6);
    for (size_t p = 0; p < pixels; ++p) {
      const float v = static_cast<float>(std::min(1.0, heat[p] / scale));
      image.rgba[p * 4] = v, image.rgba[p * 4 + 1] = v * v, image.rgba[p * 4 + 2] = 0.0f,
                     image.rgba[p * 4 + 3] = 1.0f;
    }
    std::filesystem::create_directories(diff_dir);
    write_image(diff_dir / (std::filesystem::path(d.name).stem().string() + "_diff.png"),
                ImageFormat::kPng, image, false);
  }
}

void diff_cache(FileDiff& d, const std::filesystem::path& expected,
                const std::filesystem::path& actual, const DiffOptions& o) {
  d.kind = "cache";
  const CacheData a = read_cache(expected), b = read_cache(actual);
  if (a.points != b.points || a.frames.size() != b.frames.size()) {
    d.verdict = Verdict::kFail;
    d.reason = fmt::format("layout differs: expected {} frames x {} vertices, actual {} x {}",
                           a.frames.size(), a.points, b.frames.size(), b.points);
    d.score = 1.0;
    return;
  }
  nlohmann::json frames = nlohmann::json::array();
  double worst = 0.0;
  size_t worst_frame = 0;
  for (size_t f = 0; f < a.frames.size(); ++f) {
    glm::dvec3 lo(1e300), hi(-1e300);
    for (const glm::vec3& p : a.frames[f])
      lo = glm::min(lo, glm::dvec3(p)), hi = glm::max(hi, glm::dvec3(p));
    const double diagonal = std::max(glm::length(hi - lo), 1e-12);
    double max_d = 0.0, sum_sq = 0.0;
    for (int v = 0; v < a.points; ++v) {
      const double dist = glm::length(glm::dvec3(a.frames[f][v]) - glm::dvec3(b.frames[f][v]));
      max_d = std::max(max_d, dist), sum_sq += dist * dist;
    }
    const double rel = max_d / diagonal;
    frames.push_back({{"max_relative", rel},
                      {"rms_relative", std::sqrt(sum_sq / std::max(a.points, 1)) / diagonal}});
    if (rel > worst) worst = rel, worst_frame = f;
  }
  d.metrics = {{"frames", frames}, {"max_relative", worst}};
  d.score = worst;
  if (worst > o.cache_tolerance) {
    d.verdict = Verdict::kFail;
    d.reason = fmt::format(
        "frame {} moves a vertex by {:.3g} of the bounding-box diagonal (--cache-tol {})",
        worst_frame, worst, o.cache_tolerance);
  }
}

// Equal, but numbers within 1e-5 relative: cameras come from GPU-skinned bounds, whose last bits
// may differ between CPU models under llvmpipe.
bool json_close(const nlohmann::json& a, const nlohmann::json& b) {
  if (a.is_number() && b.is_number()) {
    const double x = a.get<double>(), y = b.get<double>();
    return std::abs(x - y) <= 1e-5 * std::max({1.0, std::abs(x), std::abs(y)});
  }
  if (a.type() != b.type() || a.size() != b.size()) return false;
  if (a.is_array()) {
    for (size_t i = 0; i < a.size(); ++i)
      if (!json_close(a[i], b[i])) return false;
    return true;
  }
  if (a.is_object()) {
    for (auto it = a.begin(); it != a.end(); ++it)
      if (!b.contains(it.key()) || !json_close(it.value(), b[it.key()])) return false;
    return true;
  }
  return a == b;
}

// Fields of render/bake manifests that matter for a regression; renderer strings, versions and
// paths are not compared.
void diff_manifest(FileDiff& d, const std::filesystem::path& expected,
                   const std::filesystem::path& actual) {
  d.kind = "manifest";
  nlohmann::json a = read_json_file(expected), b = read_json_file(actual);
  // Each frame's file size and hash (for --resume) follow the pixels, which the images' own
  // comparison judges with its tolerances: they are not manifest fields to match exactly.
  for (nlohmann::json* manifest : {&a, &b})
    if (manifest->contains("frames") && (*manifest)["frames"].is_array())
      for (nlohmann::json& frame : (*manifest)["frames"])
        if (frame.is_object())
          for (const char* key : {"bytes", "sha256", "second_pass_bytes", "second_pass_sha256"})
            frame.erase(key);
  std::vector<std::string> differing;
  for (const char* key : {"clip", "fps", "frames", "image", "camera", "first_frame", "last_frame",
                          "vertices", "format", "space"})
    if (!json_close(a.value(key, nlohmann::json()), b.value(key, nlohmann::json())))
      differing.push_back(key);
  d.metrics = {{"differing_fields", differing}};
  if (!differing.empty()) {
    d.verdict = Verdict::kFail;
    std::string list;
    for (const auto& k : differing) list += (list.empty() ? "" : ", ") + k;
    d.reason = "fields differ: " + list;
    d.score = 1.0;
  }
}

FileDiff diff_file(const std::string& name, const std::filesystem::path& expected,
                   const std::filesystem::path& actual, const DiffOptions& o,
                   const std::filesystem::path& diff_dir) {
  FileDiff d;
  d.name = name;
  try {
    if (is_image(expected))
      diff_image(d, expected, actual, o, diff_dir);
    else if (is_cache(expected))
      diff_cache(d, expected, actual, o);
    else if (lower_extension(expected) == ".json")
      diff_manifest(d, expected, actual);
    else {
      d.kind = "other";
      d.verdict = Verdict::kWarn;
      d.reason = "not an image, cache or manifest: not compared";
    }
  } catch (const InputError& e) {
    d.kind = "unreadable";
    d.verdict = Verdict::kFail;
    d.reason = e.what();
    d.score = 1.0;
  }
  return d;
}

std::string xml_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

}  // namespace

DiffResult diff_paths(const std::filesystem::path& expected, const std::filesystem::path& actual,
                      const DiffOptions& o, const std::filesystem::path& diff_dir) {
  for (const auto& p : {expected, actual})
    if (!std::filesystem::exists(p))
      throw InputError(fmt::format("{}: no such file or folder", p.string()));
  DiffResult result;
  if (std::filesystem::is_directory(expected) != std::filesystem::is_directory(actual))
    throw InputError(fmt::format("{} and {}: one is a folder, the other a file", expected.string(),
                                 actual.string()));
  if (!std::filesystem::is_directory(expected)) {
    result.files.push_back(diff_file(expected.filename().string(), expected, actual, o, diff_dir));
  } else {
    std::set<std::string> names;
    auto list = [](const std::filesystem::path& dir) {
      std::set<std::string> files;
      for (const auto& e : std::filesystem::directory_iterator(dir))
        if (e.is_regular_file()) files.insert(e.path().filename().string());
      return files;
    };
    const std::set<std::string> left = list(expected), right = list(actual);
    names.insert(left.begin(), left.end());
    names.insert(right.begin(), right.end());
    for (const std::string& name : names) {
      if (!right.count(name)) {
        result.files.push_back(
            FileDiff{name, "missing", Verdict::kFail, "missing from ACTUAL", {}, 1.0});
      } else if (!left.count(name)) {
        result.files.push_back(FileDiff{name, "extra", Verdict::kFail, "not in EXPECTED", {}, 1.0});
      } else {
        result.files.push_back(diff_file(name, expected / name, actual / name, o, diff_dir));
      }
    }
  }
  for (const FileDiff& d : result.files) {
    result.passed += d.verdict == Verdict::kPass;
    result.warned += d.verdict == Verdict::kWarn;
    result.failed += d.verdict == Verdict::kFail;
  }
  return result;
}

nlohmann::json DiffResult::report() const {
  nlohmann::json files_json = nlohmann::json::array();
  const FileDiff* worst = nullptr;
  for (const FileDiff& d : files) {
    files_json.push_back({{"file", d.name},
                          {"kind", d.kind},
                          {"verdict", verdict_name(d.verdict)},
                          {"reason", d.reason},
                          {"metrics", d.metrics}});
    if (!worst || d.score > worst->score) worst = &d;
  }
  nlohmann::json summary = {
      {"compared", files.size()}, {"passed", passed}, {"warned", warned}, {"failed", failed}};
  if (worst)
    summary["worst"] = {
        {"file", worst->name}, {"score", worst->score}, {"verdict", verdict_name(worst->verdict)}};
  return {{"summary", summary}, {"files", files_json}};
}

std::string DiffResult::junit_xml() const {
  std::string xml = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  xml += fmt::format("<testsuites tests=\"{}\" failures=\"{}\">\n", files.size(), failed);
  xml += fmt::format(
      "  <testsuite name=\"skinbake diff\" tests=\"{}\" failures=\"{}\" errors=\"0\" "
      "skipped=\"0\">\n",
      files.size(), failed);
  for (const FileDiff& d : files) {
    xml += fmt::format("    <testcase classname=\"skinbake.diff.{}\" name=\"{}\"", d.kind,
                       xml_escape(d.name));
    if (d.verdict == Verdict::kFail) {
      xml += fmt::format(">\n      <failure message=\"{}\"/>\n    </testcase>\n",
                         xml_escape(d.reason));
    } else if (d.verdict == Verdict::kWarn) {
      xml += fmt::format(">\n      <system-out>warning: {}</system-out>\n    </testcase>\n",
                         xml_escape(d.reason));
    } else {
      xml += "/>\n";
    }
  }
  xml += "  </testsuite>\n</testsuites>\n";
  return xml;
}

std::string DiffResult::summary() const {
  std::string out = fmt::format("compared {}, passed {}, warned {}, failed {}\n", files.size(),
                                passed, warned, failed);
  const FileDiff* worst = nullptr;
  for (const FileDiff& d : files)
    if (!worst || d.score > worst->score) worst = &d;
  for (const FileDiff& d : files)
    if (d.verdict != Verdict::kPass)
      out += fmt::format("  {} {}: {}\n", verdict_name(d.verdict), d.name, d.reason);
  if (worst && worst->verdict != Verdict::kPass)
    out += fmt::format("worst: {} ({:.4g})\n", worst->name, worst->score);
  return out;
}

}  // namespace skinbake
