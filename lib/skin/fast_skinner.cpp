#include "skin/fast_skinner.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>
#include <immintrin.h>

#include "anim/pose.h"
#include "core/error.h"
#include "skin/morph.h"
#include "skin/skin_weights.h"

namespace skinbake {

namespace {

// A palette entry: the skin matrix's four columns (x, y, z, translation; 4 floats each, the
// fourth lane 0), then the normal matrix's three columns, then padding: 32 floats, so that one
// entry is two 64-byte lines and blending is whole-vector work.
constexpr int kEntry = 32;
// A pair entry: one joint's entries of two consecutive frames, column by column, each column as
// eight floats (the first frame's four, then the second's): the skin matrix's four columns, then
// the normal matrix's three, then padding. Two frames skinned in one pass then blend, transform
// and normalize in full eight-float vectors, with no lane shuffles (skin_pair).
constexpr int kPairEntry = 64;
// Floats after each vertex array: the kernel loads a vertex's three floats as eight.
constexpr std::size_t kPadding = 5;
// Vertices per chunk, the unit a thread takes: at most kMaxChunkVertices, whose inputs stay in
// the L2 cache for a task's run of frames, and at least kMinChunkVertices, a floor that keeps a
// task's fixed costs small against its vertices; in between, small enough to give every thread
// kChunksPerThread chunks (chunk_vertices). Powers of two, so whole normal blocks (kNormalBlock).
constexpr std::size_t kMaxChunkVertices = 8192, kMinChunkVertices = 1024, kChunksPerThread = 4;
constexpr std::size_t kFramesPerTask = 8;

void store_entry(const glm::dmat4& m, float* entry) {
  const glm::dmat3 n = glm::transpose(glm::inverse(glm::dmat3(m)));
  std::fill(entry, entry + kEntry, 0.0f);
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 3; ++r) entry[4 * c + r] = static_cast<float>(m[c][r]);
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r) entry[16 + 4 * c + r] = static_cast<float>(n[c][r]);
}

// Interleaves palettes `a` and `b` (of kEntry floats an entry) column by column into `pair`.
void interleave_palettes(const std::vector<float>& a, const std::vector<float>& b,
                         std::vector<float>& pair) {
  const std::size_t entries = a.size() / kEntry;
  pair.assign(entries * kPairEntry, 0.0f);
  for (std::size_t j = 0; j < entries; ++j)
    for (int column = 0; column < 7; ++column)
      for (int r = 0; r < 4; ++r) {
        pair[kPairEntry * j + 8 * column + r] = a[kEntry * j + 4 * column + r];
        pair[kPairEntry * j + 8 * column + 4 + r] = b[kEntry * j + 4 * column + r];
      }
}

// Whether every matrix's 3x3 is a similarity (a rotation, maybe mirrored, times a scale) of one
// shared scale s. Then inverseTranspose(A) = A / s^2 for each, so the blend of the normal
// matrices is the blend of the skin matrices over s^2, which normalization cancels. Rigid joints
// and a global scale (Mixamo's 0.01) pass; a joint scaled on its own fails, and takes the normal
// matrices. Matrices built from float data are similarities to about 1e-7; a deviation of the
// tolerance turns the normal by about that much (radians), under the tests' 1e-5.
bool similarities_of_one_scale(const std::vector<glm::dmat4>& skin) {
  constexpr double kTolerance = 1e-6;
  double scale2 = -1;
  for (const glm::dmat4& m : skin) {
    const glm::dmat3 a(m);
    const glm::dmat3 gram = glm::transpose(a) * a;
    const double s2 = (gram[0][0] + gram[1][1] + gram[2][2]) / 3;
    if (!(s2 > 0)) return false;
    if (scale2 < 0) scale2 = s2;
    if (std::abs(s2 - scale2) > kTolerance * scale2) return false;
    for (int c = 0; c < 3; ++c)
      for (int r = 0; r < 3; ++r)
        if (std::abs(gram[c][r] - (c == r ? s2 : 0.0)) > kTolerance * s2) return false;
  }
  return true;
}

// Frames a span skins at once: a task's frames share a chunk's inputs, so that two frames per
// pass read each vertex's joints, weights, position and morph deltas once for both (loads were
// the loop's bound: 18 per vertex at 4 influences, 13 per vertex and frame for two; perf
// annotate), and transform both in eight-lane vectors (kPairEntry).
constexpr int kFramesAtOnce = 2;

// One morph target's deltas of one kind (positions or normals) in a span, with its weight in
// each frame of the pass: the kernel adds weight * delta to each vertex's position (normal) as it
// loads it (SPEC.md: morphed, then skinned). Each weight fills four lanes, so that one load gives
// a single frame's (lanes 0-3) or a pair's (frame 0 low, frame 1 high). A target active in one
// frame of a pair only has weight 0 in the other, which then adds 0 * delta: exactly nothing, as
// no sum in the kernel is -0 (prepared vertices are never -0: FastSkinner's gather), so that the
// frame keeps the bits of being skinned alone.
struct MorphDeltas {
  alignas(32) float weights[2 * 4];
  const float* deltas;  // 3 per vertex from the span's first, then kPadding floats
};
// A span's targets with deltas of one kind.
struct Morph {
  const MorphDeltas* deltas;
  int count;
};

// What one chunk of one group needs, for `frames` (1 or kFramesAtOnce) frames. Vertices are in
// prepared order; `outputs` maps them back.
struct Span {
  int frames;
  // The frame's palette (kEntry floats a joint), or for two frames both interleaved (kPairEntry).
  const float* palette;
  // `influences` per vertex: each joint's palette entry as a float offset (kEntry * joint), so
  // that the kernel adds it to the palette without widening or scaling an index (four
  // instructions less per influence than a 16-bit joint index: perf annotate); twice that in a
  // pair palette, which the addressing scales for free.
  const std::uint32_t* entries;
  const float* weights;  // `influences` per vertex
  // 3 per vertex, before morphing (normals: or null), then kPadding floats.
  const float* positions;
  const float* normals;
  // The morph targets active in any of the frames, each with deltas of that kind; none when the
  // frames are not morphed (they then take the kernels without morph loops: skin_kernel_*).
  Morph position_morph, normal_morph;
  // Every frame's palette joints are similarities of one scale, so that each normal matrix is
  // the skin matrix over that scale squared: normals then come from the blended skin matrix.
  bool normals_from_skin;
  // Per vertex, where its output position (and normal) is, as a byte offset into out_positions
  // (out_normals): 12 times its mesh vertex index, stored there without scaling an index (with
  // the loop unrolled twice, 13 % more vertices a second at 4 influences on one thread, 17 % with
  // normals at 8; neither change alone measured beyond the noise: skinner_bench).
  const std::uint32_t* outputs;
  std::size_t count;
  glm::vec3* out_positions[kFramesAtOnce];  // per frame, at outputs[]
  glm::vec3* out_normals[kFramesAtOnce];    // per frame, at outputs[], or null
};

// Eight floats as one value: GCC's vector extension, one ymm register under AVX2 and AVX-512
// and two xmm otherwise, so the blend below is vector code on every target by construction
// rather than by the auto-vectorizer's choice. A palette entry's sixteen floats are two of them
// (columns 0-1 and 2-3): sixteen-float vectors, one zmm under AVX-512, made GCC build every
// weight's splat through the stack under AVX2, and the stalled store forwarding made skinning
// with normals twenty times slower on AVX2-only CPUs (AMD EPYC; perf annotate).
typedef float Float8 __attribute__((vector_size(32)));
typedef float Float4 __attribute__((vector_size(16)));
// Float8 never crosses a call (everything below is inlined into skin_kernel), so GCC's note
// that passing it by value depends on AVX would not apply; the helpers take references anyway,
// which keeps the note out of the build log.
#pragma GCC diagnostic ignored "-Wpsabi"

