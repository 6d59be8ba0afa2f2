// PNG files as the PNG specification (third edition) lays them out: the signature, IHDR, the
// colour chunks, the zlib stream of the filtered rows cut into IDAT chunks, IEND.

#include "image/png_encoder.h"

#include <isa-l/igzip_lib.h>
#include <zlib.h>

#include <algorithm>
#include <memory>

#include <fmt/format.h>

namespace skinbake {
namespace {

constexpr unsigned char kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
// Compressed bytes a chunk holds: readers stream chunk by chunk, and 256 KiB keeps the buffer
// small while the framing stays a negligible 12 bytes a chunk.
constexpr std::size_t kChunkBytes = 256 * 1024;
// Filtered bytes handed to the deflater at a time: a cache-sized batch of whole rows.
constexpr std::size_t kBatchBytes = 64 * 1024;
constexpr unsigned char kFilterUp = 2;

void put32(std::vector<unsigned char>& out, std::uint32_t value) {
  for (int shift = 24; shift >= 0; shift -= 8) out.push_back((value >> shift) & 0xff);
}

void put_chunk(std::vector<unsigned char>& out, const char* type, const unsigned char* data,
               std::size_t size) {
  const auto* tag = reinterpret_cast<const unsigned char*>(type);
  put32(out, std::uint32_t(size));
  out.insert(out.end(), tag, tag + 4);
  if (size > 0) out.insert(out.end(), data, data + size);
  // The CRC covers the type and the data, not the length.
  uLong crc = crc32_z(0, tag, 4);
  if (size > 0) crc = crc32_z(crc, data, size);  // zlib reads a null `data` as "start again"
  put32(out, std::uint32_t(crc));
}

// The IHDR chunk, and for colour images the sRGB chunk with the gAMA and cHRM values the
// specification gives for it (read by decoders that know no sRGB chunk).
void put_header(std::vector<unsigned char>& out, const PngPixels& pixels) {
  static constexpr unsigned char kColourType[5] = {0, 0, 4, 2, 6};  // by channel count
  std::vector<unsigned char> ihdr;
  put32(ihdr, std::uint32_t(pixels.width));
  put32(ihdr, std::uint32_t(pixels.height));
  ihdr.push_back(pixels.words ? 16 : 8);
  ihdr.push_back(kColourType[pixels.channels]);
  ihdr.insert(ihdr.end(), {0, 0, 0});  // deflate, adaptive filtering, no interlace
  put_chunk(out, "IHDR", ihdr.data(), ihdr.size());
  if (!pixels.srgb) return;
  const unsigned char perceptual = 0;
  put_chunk(out, "sRGB", &perceptual, 1);
  std::vector<unsigned char> gamma;
  put32(gamma, 45455);
  put_chunk(out, "gAMA", gamma.data(), gamma.size());
  std::vector<unsigned char> chromaticities;  // white point, red, green, blue; x and y × 100000
  for (std::uint32_t v : {31270, 32900, 64000, 33000, 30000, 60000, 15000, 6000})
    put32(chromaticities, v);
  put_chunk(out, "cHRM", chromaticities.data(), chromaticities.size());
}

// Bytes of one stored row, its filter-type byte left out.
std::size_t row_bytes_of(const PngPixels& pixels) {
  return std::size_t(pixels.width) * pixels.channels * (pixels.words ? 2 : 1);
}

// The image's rows as PNG stores them: each behind its filter-type byte, "up"-filtered (every
// byte minus the byte above it; the first row's "above" is zeros). On rendered frames "up" alone
// deflates as well as an adaptive choice among the five filters, in a fraction of the time
// (bench/PERFORMANCE.md "Rendering").
class RowFilter {
 public:
  explicit RowFilter(const PngPixels& pixels)
      : pixels_(pixels),
        row_bytes_(row_bytes_of(pixels)),
        zeros_(row_bytes_, 0),
        rows_per_batch_(std::max<std::size_t>(1, kBatchBytes / (row_bytes_ + 1))) {
    if (pixels.words) swapped_[0].resize(row_bytes_), swapped_[1].resize(row_bytes_);
    above_ = zeros_.data();
  }

  bool done() const { return next_row_ == pixels_.height; }

  // Filters the next batch of rows into `batch`; returns how many bytes it holds.
  std::size_t next(std::vector<unsigned char>& batch) {
    const std::size_t rows = std::min<std::size_t>(rows_per_batch_, pixels_.height - next_row_);
    batch.resize(rows_per_batch_ * (row_bytes_ + 1));
    unsigned char* out = batch.data();
    for (std::size_t r = 0; r < rows; ++r, ++next_row_) {
      const unsigned char* row = stored_row(next_row_);
      *out++ = kFilterUp;
      for (std::size_t i = 0; i < row_bytes_; ++i) out[i] = (unsigned char)(row[i] - above_[i]);
      out += row_bytes_;
      above_ = row;
    }
    return rows * (row_bytes_ + 1);
  }

 private:
  // Row y's bytes as stored: 16-bit samples big-endian, in one of two buffers so that the row
  // above stays valid.
  const unsigned char* stored_row(int y) {
    if (!pixels_.words) return pixels_.bytes + std::size_t(y) * row_bytes_;
    unsigned char* out = swapped_[y & 1].data();
    const std::uint16_t* in = pixels_.words + std::size_t(y) * (row_bytes_ / 2);
    for (std::size_t i = 0; i < row_bytes_ / 2; ++i) {
      out[2 * i] = in[i] >> 8;
      out[2 * i + 1] = in[i] & 0xff;
    }
    return out;
  }

