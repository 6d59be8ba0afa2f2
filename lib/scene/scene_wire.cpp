#include "scene/scene_wire.h"

#include <array>
#include <cstring>
#include <stdexcept>
#include <type_traits>

namespace skinbake {
namespace {

// Types copied as their bytes: numbers, enums, and GLM's vectors, matrices and quaternions (plain
// arrays of numbers, though GLM_FORCE_CTOR_INIT gives them user-provided constructors).
template <typename T>
struct Raw : std::bool_constant<std::is_arithmetic_v<T> || std::is_enum_v<T>> {};
template <glm::length_t L, typename T, glm::qualifier Q>
struct Raw<glm::vec<L, T, Q>> : std::true_type {};
template <glm::length_t C, glm::length_t R, typename T, glm::qualifier Q>
struct Raw<glm::mat<C, R, T, Q>> : std::true_type {};
template <typename T, glm::qualifier Q>
struct Raw<glm::qua<T, Q>> : std::true_type {};
template <typename T, size_t N>
struct Raw<std::array<T, N>> : Raw<T> {};
template <typename T>
constexpr bool kRaw = Raw<T>::value;

// Writes and reads in the same order; one overload per field type keeps the two sides mirrored.
struct Writer {
  std::string& out;
  template <typename T>
  requires kRaw<T>
  void put(const T& value) { out.append(reinterpret_cast<const char*>(&value), sizeof(T)); }
  void raw(const void* data, size_t size) {
    if (size > 0) out.append(static_cast<const char*>(data), size);  // data() may be null
  }
  void put(const std::string& s) {
    put<std::uint64_t>(s.size());
    out.append(s);
  }
  template <typename T>
  void put(const std::vector<T>& v) {
    put<std::uint64_t>(v.size());
    if constexpr (kRaw<T>)
      raw(v.data(), v.size() * sizeof(T));
    else
      for (const T& item : v) put(item);
  }
  template <typename T>
  void put(const std::optional<T>& o) {
    put<std::uint8_t>(o.has_value());
    if (o) put(*o);
  }
  void put(const Node& n) {
    put(n.name), put(n.parent), put(n.children), put(n.rest.translation), put(n.rest.rotation);
    put(n.rest.scale), put(n.rest.matrix), put(n.weights);
  }
  void put(const Skin& s) {
    put(s.name), put(s.joints), put(s.inverse_bind), put(s.bind_shape), put(s.skeleton_root);
  }
  void put(const MorphTarget& t) { put(t.name), put(t.position_deltas), put(t.normal_deltas); }
  void put(const Mesh& m) {
    put(m.name), put(m.node), put(m.skin), put(m.positions), put(m.normals), put(m.uv0);
    put(m.colors), put(m.indices), put(m.joints), put(m.weights), put(m.targets);
    put(m.material.name), put(m.material.base_color_factor), put(m.material.base_color_texture);
    put(m.material.base_color_uv_set);
  }
  void put(const Channel& c) {
    put(c.node), put(c.path), put(c.interpolation), put(c.times), put(c.values), put(c.targets);
    put(c.weights), put(c.before), put(c.after);
  }
  void put(const Clip& c) { put(c.name), put(c.duration), put(c.channels); }
  void put(const TextureImage& i) { put(i.name), put(i.uri), put(i.mime_type), put(i.encoded); }
  void put(const SceneCamera& c) { put(c.node), put(c.yfov_degrees); }
  void put(const ImportReport& r) {
    put(r.dropped_influences), put(r.vertices_over_limit), put(r.max_influences_in_file);
    put(r.errors), put(r.matrix_tracks), put(r.matrix_tracks_assimp_wrong);
    put(r.matrix_tracks_assimp_error), put(r.elementwise_matrix_joints);
  }
};

struct Reader {
  const std::string& in;
  size_t at = 0;
  void bytes(void* to, size_t n) {
    if (n == 0) return;  // an empty vector's data() may be null, which memcpy must not see
    if (n > in.size() - at) throw std::runtime_error("scene stream ends early");
    std::memcpy(to, in.data() + at, n);
    at += n;
  }
  size_t count(size_t element_size) {
    std::uint64_t n = 0;
    get(n);
    // A count can never promise more bytes than are left (each element takes at least one).
    if (n > (in.size() - at) / std::max<size_t>(element_size, 1))
      throw std::runtime_error("scene stream has an impossible count");
    return static_cast<size_t>(n);
  }
  template <typename T>
  requires kRaw<T>
  void get(T& value) { bytes(&value, sizeof(T)); }
  void get(std::string& s) {
    s.resize(count(1));
    bytes(s.data(), s.size());
  }
  template <typename T>
  void get(std::vector<T>& v) {
    if constexpr (kRaw<T>) {
      v.resize(count(sizeof(T)));
      bytes(v.data(), v.size() * sizeof(T));
    } else {
      v.resize(count(1));
      for (T& item : v) get(item);
    }
  }
  template <typename T>
  void get(std::optional<T>& o) {
    std::uint8_t has = 0;
    get(has);
    o.reset();
    if (has) get(o.emplace());
  }
  void get(Node& n) {
    get(n.name), get(n.parent), get(n.children), get(n.rest.translation), get(n.rest.rotation);
    get(n.rest.scale), get(n.rest.matrix), get(n.weights);
  }
  void get(Skin& s) {
    get(s.name), get(s.joints), get(s.inverse_bind), get(s.bind_shape), get(s.skeleton_root);
  }
  void get(MorphTarget& t) { get(t.name), get(t.position_deltas), get(t.normal_deltas); }
  void get(Mesh& m) {
    get(m.name), get(m.node), get(m.skin), get(m.positions), get(m.normals), get(m.uv0);
    get(m.colors), get(m.indices), get(m.joints), get(m.weights), get(m.targets);
    get(m.material.name), get(m.material.base_color_factor), get(m.material.base_color_texture);
    get(m.material.base_color_uv_set);
  }
  void get(Channel& c) {
    get(c.node), get(c.path), get(c.interpolation), get(c.times), get(c.values), get(c.targets);
    get(c.weights), get(c.before), get(c.after);
  }
  void get(Clip& c) { get(c.name), get(c.duration), get(c.channels); }
  void get(TextureImage& i) { get(i.name), get(i.uri), get(i.mime_type), get(i.encoded); }
  void get(SceneCamera& c) { get(c.node), get(c.yfov_degrees); }
  void get(ImportReport& r) {
    get(r.dropped_influences), get(r.vertices_over_limit), get(r.max_influences_in_file);
    get(r.errors), get(r.matrix_tracks), get(r.matrix_tracks_assimp_wrong);
    get(r.matrix_tracks_assimp_error), get(r.elementwise_matrix_joints);
  }
};

}  // namespace

void encode_scene(const Scene& scene, const std::vector<std::string>& warnings, std::string& out) {
  Writer w{out};
  w.put(scene.source), w.put(scene.nodes), w.put(scene.skins), w.put(scene.meshes);
  w.put(scene.clips), w.put(scene.images), w.put(scene.cameras), w.put(scene.report);
  w.put(warnings);
}

void decode_scene(const std::string& bytes, Scene& scene, std::vector<std::string>& warnings) {
  Reader r{bytes};
  r.get(scene.source), r.get(scene.nodes), r.get(scene.skins), r.get(scene.meshes);
  r.get(scene.clips), r.get(scene.images), r.get(scene.cameras), r.get(scene.report);
  r.get(warnings);
  if (r.at != bytes.size()) throw std::runtime_error("scene stream has trailing bytes");
}

}  // namespace skinbake
