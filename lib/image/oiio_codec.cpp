// The image codec module (image/image_codec.h) on OpenImageIO: built as its own shared object,
// loaded on first use, so that only commands that touch images map OpenImageIO's libraries.

#include <cstdio>
#include <fstream>
#include <iterator>
#include <memory>

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>

#include "image/image_codec.h"
#include "image/png_encoder.h"

namespace skinbake {

// ffmpeg_video.cpp
std::string video_open(const std::string& path, const VideoSettings& settings,
                       VideoEncoder*& encoder);
std::string video_write(VideoEncoder* encoder, const VideoFrame& frame);
std::string video_close(VideoEncoder* encoder, bool finish);

namespace {

std::string or_unknown(std::string why) {
  return why.empty() ? "unknown error" : why;
}

void check_header(const OIIO::ImageInput& in, const HeaderCheck& check) {
  const OIIO::ImageSpec& spec = in.spec();
  if (check)
    check(
        ImageHeader{spec.width, spec.height, spec.nchannels, spec.format.size(), in.format_name()});
}

std::string decode_file(const std::string& path, const HeaderCheck& check, FileImage& image) {
  auto in = OIIO::ImageInput::open(path);
  if (!in) return "unreadable image: " + or_unknown(OIIO::geterror());
  check_header(*in, check);
  const OIIO::ImageSpec& spec = in->spec();
  image = FileImage{spec.width, spec.height, spec.nchannels, {}};
  image.data.resize(size_t(spec.width) * spec.height * spec.nchannels);
  if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, image.data.data()))
    return "unreadable image: " + or_unknown(in->geterror());
  return {};
}

std::string decode_memory(const std::string& name, const unsigned char* bytes, std::size_t size,
                          const HeaderCheck& check, Image8& image) {
  OIIO::Filesystem::IOMemReader reader(bytes, size);
  auto in = OIIO::ImageInput::open(name, nullptr, &reader);
  if (!in) return "cannot be decoded: " + or_unknown(OIIO::geterror());
  check_header(*in, check);
  const OIIO::ImageSpec& spec = in->spec();
  image = Image8{spec.width, spec.height, spec.nchannels, {}};
  image.data.resize(size_t(spec.width) * spec.height * spec.nchannels);
  if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::UINT8, image.data.data()))
    return "cannot be decoded: " + or_unknown(in->geterror());
  return {};
}

// OpenImageIO's EXR writer stamps the wall-clock time as DateTime (OpenEXR's capDate) unless
// one is given: a fixed one keeps the promise that the same pixels give the same bytes (merged
// shards, --cameras and --resume checks compare files byte for byte).
void set_exr_attributes(OIIO::ImageSpec& spec) {
  spec.attribute("compression", "zip");
  spec.attribute("DateTime", "1970:01:01 00:00:00");
}

