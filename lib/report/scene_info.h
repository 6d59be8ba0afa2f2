// The report behind `skinbake info`: what an asset holds (meshes, skins, the joint tree, clips)
// and what is wrong with it. Built once as JSON (the stable schema documented in README), and
// rendered as text from that same JSON, so both views always agree.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "anim/frame_range.h"
#include "core/diagnostics.h"
#include "scene/scene.h"

namespace skinbake {

// The info report of `scene`; `diagnostics` are the importer's warnings; `selection` is what the
// frame options select (its fps also gives each clip's default frame range).
nlohmann::json scene_info(const Scene& scene, const Diagnostics& diagnostics,
                          const FrameSelection& selection);

// Human-readable rendering of a scene_info() report.
std::string format_scene_info(const nlohmann::json& info);

}  // namespace skinbake