inline __attribute__((always_inline)) Float8 load8(const float* p) {
  Float8 v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
inline __attribute__((always_inline)) Float4 load4(const float* p) {
  Float4 v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
// The four floats at p in both halves. GCC 12 makes this a 16-byte load and a vperm2f128, not
// one vbroadcastf128; built element by element instead, the kernels got four scalar loads and
// inserts for it, though a lone function got the broadcast.
inline __attribute__((always_inline)) Float8 twice(const float* p) {
  const Float4 v = load4(p);
  return __builtin_shufflevector(v, v, 0, 1, 2, 3, 0, 1, 2, 3);
}

// Vertex i's (x, y, z) of one frame in the first three lanes (the fourth is the next vertex's
// x: the arrays end in kPadding floats), plus each of `count` targets' weight times delta, in
// the targets' order: one multiply-add a target, in the kernel. A pass of its own used to write a
// morphed copy of each chunk for the kernel to read back; adding the deltas here made the 1 M
// sheet's morphed frames 1.20-1.25x as fast with one target and 1.8-2.1x with eight, positions
// only (bench/PERFORMANCE.md "Morph targets added in the kernel").
template <bool kMorphed>
inline __attribute__((always_inline)) Float4 morphed4(const float* base, const Morph& m,
                                                      std::size_t i) {
  Float4 v = load4(base + 3 * i);
  if constexpr (kMorphed)
    for (int t = 0; t < m.count; ++t)
      v += load4(m.deltas[t].weights) * load4(m.deltas[t].deltas + 3 * i);
  return v;
}

// v * w, rounded before anything adds to it: a blend's first term, so that the multiply-add of
// the next one is the only contraction GCC can make. Left free, it fused the first product in
// some instances of skin_span and the second in others, and a frame skinned in a pair differed in
// the last bit from the same frame skinned alone, so that a frame's vertices depended on the
// frame range (CesiumMan, the tube: hundreds of vertices a frame). Clang 14 (the fuzz build's)
// has no such builtin and needs none: it contracts within one expression only
// (-ffp-contract=on), and this product is an expression of its own.
// One template for the eight-lane blends and the four-lane transforms of single frames.
template <typename Vector, typename Weight>
inline __attribute__((always_inline)) Vector scaled(const Vector& v, Weight w) {
#if __has_builtin(__builtin_assoc_barrier)
  return __builtin_assoc_barrier(v * w);
#else
  return v * w;
#endif
}

// Transforms by a blended matrix whose columns are the halves of lo (c0 c1) and hi (c2 c3), in
// four-lane multiply-adds of each coordinate broadcast to every lane: no cross-lane shuffle,
// which CPUs that split 256-bit operations in two (Zen 1) run as several micro-ops each
// (4-influence normals on the 1 M-vertex mesh 97 -> 118 M on two threads: bench/PERFORMANCE.md).
// Their order is skin_pair's, lane for lane.
inline __attribute__((always_inline)) Float4 low_half(const Float8& v) {
  return __builtin_shufflevector(v, v, 0, 1, 2, 3);
}
inline __attribute__((always_inline)) Float4 high_half(const Float8& v) {
  return __builtin_shufflevector(v, v, 4, 5, 6, 7);
}
// The point c3 + c0 * x + c1 * y + c2 * z, for (x, y, z) in the first lanes of `xyz`: one load a
// vertex, its coordinates spread by in-lane shuffles (skin_pair says why).
inline __attribute__((always_inline)) Float4 transform_point(const Float8& lo, const Float8& hi,
                                                             const Float4& xyz) {
  Float4 r = high_half(hi) + low_half(lo) * __builtin_shufflevector(xyz, xyz, 0, 0, 0, 0);
  r += high_half(lo) * __builtin_shufflevector(xyz, xyz, 1, 1, 1, 1);
  r += low_half(hi) * __builtin_shufflevector(xyz, xyz, 2, 2, 2, 2);
  return r;
}
// The direction c0 * x + c1 * y + c2 * z, each coordinate broadcast from memory.
inline __attribute__((always_inline)) Float4 transform_direction(const Float8& lo, const Float8& hi,
                                                                 const float* xyz) {
  // A product of its own, so that the next line's multiply-add is the only contraction.
  Float4 r = scaled(low_half(lo), xyz[0]);
  r += high_half(lo) * xyz[1];
  r += low_half(hi) * xyz[2];
  return r;
}
// The same for (x, y, z) in the first lanes of `xyz` (a morphed normal), spread by shuffles.
inline __attribute__((always_inline)) Float4 transform_direction(const Float8& lo, const Float8& hi,
                                                                 const Float4& xyz) {
  Float4 r = scaled(low_half(lo), __builtin_shufflevector(xyz, xyz, 0, 0, 0, 0));
  r += high_half(lo) * __builtin_shufflevector(xyz, xyz, 1, 1, 1, 1);
  r += low_half(hi) * __builtin_shufflevector(xyz, xyz, 2, 2, 2, 2);
  return r;
}

// Normals: kNone, kOwnMatrix (the palette's normal matrices blended too), kFromSkin (the blended
// skin matrix's 3x3, exact when Span::normals_from_skin holds, and half the blending work).
enum Normals { kNone, kOwnMatrix, kFromSkin };

// Vertices per block: the normals of a block are transformed first and normalized after, in
// loops of their own. Inline, each vertex's square root and division sat at the end of a chain
// too long for the CPU to overlap the next vertex's blend with it; scalar, they cost more than
// the blend (perf annotate): the block's inverse lengths are eight-wide (inverse_lengths). 64,
// not 16: a block's normalization is one dependency chain of about 40 cycles per eight normals,
// and with eight of them in flight instead of two the CPU overlaps them (skinner_bench, one
// thread, every case with normals 11-15 % faster than at 16; 32 and 128 in between).
constexpr std::size_t kNormalBlock = 64;

// Pairwise sums within each half: (a0+a1, a2+a3, b0+b1, b2+b3 | a4+a5, a6+a7, b4+b5, b6+b7),
// AVX's vhaddps.
inline __attribute__((always_inline)) Float8 pair_sums(const Float8& a, const Float8& b) {
  return __builtin_shufflevector(a, b, 0, 2, 8, 10, 4, 6, 12, 14) +
         __builtin_shufflevector(a, b, 1, 3, 9, 11, 5, 7, 13, 15);
}

// 1 / |v| for a block of vectors (x, y, z, 0), 0 where |v| is 0, eight at a time: squared lengths
// by two rounds of pair sums over four registers of two vectors each, then one square root and
// one division for all eight (GCC turns per-lane square roots into vsqrtps with -fno-math-errno;
// a plain loop over the block stayed scalar).
// `count` is rounded up to eight; the vectors past it are read, never used.
inline __attribute__((always_inline)) void inverse_lengths(const Float4* v, std::size_t count,
                                                           float* inverse) {
  for (std::size_t b = 0; b < count; b += 8) {
    const float* f = reinterpret_cast<const float*>(v + b);
    Float8 p[4];
    for (int k = 0; k < 4; ++k) p[k] = load8(f + 8 * k), p[k] *= p[k];
    // (|v0|², |v2|², |v4|², |v6|² | |v1|², |v3|², |v5|², |v7|²), then back in order.
    const Float8 mixed = pair_sums(pair_sums(p[0], p[1]), pair_sums(p[2], p[3]));
    const Float8 x = __builtin_shufflevector(mixed, mixed, 0, 4, 1, 5, 2, 6, 3, 7);
    Float8 root;
    for (int lane = 0; lane < 8; ++lane) root[lane] = std::sqrt(x[lane]);
    const Float8 selected = x > 0.0f ? 1.0f / root : Float8{};
    std::memcpy(inverse + b, &selected, sizeof selected);
  }
}

// The output vector at byte offset `offset` (Span::outputs).
inline __attribute__((always_inline)) glm::vec3& at(glm::vec3* base, std::uint32_t offset) {
  return *reinterpret_cast<glm::vec3*>(reinterpret_cast<char*>(base) + offset);
}

// Skins a one-frame span: K influences per vertex, normals as kNormals says, morph targets
// added with kMorphed.
template <int K, Normals kNormals, bool kMorphed>
inline __attribute__((always_inline)) void skin_span(const Span& s) {
  // Locals, not s's members, in the loops: the output stores could alias s as far as the
  // compiler knows, and it reloaded every pointer after each of them.
  const std::uint32_t* const outputs = s.outputs;
  const float* const normals = s.normals;
  const float* const positions = s.positions;
  const Morph position_morph = s.position_morph, normal_morph = s.normal_morph;
  const float* const palette = s.palette;
  glm::vec3* const out_positions = s.out_positions[0];
  glm::vec3* const out_normals = s.out_normals[0];
  // Past a short last block the entries are stale: normalized with the rest, never stored.
  Float4 unnormalized[kNormalBlock] = {};
  float inverse[kNormalBlock];
  // Vertex i's normal transformed by the blended columns lo (c0 c1) and hi (c2 c3).
  auto direction = [&](const Float8& lo, const Float8& hi, std::size_t i)
      __attribute__((always_inline)) {
    if constexpr (kMorphed)
      return transform_direction(lo, hi, morphed4<true>(normals, normal_morph, i));
    else
      return transform_direction(lo, hi, normals + 3 * i);
  };
  // Positions only: the whole span is one block.
  const std::size_t block_size = kNormals == kNone ? s.count : kNormalBlock;
  for (std::size_t block = 0; block < s.count; block += block_size) {
    const std::size_t block_end = std::min(s.count, block + block_size);
    // Two vertices an iteration: half the loop's increments and compare per vertex (Span::outputs).
#pragma GCC unroll 2
    for (std::size_t i = block; i < block_end; ++i) {
      const std::uint32_t* entries = s.entries + K * i;
      const float* weights = s.weights + K * i;
      // m: the blended skin matrix's columns; nm: the blended normal matrix's.
      const float* first = palette + entries[0];
      // One influence: its normalized weight is exactly 1 (w / w), so the entry is the matrix.
      Float8 m_lo = load8(first), m_hi = load8(first + 8), nm_lo, nm_hi;
      if constexpr (K > 1) m_lo = scaled(m_lo, weights[0]), m_hi = scaled(m_hi, weights[0]);
      if constexpr (kNormals == kOwnMatrix) {
        nm_lo = load8(first + 16), nm_hi = load8(first + 24);
        if constexpr (K > 1) nm_lo = scaled(nm_lo, weights[0]), nm_hi = scaled(nm_hi, weights[0]);
      }
      for (int k = 1; k < K; ++k) {
        const float w = weights[k];
        const float* entry = palette + entries[k];
        m_lo += w * load8(entry);
        m_hi += w * load8(entry + 8);
        if constexpr (kNormals == kOwnMatrix) {
          nm_lo += w * load8(entry + 16);
          nm_hi += w * load8(entry + 24);
        }
      }
      const Float4 xyz = morphed4<kMorphed>(positions, position_morph, i);
      const Float4 p = transform_point(m_lo, m_hi, xyz);
      at(out_positions, outputs[i]) = glm::vec3(p[0], p[1], p[2]);
      // Each n's fourth lane is 0: every palette column's is.
      if constexpr (kNormals == kOwnMatrix)
        unnormalized[i - block] = direction(nm_lo, nm_hi, i);
      else if constexpr (kNormals == kFromSkin)
        unnormalized[i - block] = direction(m_lo, m_hi, i);
    }
    if constexpr (kNormals != kNone) {
      inverse_lengths(unnormalized, block_end - block, inverse);
      for (std::size_t i = block; i < block_end; ++i) {
        const Float4 n = unnormalized[i - block] * inverse[i - block];
        at(out_normals, outputs[i]) = glm::vec3(n[0], n[1], n[2]);
      }
    }
  }
}

// Whether the vertices i..i+3 (of a span, end `end`) have consecutive outputs: then their
// outputs are 48 bytes of each frame's array, stored as three pieces (store_piece). A span's
// outputs increase (a group keeps the mesh's order), so a difference of three vertices means four
// in a row: every vertex of a mesh whose vertices all have one influence count, and the runs of
// a group elsewhere.
inline __attribute__((always_inline)) bool four_in_a_row(const std::uint32_t* outputs,
                                                         std::size_t i, std::size_t end) {
  return i + 4 <= end && outputs[i + 3] - outputs[i] == 3 * sizeof(glm::vec3);
}

// The k-th of the three 16-byte pieces of four consecutive vectors a, b, c, d (x, y, z in the
// first three lanes of each half): (a0 a1 a2 b0), (b1 b2 c0 c1), (c2 d0 d1 d2), made from the two
// vectors it spans, so that a pass keeps no more than two of them live (all four, or the pieces
// staged in memory, made GCC spill the blend's registers). The low half goes to `out0`, the high
// half to `out1`, both at byte 16 * k of four vectors' outputs. Each 12-byte vector stored alone
// is two stores (8 + 4 bytes), so four vertices of a two-frame pass made sixteen stores where
// these make six: on Zen 2, which stores once a cycle, BrainStem's positions 1.46x as fast
// (bench/PERFORMANCE.md "Four vertices in three stores").
template <int k>
inline __attribute__((always_inline)) void store_piece(const Float8& u, const Float8& v,
                                                       glm::vec3* out0, glm::vec3* out1) {
  Float8 piece;
  if constexpr (k == 0) piece = __builtin_shufflevector(u, v, 0, 1, 2, 8, 4, 5, 6, 12);
  if constexpr (k == 1) piece = __builtin_shufflevector(u, v, 1, 2, 8, 9, 5, 6, 12, 13);
  if constexpr (k == 2) piece = __builtin_shufflevector(u, v, 2, 8, 9, 10, 6, 12, 13, 14);
  const Float4 lo = low_half(piece), hi = high_half(piece);
  std::memcpy(reinterpret_cast<char*>(out0) + 16 * k, &lo, sizeof lo);
  std::memcpy(reinterpret_cast<char*>(out1) + 16 * k, &hi, sizeof hi);
}

// Vertex i's (x, y, z) of both frames of a pair, morphed as morphed4 says, lane for lane the same
// operations: frame 0's in the low half, frame 1's in the high (MorphDeltas::weights). Unrolled
// twice: the loop's own instructions are three of a target's seven, and at eight targets the
// unrolled loop measured 1.04-1.16x as fast (the order of the additions is the same).
inline __attribute__((always_inline)) Float8 morphed8(const float* base, const Morph& m,
                                                      std::size_t i) {
  Float8 v = twice(base + 3 * i);
#pragma GCC unroll 2
  for (int t = 0; t < m.count; ++t)
    v += load8(m.deltas[t].weights) * twice(m.deltas[t].deltas + 3 * i);
  return v;
}

// Coordinate c of a vertex for both frames of a pass: lane c of the low half in all eight lanes,
// or with kMorphed (each half its own frame's morphed vertex: morphed8) lane c of each half
// across that half, a shuffle within the halves.
template <int c, bool kMorphed>
inline __attribute__((always_inline)) Float8 spread(const Float8& v) {
  if constexpr (kMorphed)
    return __builtin_shufflevector(v, v, c, c, c, c, c + 4, c + 4, c + 4, c + 4);
  return __builtin_shufflevector(v, v, c, c, c, c, c, c, c, c);
}

// skin_span for two frames at once on their interleaved palette (kPairEntry): every vector holds
// one column of both frames, so each transform is three eight-lane multiply-adds for the two
// frames, where two single frames take three four-lane ones each and two lane shuffles. Per lane
// the same operations in the same order as skin_span, so each frame's bits are those of skinning
// it alone (tested). kMorphed: each frame's positions and normals morphed by its own weights.
template <int K, Normals kNormals, bool kMorphed>
inline __attribute__((always_inline)) void skin_pair(const Span& s) {
  const std::uint32_t* const outputs = s.outputs;
  const float* const normals = s.normals;
  const float* const positions = s.positions;
  const Morph position_morph = s.position_morph, normal_morph = s.normal_morph;
  const float* const palette = s.palette;
  const std::uint32_t* const span_entries = s.entries;
  const float* const span_weights = s.weights;
  glm::vec3* const out_positions[2] = {s.out_positions[0], s.out_positions[1]};
  glm::vec3* const out_normals[2] = {s.out_normals[0], s.out_normals[1]};
  // Per vertex the two frames' normals (x, y, z, 0) side by side, normalized after the block.
  Float8 unnormalized[kNormalBlock] = {};
  float inverse[2 * kNormalBlock];
  const std::size_t block_size = kNormals == kNone ? s.count : kNormalBlock;
  for (std::size_t block = 0; block < s.count; block += block_size) {
    const std::size_t block_end = std::min(s.count, block + block_size);
    // One vertex of the block for both frames: its position (frame 0 in the low half, frame 1
    // in the high), its normals into `unnormalized`.
    auto vertex = [&](std::size_t i) __attribute__((always_inline)) {
      const std::uint32_t* entries = span_entries + K * i;
      const float* weights = span_weights + K * i;
      // Span::entries count kEntry floats a joint; pair entries are twice as long.
      const float* first = palette + 2 * std::size_t{entries[0]};
      Float8 m[4], nm[3];
      for (int c = 0; c < 4; ++c) {
        m[c] = load8(first + 8 * c);
        if constexpr (K > 1) m[c] = scaled(m[c], weights[0]);
      }
      if constexpr (kNormals == kOwnMatrix)
        for (int c = 0; c < 3; ++c) {
          nm[c] = load8(first + 32 + 8 * c);
          if constexpr (K > 1) nm[c] = scaled(nm[c], weights[0]);
        }
      for (int k = 1; k < K; ++k) {
        const float w = weights[k];
        const float* entry = palette + 2 * std::size_t{entries[k]};
        for (int c = 0; c < 4; ++c) m[c] += w * load8(entry + 8 * c);
        if constexpr (kNormals == kOwnMatrix)
          for (int c = 0; c < 3; ++c) nm[c] += w * load8(entry + 32 + 8 * c);
      }
      // One load and three lane broadcasts, not three broadcasts from memory: without normals the
      // loop is bound by its loads. With the broadcasts from memory the 4-influence case was 4-11 %
      // slower than as two single frames, this way 4-6 % faster; 8 influences 6-14 %; with
      // normals the two ways measure the same (bench/PERFORMANCE.md).
      const Float8 xyz =
          kMorphed ? morphed8(positions, position_morph, i) : load8(positions + 3 * i);
      Float8 p = m[3] + m[0] * spread<0, kMorphed>(xyz);
      p += m[1] * spread<1, kMorphed>(xyz);
      p += m[2] * spread<2, kMorphed>(xyz);
      if constexpr (kNormals != kNone) {
        const Float8* columns = kNormals == kOwnMatrix ? nm : m;
        Float8 r;
        if constexpr (kMorphed) {
          const Float8 n = morphed8(normals, normal_morph, i);
          // The first product rounded, as transform_direction's.
          r = scaled(columns[0], spread<0, true>(n));
          r += columns[1] * spread<1, true>(n);
          r += columns[2] * spread<2, true>(n);
        } else {
          const float* n = normals + 3 * i;
          r = scaled(columns[0], n[0]);  // the first product rounded, as transform_direction's
          r += columns[1] * n[1];
          r += columns[2] * n[2];
        }
        unnormalized[i - block] = r;
      }
      return p;
    };
    for (std::size_t i = block; i < block_end;) {
      if (four_in_a_row(outputs, i, block_end)) {
        glm::vec3* const to[2] = {&at(out_positions[0], outputs[i]),
                                  &at(out_positions[1], outputs[i])};
        const Float8 a = vertex(i), b = vertex(i + 1);
        store_piece<0>(a, b, to[0], to[1]);
        const Float8 c = vertex(i + 2);
        store_piece<1>(b, c, to[0], to[1]);
        store_piece<2>(c, vertex(i + 3), to[0], to[1]);
        i += 4;
      } else {
        const Float8 p = vertex(i);
        at(out_positions[0], outputs[i]) = glm::vec3(p[0], p[1], p[2]);
        at(out_positions[1], outputs[i]) = glm::vec3(p[4], p[5], p[6]);
        ++i;
      }
    }
    if constexpr (kNormals != kNone) {
      // As Float4s: frame 0's and frame 1's normal of each vertex in turn.
      inverse_lengths(reinterpret_cast<const Float4*>(unnormalized), 2 * (block_end - block),
                      inverse);
      for (std::size_t i = block; i < block_end;) {
        const Float8* n = unnormalized + (i - block);
        const float* inv = inverse + 2 * (i - block);
        if (four_in_a_row(outputs, i, block_end)) {
          // Vertex q's inverse lengths, frame 0's over the low half and frame 1's over the high.
          const Float8 all = load8(inv);
          const Float8 a = n[0] * __builtin_shufflevector(all, all, 0, 0, 0, 0, 1, 1, 1, 1);
          const Float8 b = n[1] * __builtin_shufflevector(all, all, 2, 2, 2, 2, 3, 3, 3, 3);
          const Float8 c = n[2] * __builtin_shufflevector(all, all, 4, 4, 4, 4, 5, 5, 5, 5);
          const Float8 d = n[3] * __builtin_shufflevector(all, all, 6, 6, 6, 6, 7, 7, 7, 7);
          glm::vec3* const to[2] = {&at(out_normals[0], outputs[i]),
                                    &at(out_normals[1], outputs[i])};
          store_piece<0>(a, b, to[0], to[1]);
          store_piece<1>(b, c, to[0], to[1]);
          store_piece<2>(c, d, to[0], to[1]);
          i += 4;
        } else {
          at(out_normals[0], outputs[i]) =
              glm::vec3(n[0][0] * inv[0], n[0][1] * inv[0], n[0][2] * inv[0]);
          at(out_normals[1], outputs[i]) =
              glm::vec3(n[0][4] * inv[1], n[0][5] * inv[1], n[0][6] * inv[1]);
          ++i;
        }
      }
    }
  }
}

// kMorphed: the frames' vertices are morphed (Span::position_morph, normal_morph).
template <int K, Normals kNormals, bool kMorphed>
inline __attribute__((always_inline)) void skin_frames(const Span& s) {
  if (s.frames == kFramesAtOnce)
    skin_pair<K, kNormals, kMorphed>(s);
  else
    skin_span<K, kNormals, kMorphed>(s);
}

template <Normals kNormals, bool kMorphed>
inline __attribute__((always_inline)) void skin_group(int influences, const Span& s) {
  switch (influences) {
    case 1:
      return skin_frames<1, kNormals, kMorphed>(s);
    case 2:
      return skin_frames<2, kNormals, kMorphed>(s);
    case 3:
      return skin_frames<3, kNormals, kMorphed>(s);
    case 4:
      return skin_frames<4, kNormals, kMorphed>(s);
    case 5:
      return skin_frames<5, kNormals, kMorphed>(s);
    case 6:
      return skin_frames<6, kNormals, kMorphed>(s);
    case 7:
      return skin_frames<7, kNormals, kMorphed>(s);
    default:
      return skin_frames<8, kNormals, kMorphed>(s);
  }
}

// Picks the normals mode and the influence count's loop for one span.
template <bool kMorphed>
inline __attribute__((always_inline)) void skin_any(int influences, bool normals, const Span& s) {
  if (!normals || !s.normals) {
    skin_group<kNone, kMorphed>(influences, s);
    if (normals)  // the mesh has none: zero, as FrameVertices says
      for (int f = 0; f < s.frames; ++f)
        for (std::size_t i = 0; i < s.count; ++i)
          at(s.out_normals[f], s.outputs[i]) = glm::vec3(0.0f);
  } else if (s.normals_from_skin && influences > 1)
    skin_group<kFromSkin, kMorphed>(influences, s);
  else  // one influence: the normal matrix costs one more load, not a blend
    skin_group<kOwnMatrix, kMorphed>(influences, s);
}

// The entry points per span, two per CpuKernel: the same code compiled for AVX-512, AVX2 + FMA
// and baseline x86-64, for spans of frames without morph targets (skin_kernel_*) and of morphed
// frames (skin_morphed_*). Called per span, never per vertex. Picked by the caller rather than by
// GCC's target_clones, so that a test can run each build the CPU supports against the reference
// (a CPU runs only its best one otherwise, and the AVX2 hosts before 2026-12-21 never ran the
// AVX-512 build). The morphed loops have functions of their own: inlined beside the others, the
// pairs of frames morphed apart changed GCC's register allocation there, and BrainStem (no morph
// targets) lost 5-10 % to positions broadcast through the stack.
__attribute__((target("arch=x86-64-v4"))) void skin_kernel_avx512(int influences, bool normals,
                                                                  const Span& s) {
  skin_any<false>(influences, normals, s);
}
__attribute__((target("arch=x86-64-v4"))) void skin_morphed_avx512(int influences, bool normals,
                                                                   const Span& s) {
  skin_any<true>(influences, normals, s);
}
__attribute__((target("arch=x86-64-v3"))) void skin_kernel_avx2(int influences, bool normals,
                                                                const Span& s) {
  skin_any<false>(influences, normals, s);
}
__attribute__((target("arch=x86-64-v3"))) void skin_morphed_avx2(int influences, bool normals,
                                                                 const Span& s) {
  skin_any<true>(influences, normals, s);
}
void skin_kernel_baseline(int influences, bool normals, const Span& s) {
  skin_any<false>(influences, normals, s);
}
void skin_morphed_baseline(int influences, bool normals, const Span& s) {
  skin_any<true>(influences, normals, s);
}

void skin_kernel(CpuKernel kernel, int influences, bool normals, const Span& s) {
  const bool morphed = s.position_morph.count > 0 || s.normal_morph.count > 0;
  switch (kernel) {
    case CpuKernel::kAvx512:
      return (morphed ? skin_morphed_avx512 : skin_kernel_avx512)(influences, normals, s);
    case CpuKernel::kAvx2:
      return (morphed ? skin_morphed_avx2 : skin_kernel_avx2)(influences, normals, s);
    case CpuKernel::kBaseline:
      return (morphed ? skin_morphed_baseline : skin_kernel_baseline)(influences, normals, s);
  }
}

// Blocks: eight vertices of a group that share one joint set, skinned eight at a time, one
// vertex per lane (structure of arrays): per joint, each row of its 3x4 matrix times (x, y, z, 1)
// for the eight vertices, then added with the eight weights. That is 48 multiply-adds for eight
// vertices at 4 influences, against 76 lane-wise (19 eight-lane ones for a vertex and two frames)
// in skin_pair, and no per-vertex shuffles but the stores'. A prototype against skin_pair on the
// 1 M sheet, 4 influences, positions: 1.5x on one and on two threads (bench/PERFORMANCE.md
// "Blocks of eight vertices that share their joints"). Positions only, for meshes without morph
// targets: a block's lanes need one matrix per joint, which only a shared joint set gives
// without gathers.
constexpr std::size_t kBlock = 8;
// A joint's entry in a block palette: its skin matrix's twelve elements, row by row (x, y, z),
// each column of a row (x, y, z, translation) as eight equal floats, so that the kernel's
// multiply-adds take them straight from memory.
constexpr int kBlockEntry = 12 * 8;
static_assert(kMinChunkVertices % kBlock == 0, "a chunk must not split a block");

// The block palette of `palette` (kEntry floats a joint).
void splat_palette(const std::vector<float>& palette, std::vector<float>& block) {
  const std::size_t entries = palette.size() / kEntry;
  block.resize(entries * kBlockEntry);
  for (std::size_t j = 0; j < entries; ++j)
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c)
        std::fill_n(&block[kBlockEntry * j + 8 * (4 * r + c)], 8, palette[kEntry * j + 4 * c + r]);
}

// What one run of consecutive blocks needs, for `frames` (1 or kFramesAtOnce) frames.
struct Blocks {
  int frames;
  const float* palettes[kFramesAtOnce];  // per frame, kBlockEntry floats a joint
  // Per block: the eight x, then y, then z, then each joint's eight weights (in the order of
  // `entries`).
  const float* inputs;
  // Per block, `influences` joints' offsets into the palettes (kBlockEntry * joint).
  const std::uint32_t* entries;
  const std::uint32_t* outputs;  // per vertex, as Span::outputs
  std::size_t count;             // blocks
  glm::vec3* out_positions[kFramesAtOnce];
};

// Stores lane l of x, y, z as the vertex at byte offset outputs[l] of `out`: all eight as six
// 16-byte pieces where their outputs are consecutive (a group in mesh order), else one by one.
inline __attribute__((always_inline)) void store_block(const Float8& x, const Float8& y,
                                                       const Float8& z,
                                                       const std::uint32_t* outputs,
                                                       glm::vec3* out) {
  // Per half (vertices 0-3, 4-7): xy_lo = (x0 y0 x1 y1), xy_hi = (x2 y2 x3 y3).
  const Float8 xy_lo = __builtin_shufflevector(x, y, 0, 8, 1, 9, 4, 12, 5, 13);
  const Float8 xy_hi = __builtin_shufflevector(x, y, 2, 10, 3, 11, 6, 14, 7, 15);
  char* const base = reinterpret_cast<char*>(out);
  if (outputs[kBlock - 1] - outputs[0] == (kBlock - 1) * sizeof(glm::vec3)) {
    // (x0 y0 z0 x1), (y1 z1 x2 y2), (z2 x3 y3 z3) per half.
    const Float8 a = __builtin_shufflevector(xy_lo, z, 0, 1, 8, 2, 4, 5, 12, 6);
    const Float8 b =
        __builtin_shufflevector(__builtin_shufflevector(xy_lo, xy_hi, 3, 3, 8, 9, 7, 7, 12, 13), z,
                                0, 9, 2, 3, 4, 13, 6, 7);
    const Float8 c = __builtin_shufflevector(xy_hi, z, 10, 2, 3, 11, 14, 6, 7, 15);
    char* const to = base + outputs[0];
    for (int half = 0; half < 2; ++half) {
      const Float4 pa = half ? high_half(a) : low_half(a), pb = half ? high_half(b) : low_half(b),
                   pc = half ? high_half(c) : low_half(c);
      std::memcpy(to + 48 * half, &pa, sizeof pa);
      std::memcpy(to + 48 * half + 16, &pb, sizeof pb);
      std::memcpy(to + 48 * half + 32, &pc, sizeof pc);
    }
    return;
  }
  // Vertex l as (x y z z) in lanes 0-3 (l < 4) or 4-7 (l >= 4) of one of four vectors.
  const Float8 z_lo = __builtin_shufflevector(z, z, 0, 0, 1, 1, 4, 4, 5, 5);
  const Float8 z_hi = __builtin_shufflevector(z, z, 2, 2, 3, 3, 6, 6, 7, 7);
  const Float8 v[4] = {__builtin_shufflevector(xy_lo, z_lo, 0, 1, 8, 9, 4, 5, 12, 13),
                       __builtin_shufflevector(xy_lo, z_lo, 2, 3, 10, 11, 6, 7, 14, 15),
                       __builtin_shufflevector(xy_hi, z_hi, 0, 1, 8, 9, 4, 5, 12, 13),
                       __builtin_shufflevector(xy_hi, z_hi, 2, 3, 10, 11, 6, 7, 14, 15)};
  for (int l = 0; l < 4; ++l) {
    const Float4 lo = low_half(v[l]), hi = high_half(v[l]);
    std::memcpy(base + outputs[l], &lo, 12);
    std::memcpy(base + outputs[l + 4], &hi, 12);
  }
}

// Skins a run of blocks of K influences for each of its frames; a frame's operations are the
// same alone and in a pair, lane for lane, so its bits are too.
template <int K>
inline __attribute__((always_inline)) void skin_blocks(const Blocks& s) {
  const float* const inputs = s.inputs;
  const std::uint32_t* const entries = s.entries;
  const std::uint32_t* const outputs = s.outputs;
  const float* const palettes[kFramesAtOnce] = {s.palettes[0], s.palettes[1]};
  glm::vec3* const out_positions[kFramesAtOnce] = {s.out_positions[0], s.out_positions[1]};
  const int frames = s.frames;
  for (std::size_t b = 0; b < s.count; ++b) {
    const float* in = inputs + (3 + K) * kBlock * b;
    const Float8 x = load8(in), y = load8(in + 8), z = load8(in + 16);
    const std::uint32_t* e = entries + K * b;
    for (int f = 0; f < frames; ++f) {
      Float8 p[3];
#pragma GCC unroll 8
      for (int k = 0; k < K; ++k) {
        const float* m = palettes[f] + e[k];
        const Float8 w = load8(in + 24 + 8 * k);
#pragma GCC unroll 3
        for (int r = 0; r < 3; ++r) {
          // The row's products in one chain of multiply-adds from the translation: each sum has
          // one way to contract. The first weighted row is rounded on its own (scaled()).
          Float8 q = load8(m + 8 * (4 * r + 3)) + load8(m + 8 * (4 * r)) * x;
          q += load8(m + 8 * (4 * r + 1)) * y;
          q += load8(m + 8 * (4 * r + 2)) * z;
          if (k == 0)
            p[r] = scaled(q, w);
          else
            p[r] += w * q;
        }
      }
      store_block(p[0], p[1], p[2], outputs + kBlock * b, out_positions[f]);
    }
  }
}

template <int... Ks>
inline __attribute__((always_inline)) void skin_blocks_of(int influences, const Blocks& s) {
  ((influences == Ks ? skin_blocks<Ks>(s) : void()), ...);
}

// The entry points per CpuKernel, as skin_kernel_*'s.
__attribute__((target("arch=x86-64-v4"))) void skin_blocks_avx512(int influences, const Blocks& s) {
  skin_blocks_of<2, 3, 4, 5, 6, 7, 8>(influences, s);
}
__attribute__((target("arch=x86-64-v3"))) void skin_blocks_avx2(int influences, const Blocks& s) {
  skin_blocks_of<2, 3, 4, 5, 6, 7, 8>(influences, s);
}
void skin_blocks_baseline(int influences, const Blocks& s) {
  skin_blocks_of<2, 3, 4, 5, 6, 7, 8>(influences, s);
}

void skin_blocks_kernel(CpuKernel kernel, int influences, const Blocks& s) {
  switch (kernel) {
    case CpuKernel::kAvx512:
      return skin_blocks_avx512(influences, s);
    case CpuKernel::kAvx2:
      return skin_blocks_avx2(influences, s);
    case CpuKernel::kBaseline:
      return skin_blocks_baseline(influences, s);
  }
}

// `count` (at most kMaxInfluences) joint offsets in increasing order. An insertion sort: GCC 12
// warns of std::sort's bounds on arrays this small.
void sorted_entries(const std::uint32_t* entries, int count, std::uint32_t* sorted) {
  for (int i = 0; i < count; ++i) {
    int j = i;
    for (; j > 0 && sorted[j - 1] > entries[i]; --j) sorted[j] = sorted[j - 1];
    sorted[j] = entries[i];
  }
}

// Whether eight prepared vertices, each `influences` joint offsets (Span::entries), name the
// same joints, in whatever order, none twice; `first` gets the first vertex's in increasing order.
bool one_joint_set(const std::uint32_t* entries, int influences, std::uint32_t* first) {
  sorted_entries(entries, influences, first);
  if (std::adjacent_find(first, first + influences) != first + influences) return false;
  for (std::size_t v = 1; v < kBlock; ++v) {
    std::uint32_t other[kMaxInfluences];
    sorted_entries(entries + influences * v, influences, other);
    if (!std::equal(first, first + influences, other)) return false;
  }
  return true;
}

}  // namespace

