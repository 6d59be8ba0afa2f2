#include "gl/shader_source.h"

#include <sstream>
#include <stdexcept>

namespace skinbake {

std::string shader_source(const std::string& name) {
  const auto& shaders = embedded_shaders();
  auto it = shaders.find(name);
  if (it == shaders.end()) throw std::logic_error("no embedded shader " + name);
  std::istringstream in(it->second);
  std::string out;
  for (std::string line; std::getline(in, line);) {
    const size_t open = line.find("#include \"");
    if (open == 0) {
      const size_t start = open + 10, end = line.find('"', start);
      out += shader_source(line.substr(start, end - start));
    } else {
      out += line + "\n";
    }
  }
  return out;
}

}  // namespace skinbake
