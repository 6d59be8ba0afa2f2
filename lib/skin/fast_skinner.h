// The fast CPU skinner: linear blend skinning with morph targets, in float, built for throughput
// on machines without a GPU (llvmpipe is slower than this). The reference (cpu_skinner.h) stays
// the double-precision truth; this one matches it within 1e-6 of the asset's diagonal
// (tests/unit/skin_fast_skinner_test.cpp).
//
// How: each mesh's vertices are reordered once into groups by influence count (1 ... 8), so that
// the inner loop of a group has no per-vertex branch; per vertex the joints' 3x4 skin matrices
// (and normal matrices, unless every joint of the frame is a rotation times one shared scale, when
// the blended skin matrix transforms the normal too) are blended with 16-float fused
// multiply-adds, which GCC vectorizes
// (two ymm FMAs per influence; the kernel is compiled for x86-64-v4, v3 and baseline and picked
// at run time: CpuKernel); vertex chunks and runs of frames are spread over a thread pool, and
// two consecutive frames share one pass over a chunk's inputs, on a palette that interleaves the
// two frames' matrices so that each vector holds a column of both. Morph targets are added as
// the kernel loads each vertex: one multiply-add per active target, for both frames of a pass.
// Positions alone, of meshes without morph targets, take blocks where eight vertices of a group
// share their joints: one vertex per lane, each joint's matrix rows times the eight vertices.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include <glm/glm.hpp>

#include "anim/sampler.h"
#include "core/thread_pool.h"
#include "scene/scene.h"

namespace skinbake {

// One frame's output: world-space positions (and unit normals, or zero where the input had none
// or normals were not asked for) of the selected meshes, concatenated in selection order.
struct FrameVertices {
  std::vector<glm::vec3> positions, normals;
};

// The builds of the skinning kernel, one per x86-64 level: AVX-512 (x86-64-v4), AVX2 + FMA
// (x86-64-v3), and the baseline every x86-64 CPU runs.
enum class CpuKernel { kAvx512, kAvx2, kBaseline };
// Whether this CPU (and its OS) runs `kernel`.
bool cpu_runs(CpuKernel kernel);
// The builds this CPU runs, best first (always ending in kBaseline).
std::vector<CpuKernel> supported_cpu_kernels();
// "x86-64-v4 (AVX-512)", "x86-64-v3 (AVX2)", "x86-64 (baseline)".
const char* cpu_kernel_name(CpuKernel kernel);

class FastSkinner {
 public:
  // Prepares `meshes` (indices into scene.meshes; skinned and rigid alike) of `scene`, which must
  // outlive the skinner. `normals`: also produce normals. Work runs on `pool`, with `kernel`, one
  // of supported_cpu_kernels() (the best one unless a test picks another).
  FastSkinner(const Scene& scene, const std::vector<int>& meshes, bool normals, ThreadPool& pool,
              CpuKernel kernel = supported_cpu_kernels().front());
  ~FastSkinner();

  std::size_t vertices() const { return vertices_; }
  // How many of them are skinned eight at a time, in blocks that share one joint set (positions
  // alone, meshes without morph targets: fast_skinner.cpp, skin_blocks).
  std::size_t block_vertices() const { return block_vertices_; }
  CpuKernel kernel() const { return kernel_; }

  // Starts skinning one frame per pose into `out` (resized to poses.size()) and returns; `poses`
  // and `out` must stay untouched until wait(). The skin matrices are computed here, in double,
  // then rounded to float.
  void start(const std::vector<Pose>& poses, std::vector<FrameVertices>& out);
  void wait();

 private:
  struct Prepared;
  // Index into FrameInput::palettes of the palette prepared mesh `prepared` uses.
  std::size_t palette_slot(std::size_t prepared) const;
  const Scene& scene_;
  ThreadPool& pool_;
  bool normals_;
  CpuKernel kernel_;
  std::size_t vertices_ = 0, block_vertices_ = 0;
  std::vector<Prepared> meshes_;
  struct Chunk {
    int mesh;
    std::size_t begin, end;
  };
  std::vector<Chunk> chunks_;
  // The palette slots of meshes skinned in blocks, each once: start() splats their palettes.
  std::vector<std::size_t> block_slots_;
  // Per frame of the running batch: the palettes (per skin, then per rigid mesh), whether each
  // palette's normals may come from its skin matrices, and every prepared mesh's active morph
  // targets.
  struct FrameInput {
    std::vector<std::vector<float>> palettes;
    std::vector<std::vector<float>> pair_palettes;  // each interleaved with the next frame's
    // The same rows as eight-float splats, for the slots of meshes skinned in blocks (or empty).
    std::vector<std::vector<float>> block_palettes;
    std::vector<char> normals_from_skin;
    std::vector<std::vector<std::pair<int, float>>> targets;
  };
  std::vector<FrameInput> inputs_;
  // Whether frames `a` and `b` take `chunk`'s normals the same way, so that one pass skins both
  // (each morphed by its own weights).
  bool pairable(const Chunk& chunk, const FrameInput& a, const FrameInput& b) const;
  // Skins one chunk for `count` consecutive frames (1, or 2 when pairable holds): inputs[f]
  // into frames[f]. Nothing here may need the dynamic loader's lock (no thread_local: its first
  // use registers a destructor under it, and a render's camera pass then waited for all of the
  // image codec's dlopen() on another thread, 0.3-0.4 s: render_sequence.cpp).
  void skin_chunk(const Chunk& chunk, const FrameInput* inputs, FrameVertices* frames,
                  int count) const;
};

}  // namespace skinbake
