#include "render/contact_sheet.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "image/image_io.h"

namespace skinbake {

namespace {
constexpr int kSheetWidth = 2048;     // the most pixels across
constexpr float kBackground = 0.02f;  // linear: a dark grey between and under the tiles
}  // namespace

ContactSheet::ContactSheet(const std::vector<int>& frames, int tiles, int width, int height,
                           double fps)
    : frame_w_(width), frame_h_(height), fps_(fps) {
  const int count = static_cast<int>(frames.size());
  const int chosen = std::clamp(tiles, 1, std::max(1, count));
  for (int i = 0; i < chosen && count > 0; ++i) {
    // Evenly spaced, the first and the last frame included.
    const int at =
        chosen == 1 ? 0 : static_cast<int>(std::lround(i * (count - 1.0) / (chosen - 1)));
    if (!chosen_.empty() && chosen_.back() == frames[at]) continue;
    tile_of_[frames[at]] = static_cast<int>(chosen_.size());
    chosen_.push_back(frames[at]);
  }
  const int n = std::max(1, static_cast<int>(chosen_.size()));
  columns_ = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(n))));
  rows_ = (n + columns_ - 1) / columns_;
  tile_w_ = std::max(1, std::min(width, kSheetWidth / columns_));
  tile_h_ =
      std::max(1, static_cast<int>(std::lround(static_cast<double>(height) * tile_w_ / width)));
  label_h_ = std::clamp(tile_h_ / 8, 14, 32);
  sheet_.width = columns_ * tile_w_;
  sheet_.height = rows_ * (tile_h_ + label_h_);
  sheet_.rgba.assign(static_cast<size_t>(sheet_.width) * sheet_.height * 4, kBackground);
  for (size_t p = 3; p < sheet_.rgba.size(); p += 4) sheet_.rgba[p] = 1.0f;
}

void ContactSheet::add(int frame, const Image& image) {
  const auto it = tile_of_.find(frame);
  if (it == tile_of_.end()) return;
  const int x0 = (it->second % columns_) * tile_w_;
  const int y0 = (it->second / columns_) * (tile_h_ + label_h_);
  for (int ty = 0; ty < tile_h_; ++ty) {
    const int sy0 = ty * frame_h_ / tile_h_, sy1 = std::max(sy0 + 1, (ty + 1) * frame_h_ / tile_h_);
    for (int tx = 0; tx < tile_w_; ++tx) {
      const int sx0 = tx * frame_w_ / tile_w_,
                sx1 = std::max(sx0 + 1, (tx + 1) * frame_w_ / tile_w_);
      float sum[4] = {0, 0, 0, 0};
      for (int sy = sy0; sy < sy1; ++sy)
        for (int sx = sx0; sx < sx1; ++sx)
          for (int c = 0; c < 4; ++c)
            sum[c] += image.rgba[(static_cast<size_t>(sy) * frame_w_ + sx) * 4 + c];
      const float n = static_cast<float>((sy1 - sy0) * (sx1 - sx0));
      float* out = &sheet_.rgba[(static_cast<size_t>(y0 + ty) * sheet_.width + x0 + tx) * 4];
      // Over the sheet's background, so a transparent render stays readable.
      const float alpha = sum[3] / n;
      for (int c = 0; c < 3; ++c) out[c] = sum[c] / n + kBackground * (1.0f - alpha);
      out[3] = 1.0f;
    }
  }
}

Image ContactSheet::finish() {
  const int text = std::max(9, label_h_ * 2 / 3);
  for (size_t i = 0; i < chosen_.size(); ++i) {
    const int x0 = static_cast<int>(i % columns_) * tile_w_;
    const int y0 = static_cast<int>(i / columns_) * (tile_h_ + label_h_) + tile_h_;
    draw_text(sheet_, x0 + 4, y0 + label_h_ - (label_h_ - text) / 2 - text / 5,
              fmt::format("frame {}  {:.3f} s", chosen_[i], chosen_[i] / fps_), text,
              glm::vec4(0.8f, 0.8f, 0.8f, 1.0f));
  }
  return std::move(sheet_);
}

}  // namespace skinbake
