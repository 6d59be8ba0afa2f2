#include "render/weight_colors.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>

#include <fmt/format.h>

#include "core/error.h"
#include "image/image_io.h"
#include "skin/skin_weights.h"

namespace skinbake {

WeightMode parse_weight_mode(const std::string& name) {
  if (name == "joint") return WeightMode::kJoint;
  if (name == "dominant") return WeightMode::kDominant;
  if (name == "count") return WeightMode::kCount;
  if (name == "sum") return WeightMode::kSum;
  throw InputError(fmt::format("--mode must be joint, dominant, count or sum, not '{}'", name));
}

glm::vec3 turbo_srgb(float t) {
  // Polynomial fit of Turbo published with the colour map (Mikhailov, Google AI Blog, 2019).
  t = std::clamp(t, 0.0f, 1.0f);
  const glm::vec4 kRed4(0.13572138f, 4.61539260f, -42.66032258f, 132.13108234f);
  const glm::vec4 kGreen4(0.09140261f, 2.19418839f, 4.84296658f, -14.18503333f);
  const glm::vec4 kBlue4(0.10667330f, 12.64194608f, -60.58204836f, 110.36276771f);
  const glm::vec2 kRed2(-152.94239396f, 59.28637943f);
  const glm::vec2 kGreen2(4.27729857f, 2.82956604f);
  const glm::vec2 kBlue2(-89.90310912f, 27.34824973f);
  const glm::vec4 v4(1.0f, t, t * t, t * t * t);
  const glm::vec2 v2 = glm::vec2(v4.z, v4.w) * v4.z;
  return glm::clamp(glm::vec3(glm::dot(v4, kRed4) + glm::dot(v2, kRed2),
                              glm::dot(v4, kGreen4) + glm::dot(v2, kGreen2),
                              glm::dot(v4, kBlue4) + glm::dot(v2, kBlue2)),
                    0.0f, 1.0f);
}

glm::vec3 categorical_srgb(int index) {
  // Kelly's colours of maximum contrast (1965), without white and black.
  static const unsigned kColours[20] = {0xF3C300, 0x875692, 0xF38400, 0xA1CAF1, 0xBE0032,
                                        0xC2B280, 0x848482, 0x008856, 0xE68FAC, 0x0067A5,
                                        0xF99379, 0x604E97, 0xF6A600, 0xB3446C, 0xDCD300,
                                        0x882D17, 0x8DB600, 0x654522, 0xE25822, 0x2B3D26};
  const unsigned c = kColours[((index % 20) + 20) % 20];
  return glm::vec3((c >> 16) & 0xff, (c >> 8) & 0xff, c & 0xff) / 255.0f;
}

int find_joint(const Scene& scene, int skin, const std::string& index_or_name) {
  if (scene.skins.empty()) throw InputError(scene.source + ": has no skin to show weights of");
  if (skin < 0 || skin >= static_cast<int>(scene.skins.size()))
    throw InputError(fmt::format("{}: --skin {} does not exist ({} skins)", scene.source, skin,
                                 scene.skins.size()));
  const std::vector<int>& joints = scene.skins[skin].joints;
  for (size_t j = 0; j < joints.size(); ++j)
    if (scene.nodes[joints[j]].name == index_or_name) return static_cast<int>(j);
  int index = -1;
  const auto [end, ec] =
      std::from_chars(index_or_name.data(), index_or_name.data() + index_or_name.size(), index);
  if (ec == std::errc() && end == index_or_name.data() + index_or_name.size() && index >= 0 &&
      index < static_cast<int>(joints.size()))
    return index;
  std::string list;
  for (size_t j = 0; j < joints.size(); ++j)
    list += fmt::format("{}{} {}", j ? ", " : "", j, scene.nodes[joints[j]].name);
  throw InputError(fmt::format("{}: no joint '{}' in skin {} (joints: {})", scene.source,
                               index_or_name, skin, list));
}

WeightColors weight_colors(const Scene& scene, int skin, int joint, WeightMode mode) {
  WeightColors out;
  const glm::vec4 grey(srgb_to_linear(glm::vec3(0.6f)), 1.0f);
  const glm::vec4 flagged(srgb_to_linear(glm::vec3(1.0f, 0.0f, 1.0f)), 1.0f);
  std::map<int, int> dominant_count;  // joint -> vertices it dominates
  for (const Mesh& mesh : scene.meshes) {
    std::vector<glm::vec4>& colors = out.per_mesh.emplace_back(mesh.positions.size(), grey);
    out.map_weight.push_back(mesh.skin == skin && mode == WeightMode::kJoint);
    if (mesh.skin != skin) continue;
    const NormalizedWeights normalized = normalize_weights(mesh);
    for (size_t v = 0; v < mesh.positions.size(); ++v) {
      const auto& w = normalized.weights[v];
      const auto& j = mesh.joints[v];
      switch (mode) {
        case WeightMode::kJoint: {
          float total = 0.0f;
          for (int i = 0; i < kMaxInfluences; ++i)
            if (j[i] == joint) total += w[i];
          colors[v] = glm::vec4(total, total, total, 1.0f);  // mapped per fragment
          break;
        }
        case WeightMode::kDominant: {
          int best = -1;
          float best_weight = 0.0f;
          for (int i = 0; i < kMaxInfluences; ++i)
            if (w[i] > best_weight) best_weight = w[i], best = j[i];
          if (best >= 0) {
            colors[v] = glm::vec4(srgb_to_linear(categorical_srgb(best)), 1.0f);
            ++dominant_count[best];
          }
          break;
        }
        case WeightMode::kCount: {
          int count = 0;
          for (int i = 0; i < kMaxInfluences; ++i) count += mesh.weights[v][i] > 0.0f;
          if (count > 0)
            colors[v] = glm::vec4(srgb_to_linear(turbo_srgb((count - 1) / 7.0f)), 1.0f);
          break;
        }
        case WeightMode::kSum: {
          double sum = 0.0;
          for (float x : mesh.weights[v]) sum += x;
          if (std::abs(sum - 1.0) > kWeightSumTolerance) colors[v] = flagged;
          break;
        }
      }
    }
  }
  const std::vector<int>& joints = scene.skins[skin].joints;
  auto hex = [](glm::vec3 c) {
    return fmt::format("#{:02x}{:02x}{:02x}", int(std::lround(c.r * 255)),
                       int(std::lround(c.g * 255)), int(std::lround(c.b * 255)));
  };
  nlohmann::json& legend = out.legend;
  legend["skin"] = skin;
  switch (mode) {
    case WeightMode::kJoint:
      legend["mode"] = "joint";
      legend["joint"] = {{"index", joint}, {"name", scene.nodes[joints[joint]].name}};
      legend["colour_map"] = "turbo: weight 0 dark blue, 0.5 green-yellow, 1 red";
      legend["stops"] = nlohmann::json::array();
      for (float t : {0.0f, 0.25f, 0.5f, 0.75f, 1.0f})
        legend["stops"].push_back({{"weight", t}, {"colour", hex(turbo_srgb(t))}});
      break;
    case WeightMode::kDominant:
      legend["mode"] = "dominant";
      legend["joints"] = nlohmann::json::array();
      for (const auto& [j, count] : dominant_count)
        legend["joints"].push_back({{"index", j},
                                    {"name", scene.nodes[joints[j]].name},
                                    {"colour", hex(categorical_srgb(j))},
                                    {"vertices", count}});
      break;
    case WeightMode::kCount:
      legend["mode"] = "count";
      legend["stops"] = nlohmann::json::array();
      for (int c = 1; c <= kMaxInfluences; ++c)
        legend["stops"].push_back({{"influences", c}, {"colour", hex(turbo_srgb((c - 1) / 7.0f))}});
      break;
    case WeightMode::kSum:
      legend["mode"] = "sum";
      legend["flagged_colour"] = "#ff00ff";
      legend["tolerance"] = kWeightSumTolerance;
      break;
  }
  return out;
}

void draw_weight_legend(Image& image, WeightMode mode, const WeightColors& colors) {
  const int w = image.width, h = image.height;
  const int margin = std::max(2, w / 64), bar_w = std::max(4, w / 40),
            bar_h = std::max(8, h * 2 / 5);
  const int text = std::clamp(h / 32, 9, 28);  // label height, pixels
  auto put = [&](int x, int y, glm::vec3 linear) {
    if (x < 0 || y < 0 || x >= w || y >= h) return;
    float* p = &image.rgba[(static_cast<size_t>(y) * w + x) * 4];
    p[0] = linear.r, p[1] = linear.g, p[2] = linear.b, p[3] = 1.0f;
  };
  // White with a one-pixel dark shadow: readable on any background. Right-aligned at x.
  auto label = [&](int x, int y_centre, const std::string& words) {
    const int baseline = y_centre + text / 3;
    draw_text(image, x + 1, baseline + 1, words, text, glm::vec4(0, 0, 0, 1), true);
    draw_text(image, x, baseline, words, text, glm::vec4(1), true);
  };
  const int x0 = w - margin - bar_w, y_bottom = h - margin - 1;
  const bool labels = h >= 64;  // below that the labels would cover the picture
  if (mode == WeightMode::kJoint || mode == WeightMode::kCount) {
    for (int y = 0; y < bar_h; ++y) {
      float t = static_cast<float>(y) / std::max(1, bar_h - 1);
      if (mode == WeightMode::kCount) t = std::round(t * 7.0f) / 7.0f;  // eight steps
      for (int x = 0; x < bar_w; ++x) put(x0 + x, y_bottom - y, srgb_to_linear(turbo_srgb(t)));
    }
    const int tick = std::max(2, bar_w / 2);
    const std::vector<float> ticks = mode == WeightMode::kJoint
                                         ? std::vector<float>{0.0f, 0.25f, 0.5f, 0.75f, 1.0f}
                                         : std::vector<float>{0.0f, 0.5f, 1.0f};
    for (float t : ticks) {
      const int y = y_bottom - static_cast<int>(std::lround(t * (bar_h - 1)));
      for (int x = 1; x <= tick; ++x) put(x0 - x, y, glm::vec3(1.0f));
      if (!labels) continue;
      const std::string value = mode == WeightMode::kCount
                                    ? std::to_string(1 + static_cast<int>(std::lround(t * 7)))
                                    : fmt::format("{:g}", t);
      label(x0 - tick - 3, y, value);
    }
    if (labels) {
      const std::string title = mode == WeightMode::kCount ? std::string("influences")
                                : colors.legend.contains("joint")
                                    ? colors.legend["joint"].value("name", "")
                                    : std::string();
      if (!title.empty()) label(x0 + bar_w, y_bottom - bar_h - text, title);
    }
  } else if (mode == WeightMode::kDominant) {
    const int size = std::max(bar_w, labels ? text : 0);
    int row = 0;
    for (const auto& entry : colors.legend["joints"]) {
      const glm::vec3 c = srgb_to_linear(categorical_srgb(entry["index"].get<int>()));
      const int y1 = y_bottom - row * (size + 1);
      if (y1 - size < margin) break;  // no more room
      for (int y = 0; y < size; ++y)
        for (int x = 0; x < size; ++x) put(x0 + x, y1 - y, c);
      if (labels) label(x0 - 3, y1 - size / 2, entry.value("name", ""));
      ++row;
    }
  }
}

}  // namespace skinbake
