#include "image/palette.h"

#include <algorithm>

namespace skinbake {
namespace {

constexpr int kBins = 32 * 32 * 32;

int bin_of(const std::uint8_t* p) {
  return (p[0] >> 3) << 10 | (p[1] >> 3) << 5 | (p[2] >> 3);
}
int channel(int bin, int c) {
  return (bin >> (10 - 5 * c)) & 31;
}

struct Box {
  std::vector<int> bins;  // occupied histogram bins
  std::uint64_t pixels = 0;
  int longest = 0, extent = 0;  // the channel to split along, and its range in bins
};

void measure(Box& box, const std::vector<std::uint32_t>& count) {
  int lo[3] = {31, 31, 31}, hi[3] = {0, 0, 0};
  box.pixels = 0;
  for (int bin : box.bins) {
    box.pixels += count[bin];
    for (int c = 0; c < 3; ++c) {
      lo[c] = std::min(lo[c], channel(bin, c));
      hi[c] = std::max(hi[c], channel(bin, c));
    }
  }
  box.longest = 0;
  for (int c = 1; c < 3; ++c)
    if (hi[c] - lo[c] > hi[box.longest] - lo[box.longest]) box.longest = c;
  box.extent = hi[box.longest] - lo[box.longest];
}

}  // namespace

PalettedImage median_cut(const std::uint8_t* rgb, std::size_t pixels) {
  std::vector<std::uint32_t> count(kBins, 0);
  std::vector<std::uint64_t> sum(kBins * 3, 0);  // exact colour sums, for the boxes' means
  for (std::size_t p = 0; p < pixels; ++p) {
    const int bin = bin_of(rgb + 3 * p);
    ++count[bin];
    for (int c = 0; c < 3; ++c) sum[bin * 3 + c] += rgb[3 * p + c];
  }
  std::vector<Box> boxes(1);
  for (int bin = 0; bin < kBins; ++bin)
    if (count[bin]) boxes[0].bins.push_back(bin);
  measure(boxes[0], count);
  // Split the most populous box that can still be split, at the pixel median of its longest side.
  while (boxes.size() < 256) {
    Box* widest = nullptr;
    for (Box& box : boxes)
      if (box.extent > 0 && box.bins.size() > 1 && (!widest || box.pixels > widest->pixels))
        widest = &box;
    if (!widest) break;
    const int c = widest->longest;
    std::sort(widest->bins.begin(), widest->bins.end(),
              [c](int a, int b) { return channel(a, c) < channel(b, c); });
    std::uint64_t seen = 0;
    size_t cut = 1;
    for (; cut < widest->bins.size(); ++cut) {
      seen += count[widest->bins[cut - 1]];
      if (2 * seen >= widest->pixels) break;
    }
    cut = std::clamp<size_t>(cut, 1, widest->bins.size() - 1);
    Box upper;
    upper.bins.assign(widest->bins.begin() + static_cast<long>(cut), widest->bins.end());
    widest->bins.resize(cut);
    measure(*widest, count);
    measure(upper, count);
    boxes.push_back(std::move(upper));
  }
  PalettedImage out;
  std::vector<std::uint8_t> index_of(kBins, 0);
  for (size_t b = 0; b < boxes.size(); ++b) {
    std::uint64_t total[3] = {0, 0, 0}, n = 0;
    for (int bin : boxes[b].bins) {
      index_of[bin] = static_cast<std::uint8_t>(b);
      n += count[bin];
      for (int c = 0; c < 3; ++c) total[c] += sum[bin * 3 + c];
    }
    if (n == 0) continue;
    out.palette[b] = 0xFF000000u | static_cast<std::uint32_t>((total[0] + n / 2) / n) << 16 |
                     static_cast<std::uint32_t>((total[1] + n / 2) / n) << 8 |
                     static_cast<std::uint32_t>((total[2] + n / 2) / n);
  }
  out.indices.resize(pixels);
  for (std::size_t p = 0; p < pixels; ++p) out.indices[p] = index_of[bin_of(rgb + 3 * p)];
  return out;
}

}  // namespace skinbake
