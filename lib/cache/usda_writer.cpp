// USD point caches as text (.usda): one UsdGeomMesh per cache mesh, in cache order, under a root
// Xform "skinbake"; topology once (triangles, subdivisionScheme "none"), then points (normals
// with --normals) and extent as time samples at the absolute frame numbers. Stage metadata:
// timeCodesPerSecond = framesPerSecond = fps, start/endTimeCode = the frame range, upAxis "Y",
// metersPerUnit 1 (SPEC.md's spaces). Debian 12 packages no OpenUSD, so the text is written here
// (USD's "usda 1.0" grammar); tests read it back with the real library (usd-core).
//
// USD groups an attribute's samples, while frames arrive one at a time with every mesh: each
// frame's text goes to an unlinked spool file in the output folder, indexed by (mesh, attribute,
// frame), and finish() assembles the file in USD's order. Memory holds one frame and the index.
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstring>
#include <set>

#include <fmt/format.h>

#include "cache/atomic_file.h"
#include "cache/cache_writers.h"
#include "core/error.h"

namespace skinbake {
namespace {

// Appends the shortest decimal that reads back as the same float (std::to_chars).
void put_float(std::string& out, float v) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, v);
  out.append(buffer, result.ptr);
}

void put_vec3(std::string& out, const glm::vec3& v) {
  out += '(';
  put_float(out, v.x);
  out += ", ";
  put_float(out, v.y);
  out += ", ";
  put_float(out, v.z);
  out += ')';
}

void put_vec3_array(std::string& out, std::span<const glm::vec3> values) {
  out += '[';
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i) out += ", ";
    put_vec3(out, values[i]);
  }
  out += ']';
}

// A USD prim name: letters, digits and underscores, not starting with a digit, unique among its
// siblings (a suffix _1, _2 ... when two meshes share a name).
std::string prim_name(const std::string& name, std::set<std::string>& taken) {
  std::string id;
  for (unsigned char c : name) id += std::isalnum(c) ? static_cast<char>(c) : '_';
  if (id.empty()) id = "mesh";
  if (std::isdigit(static_cast<unsigned char>(id[0]))) id = "_" + id;
  std::string unique = id;
  for (int n = 1; taken.count(unique); ++n) unique = fmt::format("{}_{}", id, n);
  taken.insert(unique);
  return unique;
}

// A scratch file that is never visible: created under AtomicFile's temporary name, then unlinked
// at once, so that the kernel frees it however the process ends.
class Spool {
 public:
  explicit Spool(const std::filesystem::path& beside) : what_(beside.string()) {
    const auto name =
        temporary_name(beside.parent_path() / (beside.filename().string() + ".spool"), getpid());
    fd_ = ::open(name.c_str(), O_RDWR | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
    if (fd_ < 0)
      throw OutputError(
          fmt::format("{}: cannot create a scratch file: {}", what_, std::strerror(errno)));
    ::unlink(name.c_str());
  }
  ~Spool() {
    if (fd_ >= 0) ::close(fd_);
  }
  Spool(const Spool&) = delete;
  Spool& operator=(const Spool&) = delete;

  // Appends `text`; returns where it starts.
  std::uint64_t append(const std::string& text) {
    const std::uint64_t at = size_;
    for (std::size_t done = 0; done < text.size();) {
      const ssize_t n =
          ::pwrite(fd_, text.data() + done, text.size() - done, static_cast<off_t>(size_ + done));
      if (n <= 0)
        throw OutputError(
            fmt::format("{}: write failed: {}", what_, std::strerror(n < 0 ? errno : ENOSPC)));
      done += static_cast<std::size_t>(n);
    }
    size_ += text.size();
    return at;
  }
  std::string read(std::uint64_t at, std::size_t size) const {
    std::string text(size, '\0');
    for (std::size_t done = 0; done < size;) {
      const ssize_t n =
          ::pread(fd_, text.data() + done, size - done, static_cast<off_t>(at + done));
      if (n <= 0) throw OutputError(fmt::format("{}: cannot read its scratch file back", what_));
      done += static_cast<std::size_t>(n);
    }
    return text;
  }

 private:
  std::string what_;
  int fd_ = -1;
  std::uint64_t size_ = 0;
};

class UsdaWriter : public CacheWriter {
 public:
  UsdaWriter(const std::filesystem::path& path, const CacheLayout& layout)
      : path_(path), layout_(layout), file_(path), spool_(path) {
    std::set<std::string> taken;
    for (const CacheLayout::MeshPart& mesh : layout.meshes)
      names_.push_back(prim_name(mesh.name, taken));
  }