struct FastSkinner::Prepared {
  int mesh = -1;
  std::size_t first = 0;  // first output vertex
  std::size_t count = 0;
  std::vector<std::uint32_t> outputs;  // Span::outputs, per prepared vertex
  std::vector<float> positions;        // 3 per prepared vertex, then kPadding floats
  std::vector<float> normals;          // the same, or empty
  struct Group {
    int influences;
    std::size_t begin, end;              // prepared vertices
    std::vector<std::uint32_t> entries;  // Span::entries
    std::vector<float> weights;
    // The blocks of kBlock prepared vertices (prepared vertex kBlock * b on; chunks start at
    // multiples of kBlock, so none splits a block) that lie in this group and share one joint set,
    // from block first_block on: per block whether it does (shared), and if so its Blocks::inputs
    // and Blocks::entries. Empty unless the mesh takes blocks.
    std::size_t first_block = 0;
    std::vector<char> shared;
    std::vector<float> block_inputs;
    std::vector<std::uint32_t> block_entries;
  };
  std::vector<Group> groups;
  int palette_entries = 0;  // skin joints + 1 identity (for unweighted vertices); 1 when rigid
  struct Target {
    std::vector<float> positions, normals;  // deltas in prepared order, or empty
  };
  std::vector<Target> targets;
};

