#include "skin/skinning_method.h"

#include <fmt/format.h>

#include "core/error.h"

namespace skinbake {

SkinningMethod parse_skinning_method(const std::string& name) {
  if (name == "linear") return SkinningMethod::kLinear;
  if (name == "dq") return SkinningMethod::kDualQuaternion;
  throw InputError(fmt::format("--skinning must be linear or dq, not '{}'", name));
}

const char* skinning_method_name(SkinningMethod method) {
  return method == SkinningMethod::kLinear ? "linear" : "dq";
}

}  // namespace skinbake