  void write_frame(int frame, double, std::span<const glm::vec3> positions,
                   std::span<const glm::vec3> normals) override {
    for (std::size_t m = 0; m < layout_.meshes.size(); ++m) {
      const CacheLayout::MeshPart& mesh = layout_.meshes[m];
      const auto points = positions.subspan(mesh.first_vertex, mesh.vertices);
      glm::vec3 lo(0.0f), hi(0.0f);
      if (!points.empty()) lo = hi = points[0];
      for (const glm::vec3& p : points) lo = glm::min(lo, p), hi = glm::max(hi, p);
      std::string text = fmt::format("            {}: ", frame);
      put_vec3_array(text, points);
      text += ",\n";
      index_.push_back({m, kPoints, spool_.append(text), text.size()});
      text = fmt::format("            {}: [", frame);
      put_vec3(text, lo);
      text += ", ";
      put_vec3(text, hi);
      text += "],\n";
      index_.push_back({m, kExtent, spool_.append(text), text.size()});
      if (layout_.normals) {
        text = fmt::format("            {}: ", frame);
        put_vec3_array(text, normals.subspan(mesh.first_vertex, mesh.vertices));
        text += ",\n";
        index_.push_back({m, kNormals, spool_.append(text), text.size()});
      }
    }
    ++written_;
  }

  void finish() override {
    if (written_ != layout_.frame_count)
      throw std::logic_error(path_.string() + ": frame count differs from the layout");
    const int last = layout_.first_frame + std::max(layout_.frame_count, 1) - 1;
    std::string text = fmt::format(
        "#usda 1.0\n(\n    defaultPrim = \"skinbake\"\n    doc = \"skinbake vertex cache\"\n"
        "    endTimeCode = {}\n    framesPerSecond = {}\n    metersPerUnit = 1\n"
        "    startTimeCode = {}\n    timeCodesPerSecond = {}\n    upAxis = \"Y\"\n)\n\n"
        "def Xform \"skinbake\"\n{{\n",
        last, layout_.fps, layout_.first_frame, layout_.fps);
    for (std::size_t m = 0; m < layout_.meshes.size(); ++m) {
      const CacheLayout::MeshPart& mesh = layout_.meshes[m];
      text += fmt::format("    def Mesh \"{}\"\n    {{\n", names_[m]);
      text += "        int[] faceVertexCounts = [";
      for (std::size_t t = 0; t < mesh.indices.size() / 3; ++t) text += t ? ", 3" : "3";
      text += "]\n        int[] faceVertexIndices = [";
      for (std::size_t i = 0; i + 2 < mesh.indices.size(); i += 3)
        text += fmt::format("{}{}, {}, {}", i ? ", " : "", mesh.indices[i], mesh.indices[i + 1],
                            mesh.indices[i + 2]);
      text += "]\n        uniform token subdivisionScheme = \"none\"\n";
      file_.write(text);
      text.clear();
      write_samples(m, kExtent, "float3[] extent");
      write_samples(m, kPoints, "point3f[] points");
      if (layout_.normals) {
        file_.write(
            "        normal3f[] normals (\n            interpolation = \"vertex\"\n"
            "        )\n");
        write_samples(m, kNormals, "normal3f[] normals");
      }
      file_.write("    }\n");
    }
    file_.write("}\n");
    file_.commit();
  }

 private:
  enum Attribute { kPoints, kExtent, kNormals };
  struct Sample {
    std::size_t mesh;
    Attribute attribute;
    std::uint64_t at;
    std::size_t size;
  };

  // "DECLARATION.timeSamples = { frame: value, ... }", in frame order (the order they came in).
  void write_samples(std::size_t mesh, Attribute attribute, const char* declaration) {
    file_.write(fmt::format("        {}.timeSamples = {{\n", declaration));
    for (const Sample& s : index_)
      if (s.mesh == mesh && s.attribute == attribute) file_.write(spool_.read(s.at, s.size));
    file_.write("        }\n");
  }

  std::filesystem::path path_;
  CacheLayout layout_;
  std::vector<std::string> names_;
  AtomicFile file_;  // first: it makes the output's folder, where the spool goes too
  Spool spool_;
  std::vector<Sample> index_;
  int written_ = 0;
};

}  // namespace

std::unique_ptr<CacheWriter> open_usda_writer(const std::filesystem::path& path,
                                              const CacheLayout& layout) {
  return std::make_unique<UsdaWriter>(path, layout);
}

}  // namespace skinbake
