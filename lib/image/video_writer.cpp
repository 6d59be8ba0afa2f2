#include "image/video_writer.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>

#include <fmt/format.h>

#include "cache/atomic_file.h"
#include "core/error.h"
#include "core/sha256.h"
#include "image/palette.h"

namespace skinbake {

std::string video_container_of(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  if (ext == ".mp4" || ext == ".webm" || ext == ".gif") return ext.substr(1);
  throw InputError(
      fmt::format("--video {}: the file must end in .mp4 (H.264), .webm (VP9) or "
                  ".gif",
                  path.string()));
}

void check_video_settings(const std::string& container, int width, int height, int crf) {
  if (container != "gif" && (width % 2 || height % 2))
    throw InputError(
        fmt::format("--video {}: H.264 and VP9 in yuv420p need an even width and "
                    "height, not {}x{}",
                    container, width, height));
  const int most = container == "mp4" ? 51 : 63;
  if (crf != -1 && (crf < 0 || crf > most || container == "gif"))
    throw InputError(container == "gif"
                         ? std::string("--crf applies to mp4 and webm, not gif")
                         : fmt::format("--crf {} is outside 0 .. {} for {}", crf, most, container));
}

VideoWriter::VideoWriter(std::filesystem::path path, int width, int height, double fps, int crf)
    : path_(std::move(path)),
      container_(video_container_of(path_)),
      width_(width),
      height_(height) {
  check_video_settings(container_, width, height, crf);
  temp_ = temporary_name(path_, getpid());
  const std::string why = image_codec().video_open(
      temp_.string(), VideoSettings{container_, width, height, fps, crf}, encoder_);
  if (!why.empty()) {
    std::error_code ec;
    std::filesystem::remove(temp_, ec);
    throw OutputError(fmt::format("{}: {}", path_.string(), why));
  }
}

VideoWriter::~VideoWriter() {
  if (!encoder_) return;
  image_codec().video_close(encoder_, false);
  std::error_code ec;
  std::filesystem::remove(temp_, ec);
}

void VideoWriter::add(const Image& image) {
  const size_t pixels = static_cast<size_t>(width_) * height_;
  std::vector<std::uint8_t> rgb(pixels * 3);
  rgba_to_srgb8(image.rgba.data(), pixels, 3, rgb.data());
  VideoFrame frame;
  PalettedImage paletted;
  if (container_ == "gif") {
    paletted = median_cut(rgb.data(), pixels);
    frame.indices = paletted.indices.data();
    frame.palette = paletted.palette.data();
  } else {
    frame.rgb = rgb.data();
  }
  const std::string why = image_codec().video_write(encoder_, frame);
  if (!why.empty()) throw OutputError(fmt::format("{}: {}", path_.string(), why));
  ++frames_;
}

WrittenFile VideoWriter::finish() {
  VideoEncoder* encoder = encoder_;
  encoder_ = nullptr;
  std::string why = image_codec().video_close(encoder, true);
  // FFmpeg wrote the file itself; it reaches the disk before the rename, as AtomicFile's do.
  const int fd = why.empty() ? ::open(temp_.c_str(), O_RDONLY | O_CLOEXEC) : -1;
  if (why.empty() && (fd < 0 || ::fsync(fd) != 0)) why = "write failed";
  if (fd >= 0) ::close(fd);
  if (why.empty() && ::rename(temp_.c_str(), path_.c_str()) != 0)
    why = "cannot be renamed into place";
  if (!why.empty()) {
    std::error_code ec;
    std::filesystem::remove(temp_, ec);
    throw OutputError(fmt::format("{}: {}", path_.string(), why));
  }
  return WrittenFile{static_cast<size_t>(std::filesystem::file_size(path_)), sha256_of_file(path_)};
}

}  // namespace skinbake
