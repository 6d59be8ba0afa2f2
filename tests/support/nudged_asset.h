// Injected regressions: a copy of the bundled example with one joint's rotation keys turned.
#pragma once

#include <string>

namespace skinbake::test {

// Writes examples/tube/tube.gltf to `path` with every rotation key of `joint` turned `degrees`
// more about Z. Fails the current test (ASSERT) when the joint has no rotation channel.
void write_nudged_tube(const std::string& path, const std::string& joint, float degrees);

}  // namespace skinbake::test
