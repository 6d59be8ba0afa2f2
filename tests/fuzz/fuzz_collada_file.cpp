// skinbake's own COLLADA reader (pugixml): the checks that run before Assimp and the matrix-key
// tracks, in-process so that libFuzzer sees its coverage; then the key decomposition.
#include "anim/matrix_keys.h"
#include "core/error.h"
#include "fuzz_input.h"
#include "import/collada_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  const auto path = skinbake::fuzz::input_file(".dae", data, size);
  try {
    const skinbake::ColladaFile file = skinbake::read_collada_file(path.string());
    for (const skinbake::MatrixTrack& track : file.matrix_tracks) {
      skinbake::Channel channel;
      channel.path = skinbake::ChannelPath::kMatrix;
      channel.times = track.times;
      for (const glm::mat4& m : track.matrices)
        for (int c = 0; c < 4; ++c) channel.values.push_back(m[c]);
      if (channel.values.size() == channel.times.size() * 4)
        skinbake::split_matrix_channel(channel);
    }
  } catch (const skinbake::Error&) {
  }
  return 0;
}