std::string encode(const std::string& name, const EncodeInput& input, const std::string& scratch,
                   std::vector<unsigned char>& encoded) {
  using Data = EncodeInput::Data;
  if (input.format == ImageFormat::kPng) {
    // Colour images are 8-bit, data images 16-bit (image_io.cpp): png_encoder.h says why PNG
    // does not go through OpenImageIO.
    if (input.data != Data::kNone && input.data != Data::kUint16)
      return "PNG stores integer samples only";
    return encode_png(
        PngPixels{input.width, input.height, input.channels,
                  input.data == Data::kNone ? input.bytes : nullptr,
                  input.data == Data::kUint16 ? input.words : nullptr, input.data == Data::kNone},
        input.png_compression, encoded);
  }
  auto out = OIIO::ImageOutput::create(name);
  if (!out) return "OpenImageIO cannot write this format: " + or_unknown(OIIO::geterror());
  // TIFF goes through a scratch file: libtiff seeks back over what it wrote, and OpenImageIO
  // 2.4's memory proxy then loses the directory.
  const bool in_memory = input.format != ImageFormat::kTiff && out->supports("ioproxy");
  OIIO::Filesystem::IOVecOutput memory(encoded);
  if (in_memory) out->set_ioproxy(&memory);
  const std::string target = in_memory ? name : scratch;
  const bool exr = input.format == ImageFormat::kExr;
  if (input.data != Data::kNone) {
    // A data texture: no colour space attribute (no sRGB or gAMA chunk), no alpha channel.
    const OIIO::TypeDesc type = input.data == Data::kUint16  ? OIIO::TypeDesc::UINT16
                                : input.data == Data::kFloat ? OIIO::TypeDesc::FLOAT
                                                             : OIIO::TypeDesc::HALF;
    OIIO::ImageSpec spec(input.width, input.height, input.channels, type);
    spec.alpha_channel = -1;
    if (!input.channel_names.empty()) spec.channelnames = input.channel_names;
    if (exr) set_exr_attributes(spec), spec.attribute("compression", input.exr_compression);
    bool ok = out->open(target, spec);
    ok =
        ok && (input.data == Data::kUint16 ? out->write_image(OIIO::TypeDesc::UINT16, input.words)
                                           : out->write_image(OIIO::TypeDesc::FLOAT, input.floats));
    ok = out->close() && ok;
    if (!ok) return or_unknown(out->geterror());
    return encoded.empty() ? "the encoder wrote nothing" : "";
  }
  OIIO::ImageSpec spec(input.width, input.height, input.channels,
                       exr ? OIIO::TypeDesc::HALF : OIIO::TypeDesc::UINT8);
  if (input.channels >= 4) spec.alpha_channel = 3;
  if (exr) {
    spec.channelnames = {"R", "G", "B", "A"};
    if (input.channels == 5) {
      spec.channelnames.push_back("Z");
      spec.z_channel = 4;
    }
    set_exr_attributes(spec);
  } else {
    spec.attribute("oiio:ColorSpace", "sRGB");
    // The samples come with straight alpha (image_io.cpp undoes the association in linear light);
    // without this OpenImageIO would divide the sRGB values by alpha once more.
    spec.attribute("oiio:UnassociatedAlpha", 1);
    if (input.format == ImageFormat::kJpeg) spec.attribute("Compression", "jpeg:95");
  }
  bool ok = out->open(target, spec);
  ok = ok && (exr ? out->write_image(OIIO::TypeDesc::FLOAT, input.floats)
                  : out->write_image(OIIO::TypeDesc::UINT8, input.bytes));
  ok = out->close() && ok;
  std::string why = ok ? std::string() : or_unknown(out->geterror());
  if (!in_memory) {
    std::ifstream in(scratch, std::ios::binary);
    encoded.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    in.close();
    FileImage back;
    if (why.empty()) why = decode_file(scratch, {}, back);
    if (why.empty() && (back.width != input.width || back.height != input.height))
      why = "the encoded image does not read back at its size";
    std::remove(scratch.c_str());
  }
  if (why.empty() && encoded.empty()) why = "the encoder wrote nothing";
  return why;
}

std::string draw_text(Image& image, int x, int y, const std::string& text, int size,
                      const float* colour, bool align_right, const std::string& font) {
  OIIO::ImageSpec spec(image.width, image.height, 4, OIIO::TypeDesc::FLOAT);
  spec.alpha_channel = 3;
  OIIO::ImageBuf buffer(spec, image.rgba.data());  // draws in place
  const bool ok = OIIO::ImageBufAlgo::render_text(
      buffer, x, y, text, size, font, OIIO::cspan<float>(colour, 4),
      align_right ? OIIO::ImageBufAlgo::TextAlignX::Right : OIIO::ImageBufAlgo::TextAlignX::Left);
  return ok ? "" : "cannot draw text with the font " + font + ": " + or_unknown(buffer.geterror());
}

const ImageCodec kCodec{kImageCodecAbi, encode,      decode_file, decode_memory,
                        video_open,     video_write, video_close, draw_text};

}  // namespace

extern "C" __attribute__((visibility("default"))) const ImageCodec* skinbake_image_codec() {
  // Files are encoded in parallel by the caller's writer threads (image_writer_pool.h), one file
  // each; OpenEXR's own pool of compression threads on top only added hand-offs: a render with
  // float passes spent about a tenth more CPU time with it (semaphore wake-ups, perf).
  // OpenImageIO's -1 means no OpenEXR worker threads.
  static const bool configured = OIIO::attribute("exr_threads", -1);
  (void)configured;
  return &kCodec;
}

}  // namespace skinbake
