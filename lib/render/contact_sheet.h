// A contact sheet: up to N evenly spaced frames of a render in a grid, each scaled down into its
// tile and labelled with its frame number and time, for a look at a whole clip in one image.
#pragma once

#include <map>
#include <vector>

#include "image/image.h"

namespace skinbake {

class ContactSheet {
 public:
  // `frames`: the frames the render draws, in order; `tiles`: at most this many (>= 1). Tiles
  // keep the frames' aspect, at most 2048 pixels across the sheet in all.
  ContactSheet(const std::vector<int>& frames, int tiles, int width, int height, double fps);

  bool wants(int frame) const { return tile_of_.count(frame) != 0; }
  // Scales `image` (a frame it wants) down into its tile: each tile pixel averages the frame
  // pixels it covers, in linear light.
  void add(int frame, const Image& image);
  // The sheet, with the labels drawn (image_io.h draw_text; throws OutputError without the font).
  Image finish();

  const std::vector<int>& frames() const { return chosen_; }
  int columns() const { return columns_; }
  int rows() const { return rows_; }
  int tile_width() const { return tile_w_; }
  int tile_height() const { return tile_h_; }
  int label_height() const { return label_h_; }

 private:
  std::vector<int> chosen_;
  std::map<int, int> tile_of_;
  int columns_ = 1, rows_ = 1, frame_w_, frame_h_, tile_w_ = 1, tile_h_ = 1, label_h_ = 0;
  double fps_;
  Image sheet_;
};

}  // namespace skinbake
