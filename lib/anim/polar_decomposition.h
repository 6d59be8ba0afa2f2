// Polar decomposition of a 3x3 linear map, A = R * S with R a proper rotation and S the stretch,
// and the TRS split of a 4x4 affine matrix built on it. Shared by the COLLADA matrix-key
// decomposition (anim/matrix_keys.h) and dual-quaternion skinning (anim/dual_quaternion.h).
//
// Method: Higham's Newton iteration R <- (R + R^-T) / 2, which converges quadratically to the
// orthogonal polar factor of any non-singular matrix ("Computing the polar decomposition - with
// applications", N. J. Higham, SIAM J. Sci. Stat. Comput. 7(4), 1986). S = R^T A is then the
// symmetric positive-definite stretch. When det(A) < 0 the orthogonal factor is a reflection;
// it is folded into S's last axis (R <- R * diag(1,1,-1), S <- diag(1,1,-1) * S), so that R is
// always a rotation and A = R * S still holds exactly.
#pragma once

#include <optional>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

namespace skinbake {

struct PolarDecomposition {
  glm::dmat3 rotation{1.0};  // proper rotation, det +1
  glm::dmat3 stretch{1.0};   // rotation * stretch == the input
  bool reflected = false;    // det(input) < 0: the reflection sits in stretch's third row
  bool singular = false;     // no polar factor exists: rotation is the identity, stretch the input
};

// A = rotation * stretch for any 3x3 matrix (column-major, as glm).
PolarDecomposition polar_decompose(const glm::dmat3& a);

// An affine matrix as translation * rotation * scale (glTF's order).
struct TrsParts {
  glm::dvec3 translation{0.0};
  glm::dquat rotation{1.0, 0.0, 0.0, 0.0};
  glm::dvec3 scale{1.0};  // a negative determinant shows as a negative z scale
};

// The TRS form of `m`, or nullopt when it has none: a projective bottom row, a shear or a scale
// along axes other than the local ones (the stretch is not diagonal within `tolerance`, relative
// to its largest element), or a singular 3x3 part.
std::optional<TrsParts> decompose_trs(const glm::dmat4& m, double tolerance = 1e-4);

}  // namespace skinbake