namespace {

// Whether the CPU (and the OS, which must save the wider registers) runs x86-64-v3 and v4 code.
// GCC tests the levels as its own function multiversioning does. Clang 14 (Debian 12's, which
// builds the fuzz harnesses) knows no level names, so there each level is its features that
// cpuid reports apart; every CPU with AVX2, FMA and BMI2 also has v3's F16C, LZCNT and MOVBE.
bool runs_v3() {
#if defined(__clang__)
  return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") &&
         __builtin_cpu_supports("bmi") && __builtin_cpu_supports("bmi2");
#else
  return __builtin_cpu_supports("x86-64-v3");
#endif
}
bool runs_v4() {
#if defined(__clang__)
  return runs_v3() && __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl") &&
         __builtin_cpu_supports("avx512bw") && __builtin_cpu_supports("avx512dq") &&
         __builtin_cpu_supports("avx512cd");
#else
  return __builtin_cpu_supports("x86-64-v4");
#endif
}

}  // namespace

bool cpu_runs(CpuKernel kernel) {
  switch (kernel) {
    case CpuKernel::kAvx512:
      return runs_v4();
    case CpuKernel::kAvx2:
      return runs_v3();
    case CpuKernel::kBaseline:
      return true;
  }
  return false;
}

std::vector<CpuKernel> supported_cpu_kernels() {
  std::vector<CpuKernel> kernels;
  for (CpuKernel kernel : {CpuKernel::kAvx512, CpuKernel::kAvx2, CpuKernel::kBaseline})
    if (cpu_runs(kernel)) kernels.push_back(kernel);
  return kernels;
}