  const PngPixels& pixels_;
  const std::size_t row_bytes_;
  const std::vector<unsigned char> zeros_;
  const std::size_t rows_per_batch_;
  std::vector<unsigned char> swapped_[2];
  const unsigned char* above_ = nullptr;
  int next_row_ = 0;
};

// The zlib stream as it is deflated, cut into IDAT chunks.
struct IdatSink {
  std::vector<unsigned char>& encoded;
  std::vector<unsigned char> chunk = std::vector<unsigned char>(kChunkBytes);
  std::size_t used = 0;

  unsigned char* space() { return chunk.data() + used; }
  std::size_t room() const { return kChunkBytes - used; }
  void wrote(std::size_t bytes) {
    used += bytes;
    if (used == kChunkBytes) flush();
  }
  void flush() {
    if (used > 0) put_chunk(encoded, "IDAT", chunk.data(), used);
    used = 0;
  }
};

// igzip's level 0, with its zlib wrapper (header and Adler-32).
//
// Only level 0: igzip 2.30's levels 1 and 2 are not reproducible. Their kernel
// (igzip_icf_body_h1_gr_bt.asm, every CPU variant) files the stream's third byte in the hash table
// under a hash of the isal_zstream's own address, bits 16 and up (at `.write_first_byte`, rcx
// still holds the stream pointer where it should hold the input), so which earlier bytes later
// matches point to, never what they decode to, depends on where the state lies. Shards, --resume
// and --cameras promise the same bytes from the same pixels, and frames written by a shard
// differed from one process's (the clean-clone CI's scheduler tests, before 17fc761). Level 0 has
// its own kernel (igzip_body.asm), which loads the input into that register before the same
// step. The unit test PngEncoder.SameBytesWhereverTheEncoderLies checks it.
std::string deflate_igzip(RowFilter& rows, IdatSink& sink) {
  // Level 0 keeps its hash table in the state (82 KB, with the history): no level buffer.
  const auto state = std::make_unique<isal_zstream>();
  isal_zstream& stream = *state;
  isal_deflate_init(&stream);
  stream.level = 0;
  stream.gzip_flag = IGZIP_ZLIB;
  stream.flush = NO_FLUSH;
  std::vector<unsigned char> batch;
  while (!rows.done()) {
    const std::size_t size = rows.next(batch);
    stream.next_in = batch.data();
    stream.avail_in = std::uint32_t(size);
    stream.end_of_stream = rows.done();
    for (;;) {
      stream.next_out = sink.space();
      stream.avail_out = std::uint32_t(sink.room());
      const std::uint32_t in_before = stream.avail_in;
      const int status = isal_deflate(&stream);
      if (status != COMP_OK) return fmt::format("igzip failed (status {})", status);
      const std::size_t wrote = sink.room() - stream.avail_out;
      sink.wrote(wrote);
      const bool finished =
          stream.end_of_stream ? stream.internal_state.state == ZSTATE_END : stream.avail_in == 0;
      if (finished) break;
      if (wrote == 0 && stream.avail_in == in_before) return "igzip made no progress";
    }
  }
  return {};
}

// zlib's levels 0 (stored) and 2-9.
std::string deflate_zlib(RowFilter& rows, int level, IdatSink& sink) {
  z_stream stream{};
  if (deflateInit(&stream, level) != Z_OK) return "zlib cannot start deflating";
  std::unique_ptr<z_stream, int (*)(z_stream*)> end(&stream, deflateEnd);
  std::vector<unsigned char> batch;
  while (!rows.done()) {
    const std::size_t size = rows.next(batch);
    stream.next_in = batch.data();
    stream.avail_in = uInt(size);
    const bool last = rows.done();
    for (;;) {
      stream.next_out = sink.space();
      stream.avail_out = uInt(sink.room());
      const int status = deflate(&stream, last ? Z_FINISH : Z_NO_FLUSH);
      if (status == Z_STREAM_ERROR) return "zlib failed to deflate";
      sink.wrote(sink.room() - stream.avail_out);
      if (last ? status == Z_STREAM_END : stream.avail_in == 0) break;
    }
  }
  return {};
}

}  // namespace

std::string encode_png(const PngPixels& pixels, int level, std::vector<unsigned char>& encoded) {
  if (pixels.channels < 1 || pixels.channels > 4)
    return fmt::format("PNG stores 1 to 4 channels, not {}", pixels.channels);
  if (pixels.width < 1 || pixels.height < 1) return "PNG cannot store an empty image";
  if (!pixels.bytes == !pixels.words) return "the PNG encoder needs either 8-bit or 16-bit samples";
  // igzip takes at most 4 GiB at a time, and a batch holds at least one row.
  if (row_bytes_of(pixels) >= (std::size_t(1) << 31))
    return fmt::format("{} pixels are too wide a row for the PNG encoder", pixels.width);
  if (level < 0 || level > 9) return fmt::format("PNG compression level {} is not 0-9", level);
  encoded.assign(kSignature, kSignature + sizeof kSignature);
  put_header(encoded, pixels);
  RowFilter rows(pixels);
  IdatSink sink{encoded};
  const std::string why = level == 1 ? deflate_igzip(rows, sink) : deflate_zlib(rows, level, sink);
  if (!why.empty()) return why;
  sink.flush();
  put_chunk(encoded, "IEND", nullptr, 0);
  return {};
}

}  // namespace skinbake
