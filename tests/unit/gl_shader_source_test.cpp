// The embedded shaders: includes expanded, and every stage valid GLSL for glslangValidator (the
// Khronos reference compiler), independently of the GL driver that runs them.
#include "gl/shader_source.h"

#include <fstream>

#include <gtest/gtest.h>

#include "support/run_command.h"
#include "support/temp_dir.h"

namespace skinbake {
namespace {

TEST(ShaderSource, IncludesAreExpanded) {
  const std::string source = shader_source("bake_skin.vert");
  EXPECT_EQ(source.rfind("#version 330 core\n", 0), 0u);
  EXPECT_EQ(source.find("#include"), std::string::npos);
  EXPECT_NE(source.find("void skin_vertex("), std::string::npos);
  EXPECT_THROW(shader_source("missing.vert"), std::logic_error);
}

TEST(ShaderSource, EveryStageValidatesWithGlslang) {
  test::TempDir dir;
  int stages = 0;
  for (const auto& [name, text] : embedded_shaders()) {
    const std::string ext = name.substr(name.rfind('.') + 1);
    if (ext != "vert" && ext != "frag") continue;  // .glsl files are includes
    const std::string path = (dir / name).string();
    std::ofstream(path) << shader_source(name);
    const auto r = test::run_command({"/usr/bin/glslangValidator", path});
    EXPECT_EQ(r.exit_code, 0) << name << ":\n" << r.out << r.err;
    ++stages;
  }
  EXPECT_GE(stages, 1);
}

}  // namespace
}  // namespace skinbake
