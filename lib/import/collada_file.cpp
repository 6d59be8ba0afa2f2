#include "import/collada_file.h"

#include <map>
#include <new>
#include <sstream>

#include <fmt/format.h>
#include <pugixml.hpp>

#include "core/error.h"

namespace skinbake {
namespace {

std::vector<float> parse_floats(const char* text) {
  std::vector<float> values;
  std::istringstream in(text);
  in.imbue(std::locale::classic());
  for (float v; in >> v;) values.push_back(v);
  return values;
}

std::string strip_hash(const std::string& uri) {
  return !uri.empty() && uri[0] == '#' ? uri.substr(1) : uri;
}

size_t count_tokens(const char* text) {
  size_t n = 0;
  bool in_token = false;
  for (const char* p = text; *p; ++p) {
    const bool space = *p == ' ' || *p == '\n' || *p == '\t' || *p == '\r';
    if (!space && !in_token) ++n;
    in_token = !space;
  }
  return n;
}

// Array counts, accessor ranges and the references Assimp resolves silently or vaguely.
void check_structure(const std::string& path, const pugi::xml_node& root) {
  auto fail = [&](const std::string& what) { throw InputError(fmt::format("{}: {}", path, what)); };
  std::map<std::string, size_t> array_sizes;
  for (const char* kind : {"float_array", "Name_array", "IDREF_array", "int_array", "bool_array"}) {
    for (const pugi::xpath_node& x : root.select_nodes((std::string("//") + kind).c_str())) {
      const pugi::xml_node array = x.node();
      const size_t tokens = count_tokens(array.child_value());
      if (array.attribute("count") && array.attribute("count").as_ullong() != tokens)
        fail(fmt::format("{} '{}' says count=\"{}\" but holds {} values", kind,
                         array.attribute("id").value(), array.attribute("count").value(), tokens));
      array_sizes[array.attribute("id").value()] = tokens;
    }
  }
  // Index lists are read by Assimp as integers it trusts: a token that is not a non-negative
  // integer below 2^31 (1e308, -1, 3.5) sent it allocating without bound.
  for (const char* list : {"//p", "//v", "//vcount"}) {
    for (const pugi::xpath_node& x : root.select_nodes(list)) {
      const char* p = x.node().child_value();
      for (size_t token = 0; *p; ++token) {
        while (*p == ' ' || *p == '\n' || *p == '\t' || *p == '\r') ++p;
        if (!*p) break;
        const char* start = p;
        unsigned long long value = 0;
        bool ok = true;
        for (; *p && *p != ' ' && *p != '\n' && *p != '\t' && *p != '\r'; ++p) {
          ok = ok && *p >= '0' && *p <= '9' && value < (1ull << 31);
          if (ok) value = value * 10 + static_cast<unsigned>(*p - '0');
        }
        if (!ok || value >= (1ull << 31))
          fail(fmt::format("<{}> token {} is not an index ('{}')", list + 2, token,
                           std::string(start, std::min<size_t>(p - start, 24))));
      }
    }
  }
  for (const pugi::xpath_node& x : root.select_nodes("//accessor")) {
    const pugi::xml_node accessor = x.node();
    auto it = array_sizes.find(strip_hash(accessor.attribute("source").value()));
    if (it == array_sizes.end()) continue;
    const size_t count = accessor.attribute("count").as_ullong(),
                 offset = accessor.attribute("offset").as_ullong();
    const size_t stride =
        accessor.attribute("stride") ? accessor.attribute("stride").as_ullong() : 1;
    if (count > 0 && offset + (count - 1) * stride + 1 > it->second)
      fail(fmt::format(
          "accessor of '{}' reads {} elements of stride {} but the array holds {} values",
          it->first, count, stride, it->second));
  }
  auto ids = [&](const char* xpath) {
    std::map<std::string, bool> found;
    for (const pugi::xpath_node& x : root.select_nodes(xpath))
      found[x.node().attribute("id").value()] = true;
    return found;
  };
  const auto geometries = ids("//library_geometries/geometry[@id]");
  const auto controllers = ids("//library_controllers/controller[@id]");
  for (const pugi::xpath_node& x : root.select_nodes("//library_controllers/controller")) {
    const pugi::xml_node skin = x.node().child("skin");
    const std::string source = strip_hash(skin.attribute("source").value());
    if (skin && !geometries.count(source) && !controllers.count(source))
      fail(fmt::format("skin controller '{}' refers to a missing geometry '{}'",
                       x.node().attribute("id").value(), source));
  }
  for (const pugi::xpath_node& x : root.select_nodes("//instance_controller")) {
    const std::string url = strip_hash(x.node().attribute("url").value());
    if (!controllers.count(url))
      fail(fmt::format("a node instances a missing controller '{}'", url));
  }
}

}  // namespace

ColladaFile read_collada_file(const std::string& path) {
  pugi::xml_document doc;
  const pugi::xml_parse_result parsed = doc.load_file(path.c_str());
  if (parsed.status == pugi::status_out_of_memory) throw std::bad_alloc();  // a budget, not XML
  if (!parsed)
    throw InputError(
        fmt::format("{}: malformed XML at byte {}: {}", path, parsed.offset, parsed.description()));
  const pugi::xml_node root = doc.child("COLLADA");
  if (!root)
    throw InputError(fmt::format("{}: not a COLLADA document (no <COLLADA> root element)", path));
  check_structure(path, root);

  // Nodes whose transform is exactly one <matrix>: id -> (name, matrix sid).
  struct MatrixNode {
    std::string name, sid;
  };
  std::map<std::string, MatrixNode> nodes;
  for (const pugi::xpath_node& x : root.select_nodes("//node[@id]")) {
    const pugi::xml_node node = x.node();
    int transforms = 0;
    pugi::xml_node matrix;
    for (const pugi::xml_node child : node.children()) {
      const std::string tag = child.name();
      if (tag == "matrix") matrix = child;
      if (tag == "matrix" || tag == "translate" || tag == "rotate" || tag == "scale" ||
          tag == "lookat" || tag == "skew")
        ++transforms;
    }
    if (transforms == 1 && matrix && matrix.attribute("sid")) {
      const std::string name =
          node.attribute("name") ? node.attribute("name").value() : node.attribute("id").value();
      nodes[node.attribute("id").value()] = {name, matrix.attribute("sid").value()};
    }
  }

  std::map<std::string, pugi::xml_node> sources, samplers;
  for (const pugi::xpath_node& x : root.select_nodes("library_animations//source[@id]"))
    sources[x.node().attribute("id").value()] = x.node();
  for (const pugi::xpath_node& x : root.select_nodes("library_animations//sampler[@id]"))
    samplers[x.node().attribute("id").value()] = x.node();

  auto fail = [&](const std::string& what) { throw InputError(fmt::format("{}: {}", path, what)); };
  auto source_floats = [&](const pugi::xml_node& sampler, const char* semantic,
                           const std::string& channel) {
    const pugi::xml_node input = sampler.find_child_by_attribute("input", "semantic", semantic);
    auto it = sources.find(strip_hash(input.attribute("source").value()));
    if (!input || it == sources.end())
      fail(fmt::format("animation channel '{}' has no {} source", channel, semantic));
    const pugi::xml_node array = it->second.child("float_array");
    std::vector<float> values = parse_floats(array.child_value());
    if (values.size() != array.attribute("count").as_ullong())
      fail(fmt::format("float_array '{}' holds {} values but says count=\"{}\"",
                       array.attribute("id").value(), values.size(),
                       array.attribute("count").value()));
    return values;
  };

  ColladaFile file;
  for (const pugi::xpath_node& x : root.select_nodes("//library_controllers/controller[morph]"))
    file.morph_controllers.emplace_back(x.node().attribute("id").value());
  std::vector<MatrixTrack>& tracks = file.matrix_tracks;
  for (const pugi::xpath_node& x : root.select_nodes("library_animations//channel")) {
    const pugi::xml_node channel = x.node();
    const std::string target = channel.attribute("target").value();
    const size_t slash = target.find('/');
    if (slash == std::string::npos) continue;
    const std::string node_id = target.substr(0, slash), sid = target.substr(slash + 1);
    auto node = nodes.find(node_id);
    if (node == nodes.end() || node->second.sid != sid) continue;  // not a whole-matrix channel
    auto sampler = samplers.find(strip_hash(channel.attribute("source").value()));
    if (sampler == samplers.end())
      fail(fmt::format("animation channel '{}' uses a missing sampler", target));

    MatrixTrack track;
    track.node_id = node_id;
    track.node_name = node->second.name;
    track.times = source_floats(sampler->second, "INPUT", target);
    const std::vector<float> values = source_floats(sampler->second, "OUTPUT", target);
    if (values.size() != 16 * track.times.size())
      fail(fmt::format("animation channel '{}' has {} matrix values for {} key times", target,
                       values.size(), track.times.size()));
    for (size_t k = 0; k < track.times.size(); ++k) {
      glm::mat4 m;
      for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c)
          m[c][r] = values[16 * k + 4 * r + c];  // COLLADA matrices are row-major
      track.matrices.push_back(m);
    }
    const pugi::xml_node interpolation =
        sampler->second.find_child_by_attribute("input", "semantic", "INTERPOLATION");
    if (interpolation) {
      auto it = sources.find(strip_hash(interpolation.attribute("source").value()));
      if (it != sources.end())
        track.step = std::string(it->second.child("Name_array").child_value()).find("STEP") !=
                     std::string::npos;
    }
    tracks.push_back(std::move(track));
  }
  return file;
}

}  // namespace skinbake
