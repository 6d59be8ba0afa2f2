// Which skinning formula the skinners apply (`--skinning linear|dq`): linear blend skinning
// (SPEC.md, the default) or dual-quaternion linear blending (anim/dual_quaternion.h), which keeps
// the volume of bent joints. Both skinners and both shader paths implement both.
#pragma once

#include <string>

namespace skinbake {

enum class SkinningMethod { kLinear, kDualQuaternion };

// "linear" | "dq"; throws InputError otherwise.
SkinningMethod parse_skinning_method(const std::string& name);
const char* skinning_method_name(SkinningMethod method);

}  // namespace skinbake
