// The video half of the codec module (image/image_codec.h): H.264 in MP4, VP9 in WebM and GIF
// through FFmpeg's libraries, which OpenImageIO already maps into the module. Frames come one at
// a time and are encoded as they come; nothing is read back or encoded twice.

#include <algorithm>
#include <memory>
#include <string>

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/opt.h>
#include <libswscale/swscale.h>
}

#include "image/image_codec.h"

namespace skinbake {

struct VideoEncoder {
  AVFormatContext* format = nullptr;
  AVCodecContext* codec = nullptr;
  AVStream* stream = nullptr;
  SwsContext* scale = nullptr;
  AVFrame* frame = nullptr;
  AVPacket* packet = nullptr;
  bool gif = false, header_written = false;
  std::int64_t next_pts = 0;

  ~VideoEncoder() {
    sws_freeContext(scale);
    av_frame_free(&frame);
    av_packet_free(&packet);
    avcodec_free_context(&codec);
    if (format && format->pb) avio_closep(&format->pb);
    avformat_free_context(format);
  }
};

namespace {

std::string av_error(int code) {
  char text[AV_ERROR_MAX_STRING_SIZE] = {};
  av_strerror(code, text, sizeof text);
  return text;
}

// Sends `frame` (nullptr: flush) and writes every packet the encoder has ready.
std::string encode(VideoEncoder& e, AVFrame* frame) {
  int code = avcodec_send_frame(e.codec, frame);
  if (code < 0) return "the encoder refused a frame: " + av_error(code);
  while ((code = avcodec_receive_packet(e.codec, e.packet)) == 0) {
    av_packet_rescale_ts(e.packet, e.codec->time_base, e.stream->time_base);
    e.packet->stream_index = e.stream->index;
    code = av_interleaved_write_frame(e.format, e.packet);  // takes the packet's data
    if (code < 0) return "writing failed: " + av_error(code);
  }
  if (code != AVERROR(EAGAIN) && code != AVERROR_EOF) return "encoding failed: " + av_error(code);
  return "";
}

}  // namespace

std::string video_open(const std::string& path, const VideoSettings& s, VideoEncoder*& out) {
  av_log_set_level(AV_LOG_QUIET);  // failures come back as one line, not as FFmpeg's log
  auto e = std::make_unique<VideoEncoder>();
  e->gif = s.container == "gif";
  if (avformat_alloc_output_context2(&e->format, nullptr, s.container.c_str(), path.c_str()) < 0)
    return "FFmpeg has no " + s.container + " muxer";
  const AVCodec* codec = s.container == "mp4"    ? avcodec_find_encoder_by_name("libx264")
                         : s.container == "webm" ? avcodec_find_encoder_by_name("libvpx-vp9")
                                                 : avcodec_find_encoder(AV_CODEC_ID_GIF);
  if (!codec) return "FFmpeg has no encoder for " + s.container + " (libx264, libvpx-vp9, gif)";
  e->codec = avcodec_alloc_context3(codec);
  e->codec->width = s.width;
  e->codec->height = s.height;
  const AVRational rate = av_d2q(s.fps, 1000000);
  e->codec->framerate = rate;
  e->codec->time_base = av_inv_q(rate);
  e->codec->pix_fmt = e->gif ? AV_PIX_FMT_PAL8 : AV_PIX_FMT_YUV420P;
  if (!e->gif) {
    // sRGB primaries and transfer, BT.601 matrix, limited range: what swscale's default
    // conversion produces, so that players decode the colours that were encoded.
    e->codec->color_primaries = AVCOL_PRI_BT709;
    e->codec->color_trc = AVCOL_TRC_IEC61966_2_1;
    e->codec->colorspace = AVCOL_SPC_SMPTE170M;
    e->codec->color_range = AVCOL_RANGE_MPEG;
    e->codec->gop_size = std::max(1, static_cast<int>(s.fps * 2));
  }
  if (e->format->oformat->flags & AVFMT_GLOBALHEADER)
    e->codec->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
  AVDictionary* options = nullptr;
  if (s.container == "mp4") {
    av_dict_set_int(&options, "crf", s.crf >= 0 ? s.crf : 23, 0);
    av_dict_set(&options, "preset", "medium", 0);
  } else if (s.container == "webm") {
    e->codec->bit_rate = 0;  // constant quality
    av_dict_set_int(&options, "crf", s.crf >= 0 ? s.crf : 31, 0);
    av_dict_set(&options, "deadline", "good", 0);
    av_dict_set_int(&options, "cpu-used", 4, 0);
    av_dict_set_int(&options, "row-mt", 1, 0);
  }
  int code = avcodec_open2(e->codec, codec, &options);
  av_dict_free(&options);
  if (code < 0)
    return "the " + std::string(codec->name) + " encoder did not open: " + av_error(code);
  e->stream = avformat_new_stream(e->format, nullptr);
  avcodec_parameters_from_context(e->stream->codecpar, e->codec);
  e->stream->time_base = e->codec->time_base;
  e->stream->avg_frame_rate = rate;
  if ((code = avio_open(&e->format->pb, path.c_str(), AVIO_FLAG_WRITE)) < 0)
    return "cannot be written: " + av_error(code);
  AVDictionary* muxer = nullptr;
  if (s.container == "mp4")
    av_dict_set(&muxer, "movflags", "+faststart", 0);  // plays while loading
  code = avformat_write_header(e->format, &muxer);
  av_dict_free(&muxer);
  if (code < 0) return "the container header failed: " + av_error(code);
  e->header_written = true;
  e->frame = av_frame_alloc();
  e->frame->format = e->codec->pix_fmt;
  e->frame->width = s.width;
  e->frame->height = s.height;
  if ((code = av_frame_get_buffer(e->frame, 0)) < 0) return "no frame memory: " + av_error(code);
  e->packet = av_packet_alloc();
  if (!e->gif) {
    e->scale = sws_getContext(s.width, s.height, AV_PIX_FMT_RGB24, s.width, s.height,
                              AV_PIX_FMT_YUV420P, SWS_BICUBIC, nullptr, nullptr, nullptr);
    if (!e->scale) return "no RGB to YUV conversion";
  }
  out = e.release();
  return "";
}

std::string video_write(VideoEncoder* e, const VideoFrame& frame) {
  if (int code = av_frame_make_writable(e->frame); code < 0) return av_error(code);
  const int width = e->codec->width, height = e->codec->height;
  if (e->gif) {
    for (int y = 0; y < height; ++y)
      std::copy(frame.indices + static_cast<size_t>(y) * width,
                frame.indices + static_cast<size_t>(y + 1) * width,
                e->frame->data[0] + static_cast<size_t>(y) * e->frame->linesize[0]);
    std::copy(frame.palette, frame.palette + 256,
              reinterpret_cast<std::uint32_t*>(e->frame->data[1]));
  } else {
    const std::uint8_t* rows[1] = {frame.rgb};
    const int stride[1] = {width * 3};
    sws_scale(e->scale, rows, stride, 0, height, e->frame->data, e->frame->linesize);
  }
  e->frame->pts = e->next_pts++;
  return encode(*e, e->frame);
}

std::string video_close(VideoEncoder* e, bool finish) {
  std::unique_ptr<VideoEncoder> owned(e);
  if (!finish) return "";
  std::string why = encode(*e, nullptr);
  if (why.empty() && e->header_written) {
    const int code = av_write_trailer(e->format);
    if (code < 0) why = "the container trailer failed: " + av_error(code);
  }
  if (why.empty() && e->format->pb && avio_closep(&e->format->pb) < 0) why = "closing failed";
  return why;
}

}  // namespace skinbake
