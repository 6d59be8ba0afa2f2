#include "anim/frame_range.h"

#include <gtest/gtest.h>

#include "core/error.h"

namespace skinbake {
namespace {

TEST(AnimFrameRange, DefaultCoversZeroToTheLastKeyIncluded) {
  EXPECT_EQ(frame_range(2.0, 30.0, "").last, 60);
  EXPECT_EQ(frame_range(2.0, 30.0, "").first, 0);
  EXPECT_EQ(frame_range(2.0, 30.0, "").count(), 61);
  // A float32 duration a hair under the frame still includes it.
  EXPECT_EQ(frame_range(static_cast<float>(59.0 / 30.0) - 1e-7f, 30.0, "").last, 59);
  EXPECT_EQ(frame_range(0.7083333f, 30.0, "").last,
            21);                                  // 21.25 frames: frame 21 is the last inside
  EXPECT_EQ(frame_range(0.0, 30.0, "").last, 0);  // a static clip is one frame
}

TEST(AnimFrameRange, ParsesInclusiveRanges) {
  FrameRange r = frame_range(10.0, 24.0, "12-48");
  EXPECT_EQ(r.first, 12);
  EXPECT_EQ(r.last, 48);
  EXPECT_EQ(r.count(), 37);
  EXPECT_DOUBLE_EQ(r.time(12), 0.5);
  r = frame_range(10.0, 24.0, "7");
  EXPECT_EQ(r.first, 7);
  EXPECT_EQ(r.last, 7);
}

TEST(AnimFrameRange, RejectsNegativeFramesAndRangesPastTheLimits) {
  for (const char* bad : {"-3-2", "-5--2", "-1", "0-99999999", "0-1000000"})
    EXPECT_THROW(frame_range(10.0, 24.0, bad), InputError) << bad;
  EXPECT_EQ(frame_range(10.0, 24.0, "0-999999").count(), kMaxFrames);
  // --fps 1e300 used to overflow the frame count ("frames 0--2147483648").
  EXPECT_THROW(frame_range(10.0, 1e300, ""), InputError);
  EXPECT_THROW(frame_range(10.0, 1001.0, ""), InputError);
  EXPECT_THROW(frame_range(1e9, 1000.0, ""), InputError);  // a 1e9 s clip
  EXPECT_EQ(frame_range(10.0, 1000.0, "").last, 10000);
}

TEST(AnimFrameRange, RejectsMalformedRangesAndRates) {
  for (const char* bad : {"a-b", "1-", "5-2", "1-2-3", "1.5-3", " 1-2"})
    EXPECT_THROW(frame_range(1.0, 30.0, bad), InputError) << bad;
  EXPECT_THROW(frame_range(1.0, 0.0, ""), InputError);
  EXPECT_THROW(frame_range(1.0, -24.0, ""), InputError);
}

TEST(AnimFrameRange, SelectsClipsByNameOrIndex) {
  Scene scene;
  scene.source = "x.gltf";
  scene.clips.resize(3);
  scene.clips[0].name = "Survey";
  scene.clips[1].name = "Walk";
  scene.clips[2].name = "2";  // a name that looks like an index wins over the index
  EXPECT_EQ(select_clip(scene, ""), 0);
  EXPECT_EQ(select_clip(scene, "Walk"), 1);
  EXPECT_EQ(select_clip(scene, "1"), 1);
  EXPECT_EQ(select_clip(scene, "2"), 2);
  EXPECT_EQ(select_clip(scene, "0"), 0);
  try {
    select_clip(scene, "Run");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("Walk"), std::string::npos) << e.what();
  }
  EXPECT_THROW(select_clip(scene, "3"), InputError);
  Scene empty;
  EXPECT_EQ(select_clip(empty, ""), std::nullopt);
  EXPECT_THROW(select_clip(empty, "0"), InputError);
}

}  // namespace
}  // namespace skinbake