const char* cpu_kernel_name(CpuKernel kernel) {
  switch (kernel) {
    case CpuKernel::kAvx512:
      return "x86-64-v4 (AVX-512)";
    case CpuKernel::kAvx2:
      return "x86-64-v3 (AVX2)";
    case CpuKernel::kBaseline:
      return "x86-64 (baseline)";
  }
  return "?";
}

namespace {

// The chunk size for meshes of `counts` vertices on `threads` threads: kMaxChunkVertices, halved
// while the meshes make fewer than kChunksPerThread chunks a thread. With fixed 8192-vertex
// chunks a 40,000-vertex mesh made five, three for one thread and two for the other, which then
// waited, and a mesh under 8192 vertices kept one thread of two busy while a batch of frames ran
// (bake hands over eight at a time). Many meshes (BrainStem's 59) keep the largest chunks.
std::size_t chunk_vertices(const std::vector<std::size_t>& counts, int threads) {
  const std::size_t wanted = kChunksPerThread * static_cast<std::size_t>(std::max(1, threads));
  std::size_t size = kMaxChunkVertices;
  for (; size > kMinChunkVertices; size /= 2) {
    std::size_t chunks = 0;
    for (std::size_t count : counts) chunks += (count + size - 1) / size;
    if (chunks >= wanted) break;
  }
  return size;
}

}  // namespace

