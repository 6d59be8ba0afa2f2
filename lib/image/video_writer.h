// A video file written frame by frame as a render draws them: H.264 in MP4, VP9 in WebM, or an
// animated GIF with a palette per frame (image/palette.h). Encoded by FFmpeg's libraries inside
// the image codec module; written under a temporary name and renamed into place by finish(),
// like every other output.
#pragma once

#include <filesystem>
#include <string>

#include "image/image.h"
#include "image/image_codec.h"
#include "image/image_io.h"

namespace skinbake {

// The container of `path` by its extension: "mp4", "webm" or "gif"; throws InputError.
std::string video_container_of(const std::filesystem::path& path);

// Throws InputError when `container` cannot take a width x height video (H.264 and VP9 in
// yuv420p need even sides) or `crf` is out of range (0-51 for mp4, 0-63 for webm; -1 default).
void check_video_settings(const std::string& container, int width, int height, int crf);

class VideoWriter {
 public:
  // Opens the encoder on a temporary file beside `path`. Throws OutputError.
  VideoWriter(std::filesystem::path path, int width, int height, double fps, int crf);
  ~VideoWriter();  // abandons the file unless finished
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;

  // Encodes the next frame: linear colour with associated alpha, composited over black and
  // encoded as sRGB, as the 8-bit frames are. Throws OutputError.
  void add(const Image& image);
  // Flushes, writes the trailer, fsyncs and renames into place. Throws OutputError.
  WrittenFile finish();
  int frames() const { return frames_; }

 private:
  std::filesystem::path path_, temp_;
  std::string container_;
  int width_, height_, frames_ = 0;
  VideoEncoder* encoder_ = nullptr;
};

}  // namespace skinbake
