// Colours for the weight-visualisation pass (`skinbake weights`): per vertex, from a skin's
// weights, in the modes riggers use. Colours are linear RGB, ready for the renderer.
#pragma once

#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <nlohmann/json.hpp>

#include "image/image.h"
#include "scene/scene.h"

namespace skinbake {

enum class WeightMode { kJoint, kDominant, kCount, kSum };
WeightMode parse_weight_mode(
    const std::string& name);  // joint | dominant | count | sum; throws InputError

// The Turbo colour map (Google, 2019: a perceptually smoothed rainbow), t in [0, 1] -> sRGB:
// dark blue at 0, green-yellow in the middle, red at 1, like the weight paint of DCC tools.
glm::vec3 turbo_srgb(float t);

// Up to 20 clearly distinct sRGB colours for `dominant` mode, cycling past 20.
glm::vec3 categorical_srgb(int index);

// Resolves --joint: an index into skin.joints (as `info` prints) or a joint name. Throws
// InputError when the scene has no skin, or listing every "index name" of the skin when it
// matches none.
int find_joint(const Scene& scene, int skin, const std::string& index_or_name);

struct WeightColors {
  std::vector<std::vector<glm::vec4>> per_mesh;  // linear RGBA per vertex, one list per scene mesh
  // Per scene mesh (joint mode, meshes on the skin): its list holds the weight itself in every
  // channel, for the renderer to map per fragment (RenderSettings::map_weight).
  std::vector<bool> map_weight;
  nlohmann::json legend;  // what each colour means (written beside the images)
};

// Colours of every mesh for `mode`; `joint` is an index into scene.skins[skin].joints. Meshes on
// other skins, and rigid meshes, are neutral grey. Weights are the normalized ones (what skinning
// uses); `joint` mode sums all 8 slots; `sum` flags |stored sum - 1| > 1e-3 (magenta) on grey.
WeightColors weight_colors(const Scene& scene, int skin, int joint, WeightMode mode);

// Draws the legend into the bottom-right corner of `image` (linear RGBA): for joint and count
// modes a colour bar from 0 (bottom) to 1 / 8 (top) with white ticks (joint: every 0.25; count:
// ends and middle); for dominant mode a column of swatches, one per dominating joint in index
// order; nothing for sum. Images 64 pixels tall or more also get text labels (draw_text): the
// tick values and the joint's name, or each swatch's joint name. Throws OutputError without the
// font.
void draw_weight_legend(Image& image, WeightMode mode, const WeightColors& colors);

}  // namespace skinbake