FastSkinner::FastSkinner(const Scene& scene, const std::vector<int>& meshes, bool normals,
                         ThreadPool& pool, CpuKernel kernel)
    : scene_(scene), pool_(pool), normals_(normals), kernel_(kernel) {
  // A build the CPU lacks would die of an illegal instruction on the first span.
  if (!cpu_runs(kernel))
    throw std::invalid_argument(
        fmt::format("this CPU cannot run the {} fast skinner", cpu_kernel_name(kernel)));
  std::vector<std::size_t> counts;
  for (int index : meshes) counts.push_back(scene.meshes[index].positions.size());
  const std::size_t chunk_size = chunk_vertices(counts, pool.threads());
  for (int index : meshes) {
    const Mesh& mesh = scene.meshes[index];
    Prepared p;
    p.mesh = index;
    p.first = vertices_;
    p.count = mesh.positions.size();
    // Span::outputs are 32-bit byte offsets.
    constexpr std::size_t kMaxVertices =
        std::numeric_limits<std::uint32_t>::max() / sizeof(glm::vec3);
    if (p.count > kMaxVertices)
      throw InputError(
          fmt::format("{}: mesh {} has {} vertices; the fast CPU skinner takes at most {} a mesh",
                      scene.source, index, p.count, kMaxVertices));
    vertices_ += p.count;
    std::vector<std::uint32_t> order;  // prepared vertex -> mesh vertex
    // Influences with a weight, per vertex; a vertex with none is bound to the identity entry
    // (it keeps its morphed position), a rigid mesh's to its node's matrix (entry 0).
    std::vector<std::vector<std::pair<std::uint16_t, float>>> influences(p.count);
    if (mesh.skinned()) {
      const NormalizedWeights weights = normalize_weights(mesh);
      const auto identity = static_cast<std::uint16_t>(scene.skins[mesh.skin].joints.size());
      p.palette_entries = identity + 1;
      for (std::size_t v = 0; v < p.count; ++v) {
        for (int i = 0; i < kMaxInfluences; ++i)
          if (weights.weights[v][i] != 0.0f)
            influences[v].emplace_back(mesh.joints[v][i], weights.weights[v][i]);
        if (influences[v].empty()) influences[v].emplace_back(identity, 1.0f);
      }
    } else {
      p.palette_entries = 1;
      for (auto& list : influences) list.emplace_back(0, 1.0f);
    }
    // Group by influence count, keeping mesh order inside a group (memory locality).
    for (int k = 1; k <= kMaxInfluences; ++k) {
      Prepared::Group group{k, order.size(), 0, {}, {}, 0, {}, {}, {}};
      for (std::size_t v = 0; v < p.count; ++v) {
        if (static_cast<int>(influences[v].size()) != k) continue;
        order.push_back(static_cast<std::uint32_t>(v));
        for (const auto& [joint, weight] : influences[v]) {
          group.entries.push_back(static_cast<std::uint32_t>(kEntry) * joint);
          group.weights.push_back(weight);
        }
      }
      group.end = order.size();
      if (group.end > group.begin) p.groups.push_back(std::move(group));
    }
    // `source` in prepared order, plus `zero`: 0 turns -0 into +0 and leaves every other value
    // as it is, so that a vertex's morph sums are never -0 (MorphDeltas).
    auto gather = [&](const std::vector<glm::vec3>& source, float zero, std::vector<float>& to) {
      if (source.empty()) return;
      to.reserve(3 * p.count + kPadding);
      for (std::uint32_t v : order)
        to.insert(to.end(), {source[v].x + zero, source[v].y + zero, source[v].z + zero});
      to.resize(to.size() + kPadding, 0.0f);
    };
    for (std::uint32_t v : order)
      p.outputs.push_back(static_cast<std::uint32_t>(sizeof(glm::vec3)) * v);
    gather(mesh.positions, 0.0f, p.positions);
    gather(mesh.normals, 0.0f, p.normals);
    for (const MorphTarget& target : mesh.targets) {
      Prepared::Target t;
      gather(target.position_deltas, -0.0f, t.positions);  // -0 leaves every value as it is
      gather(target.normal_deltas, -0.0f, t.normals);
      p.targets.push_back(std::move(t));
    }
    // Blocks (skin_blocks) for positions alone, and for meshes without morph targets, whose
    // deltas the blocks do not add. Not at one influence, which its stores bound.
    if (!normals && mesh.skinned() && mesh.targets.empty())
      for (Prepared::Group& g : p.groups) {
        const int k = g.influences;
        g.first_block = (g.begin + kBlock - 1) / kBlock;
        const std::size_t end_block = g.end / kBlock;
        if (k < 2 || end_block <= g.first_block) continue;
        const std::size_t blocks = end_block - g.first_block;
        g.shared.assign(blocks, 0);
        g.block_inputs.assign(blocks * (3 + k) * kBlock, 0.0f);
        g.block_entries.assign(blocks * k, 0);
        for (std::size_t b = 0; b < blocks; ++b) {
          const std::size_t first = kBlock * (g.first_block + b);  // prepared vertex
          const std::uint32_t* entries = g.entries.data() + k * (first - g.begin);
          const float* weights = g.weights.data() + k * (first - g.begin);
          // The block's joints in increasing order, each lane's weights in that order.
          std::uint32_t* joints = g.block_entries.data() + k * b;
          if (!one_joint_set(entries, k, joints)) continue;
          g.shared[b] = 1;
          block_vertices_ += kBlock;
          const auto slot = static_cast<std::size_t>(mesh.skin);  // palette_slot of a skinned mesh
          if (std::find(block_slots_.begin(), block_slots_.end(), slot) == block_slots_.end())
            block_slots_.push_back(slot);
          float* in = g.block_inputs.data() + (3 + k) * kBlock * b;
          for (std::size_t l = 0; l < kBlock; ++l) {
            for (std::size_t c = 0; c < 3; ++c)
              in[kBlock * c + l] = p.positions[3 * (first + l) + c];
            for (int i = 0; i < k; ++i) {
              const auto slot = std::lower_bound(joints, joints + k, entries[k * l + i]) - joints;
              in[kBlock * (3 + slot) + l] = weights[k * l + i];
            }
          }
          for (int i = 0; i < k; ++i) joints[i] = joints[i] / kEntry * kBlockEntry;
        }
      }
    for (std::size_t begin = 0; begin < p.count; begin += chunk_size)
      chunks_.push_back(
          {static_cast<int>(meshes_.size()), begin, std::min(p.count, begin + chunk_size)});
    meshes_.push_back(std::move(p));
  }
}

