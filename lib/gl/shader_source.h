// The GLSL sources in shaders/, embedded into the binary at build time, with `#include "x"`
// lines expanded (GLSL has no include of its own).
#pragma once

#include <map>
#include <string>

namespace skinbake {

// Every file of shaders/ by name, as written (includes not expanded).
const std::map<std::string, std::string>& embedded_shaders();

// The shader `name` with its includes expanded in place; throws std::logic_error for an unknown
// name (a build mistake, not a user error).
std::string shader_source(const std::string& name);

}  // namespace skinbake