std::size_t FastSkinner::palette_slot(std::size_t prepared) const {
  const Mesh& mesh = scene_.meshes[meshes_[prepared].mesh];
  return mesh.skinned() ? static_cast<std::size_t>(mesh.skin) : scene_.skins.size() + prepared;
}

FastSkinner::~FastSkinner() {
  pool_.wait();
}

void FastSkinner::start(const std::vector<Pose>& poses, std::vector<FrameVertices>& out) {
  pool_.wait();
  inputs_.resize(poses.size());
  out.resize(poses.size());
  for (std::size_t f = 0; f < poses.size(); ++f) {
    const std::vector<glm::dmat4> globals = global_matrices(scene_, poses[f]);
    std::vector<std::vector<glm::dmat4>> skins(scene_.skins.size());
    FrameInput& input = inputs_[f];
    // One palette per skin (BrainStem's 59 meshes share one), one per rigid mesh.
    input.palettes.resize(scene_.skins.size() + meshes_.size());
    input.normals_from_skin.assign(input.palettes.size(), 0);
    input.targets.resize(meshes_.size());
    input.pair_palettes.resize(input.palettes.size());
    for (std::size_t m = 0; m < meshes_.size(); ++m) {
      const Prepared& p = meshes_[m];
      const Mesh& mesh = scene_.meshes[p.mesh];
      std::vector<float>& palette = input.palettes[palette_slot(m)];
      if (mesh.skinned() && skins[mesh.skin].empty()) {
        const std::vector<glm::dmat4>& skin = skins[mesh.skin] =
            skin_matrices(scene_.skins[mesh.skin], globals);
        palette.resize(static_cast<std::size_t>(kEntry) * p.palette_entries);
        for (std::size_t j = 0; j < skin.size(); ++j) store_entry(skin[j], &palette[kEntry * j]);
        store_entry(glm::dmat4(1.0), &palette[kEntry * skin.size()]);
        // The identity entry is left out: a vertex bound to it has no other influence.
        input.normals_from_skin[palette_slot(m)] = normals_ && similarities_of_one_scale(skin);
      } else if (!mesh.skinned()) {
        palette.resize(kEntry);
        store_entry(mesh.node >= 0 ? globals[mesh.node] : glm::dmat4(1.0), palette.data());
      }
      input.targets[m].clear();
      const std::vector<double> weights = mesh_morph_weights(mesh, poses[f]);
      for (std::size_t t = 0; t < weights.size(); ++t)
        if (weights[t] != 0.0)
          input.targets[m].emplace_back(static_cast<int>(t), float(weights[t]));
    }
    out[f].positions.resize(vertices_);
    out[f].normals.resize(normals_ ? vertices_ : 0);
  }
  for (FrameInput& input : inputs_) {
    input.block_palettes.resize(input.palettes.size());
    for (std::size_t slot : block_slots_)
      splat_palette(input.palettes[slot], input.block_palettes[slot]);
  }
  // Each frame's palettes interleaved with the next frame's, for the passes that skin both.
  for (std::size_t f = 0; f + 1 < poses.size(); ++f)
    for (std::size_t slot = 0; slot < inputs_[f].palettes.size(); ++slot)
      interleave_palettes(inputs_[f].palettes[slot], inputs_[f + 1].palettes[slot],
                          inputs_[f].pair_palettes[slot]);
  // A task is one chunk of vertices for a run of frames: the chunk's inputs (about 40 bytes a
  // vertex) are read from memory once and stay in cache for the run, so that a mesh larger than
  // the caches costs its output writes, not its input reads, per frame.
  const std::size_t chunks = chunks_.size(), frames = poses.size();
  const std::size_t runs = (frames + kFramesPerTask - 1) / kFramesPerTask;
  pool_.start(
      [this, chunks, frames, &out](std::size_t task) {
        const Chunk& chunk = chunks_[task % chunks];
        const std::size_t first_frame = task / chunks * kFramesPerTask;
        const std::size_t last_frame = std::min(frames, first_frame + kFramesPerTask);
        for (std::size_t f = first_frame; f < last_frame;) {
          const int count =
              f + 1 < last_frame && pairable(chunk, inputs_[f], inputs_[f + 1]) ? kFramesAtOnce : 1;
          skin_chunk(chunk, &inputs_[f], &out[f], count);
          f += static_cast<std::size_t>(count);
        }
      },
      runs * chunks);
}

bool FastSkinner::pairable(const Chunk& chunk, const FrameInput& a, const FrameInput& b) const {
  const std::size_t slot = palette_slot(chunk.mesh);
  return a.normals_from_skin[slot] == b.normals_from_skin[slot];
}

void FastSkinner::skin_chunk(const Chunk& chunk, const FrameInput* inputs, FrameVertices* frames,
                             int count) const {
  const Prepared& p = meshes_[chunk.mesh];
  // The morph targets active in any of the frames, in target order, with their weight in each
  // (0 where a frame has the target inactive); the kernel adds their deltas (MorphDeltas).
  struct Active {
    int target;
    float weights[kFramesAtOnce];
  };
  std::vector<Active> active;
  for (int f = 0; f < count; ++f)
    for (const auto& [t, w] : inputs[f].targets[chunk.mesh]) {
      auto it = std::lower_bound(active.begin(), active.end(), t,
                                 [](const Active& a, int target) { return a.target < target; });
      if (it == active.end() || it->target != t) it = active.insert(it, Active{t, {}});
      it->weights[f] = w;
    }
  std::vector<MorphDeltas> position_deltas, normal_deltas;
  const std::size_t slot = palette_slot(chunk.mesh);
  for (const Prepared::Group& group : p.groups) {
    const std::size_t begin = std::max(group.begin, chunk.begin);
    const std::size_t end = std::min(group.end, chunk.end);
    if (begin >= end) continue;
    const std::size_t k = static_cast<std::size_t>(group.influences);
    Span span{};
    span.frames = count;
    span.palette = count == kFramesAtOnce ? inputs[0].pair_palettes[slot].data()
                                          : inputs[0].palettes[slot].data();
    span.positions = p.positions.data() + 3 * begin;
    span.normals = p.normals.empty() ? nullptr : p.normals.data() + 3 * begin;
    position_deltas.clear(), normal_deltas.clear();
    for (const Active& a : active) {
      const Prepared::Target& target = p.targets[a.target];
      MorphDeltas deltas{};
      for (int f = 0; f < count; ++f)
        std::fill(deltas.weights + 4 * f, deltas.weights + 4 * f + 4, a.weights[f]);
      if (!target.positions.empty()) {
        deltas.deltas = target.positions.data() + 3 * begin;
        position_deltas.push_back(deltas);
      }
      if (normals_ && span.normals && !target.normals.empty()) {
        deltas.deltas = target.normals.data() + 3 * begin;
        normal_deltas.push_back(deltas);
      }
    }
    span.position_morph = {position_deltas.data(), static_cast<int>(position_deltas.size())};
    span.normal_morph = {normal_deltas.data(), static_cast<int>(normal_deltas.size())};
    for (int f = 0; f < count; ++f) {
      span.out_positions[f] = frames[f].positions.data() + p.first;
      span.out_normals[f] = normals_ ? frames[f].normals.data() + p.first : nullptr;
    }
    span.entries = group.entries.data() + k * (begin - group.begin);
    span.weights = group.weights.data() + k * (begin - group.begin);
    span.normals_from_skin = inputs[0].normals_from_skin[slot] != 0;
    span.outputs = p.outputs.data() + begin;
    span.count = end - begin;
    if (group.shared.empty()) {
      skin_kernel(kernel_, group.influences, normals_, span);
      continue;
    }
    // Runs of shared blocks go to skin_blocks, the vertices between them to the per-vertex loops.
    auto vertices = [&](std::size_t from, std::size_t to) {
      if (to <= from) return;
      Span part = span;
      part.entries += k * (from - begin);
      part.weights += k * (from - begin);
      part.positions += 3 * (from - begin);
      part.outputs += from - begin;
      part.count = to - from;
      skin_kernel(kernel_, group.influences, normals_, part);
    };
    Blocks blocks{};
    blocks.frames = count;
    for (int f = 0; f < count; ++f) {
      blocks.palettes[f] = inputs[f].block_palettes[slot].data();
      blocks.out_positions[f] = span.out_positions[f];
    }
    const std::size_t last_block = group.first_block + group.shared.size();
    std::size_t done = begin;  // vertices before it are skinned
    for (std::size_t b = std::max(group.first_block, (begin + kBlock - 1) / kBlock);
         b < last_block && kBlock * (b + 1) <= end; ++b) {
      if (!group.shared[b - group.first_block]) continue;
      std::size_t run_end = b + 1;
      while (run_end < last_block && kBlock * (run_end + 1) <= end &&
             group.shared[run_end - group.first_block])
        ++run_end;
      vertices(done, kBlock * b);
      const std::size_t i = b - group.first_block;
      blocks.inputs = group.block_inputs.data() + (3 + k) * kBlock * i;
      blocks.entries = group.block_entries.data() + k * i;
      blocks.outputs = p.outputs.data() + kBlock * b;
      blocks.count = run_end - b;
      skin_blocks_kernel(kernel_, group.influences, blocks);
      done = kBlock * run_end;
      b = run_end;  // not shared, or past the span
    }
    vertices(done, end);
  }
}

void FastSkinner::wait() {
  pool_.wait();
}

}  // namespace skinbake
