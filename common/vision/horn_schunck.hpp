#pragma once
// Horn-Schunck optical flow as seed 002 §3.1 gives it (Horn & Schunck 1981):
//   derivatives Ix, Iy, It by the 2x2x2 stencils of eqs. (15)-(17),
//   Jacobi iteration of eqs. (22)-(23) with μ(·) a local average of the flow (the "approximate
//   Laplacian" of eqs. (20)-(21)),
// plus an optional coarse-to-fine pyramid with warping for motions above about a pixel (not in
// the seed; the single-level method linearises the image and only sees sub-pixel motion).
//
// Conventions of every flow field in argus_vision: CV_32FC2, same size as the frames,
// flow(y, x) = (u, v) in pixels per frame, the point (x, y) of frame A is at (x + u, y + v) in
// frame B. Images are taken in grey-level units (see image.hpp); α is in the same units.
//
// The stencils of eqs. (15)-(17) estimate the derivatives at the centre of a 2x2x2 cube, i.e.
// half a pixel right of and below pixel (i, j). The low-level functions below (hs_derivatives,
// hs_iterate) work on that "cell" grid: cell (i, j) is the point (x = j + ½, y = i + ½); the
// cube at the last row or column repeats that row/column (replicated border). horn_schunck()
// and horn_schunck_pyramid() return the flow at pixel centres (cells_to_pixels()).

#include <opencv2/core.hpp>

#include <vector>

namespace argus::vision {

/// The local flow average μ(u) of eqs. (20)-(23).
enum class LaplacianAverage {
  kFourNeighbour,  ///< mean of the 4 edge neighbours
  kHornSchunck,    ///< Horn & Schunck 1981: 1/6 per edge neighbour, 1/12 per corner neighbour
};

struct HornSchunckParams {
  /// α of eq. (19) [grey levels]: weight of smoothness against the brightness constraint;
  /// α² is added to Ix² + Iy² in eqs. (22)-(23). Must be > 0.
  float alpha = 10.0f;
  /// Jacobi sweeps of eqs. (22)-(23) (the most that are run). Must be >= 0.
  int iterations = 100;
  /// [px] Stop early when, at a check, the largest change |u^{n+1} - u^n| or |v^{n+1} - v^n|
  /// of that sweep is below this. 0: always run `iterations` sweeps. Must be >= 0.
  float tolerance = 0.0f;
  /// Sweeps between convergence checks (the check looks at the last sweep). Must be >= 1.
  int check_every = 10;
  LaplacianAverage average = LaplacianAverage::kHornSchunck;
  /// [px] σ of a Gaussian applied to both frames before the derivatives; 0: none (the seed).
  float presmooth_sigma = 0.0f;
};

/// Derivatives of eqs. (15)-(17) on the cell grid (see above); CV_32FC1, size of the frames.
struct HsDerivatives {
  cv::Mat ix, iy, it;
};

/// What hs_iterate() did.
struct HsReport {
  int iterations = 0;           ///< sweeps run
  float last_change_px = 0.0f;  ///< largest |Δu|,|Δv| of the last sweep (0 if not measured)
  bool converged = false;       ///< stopped early on `tolerance`
};

/// Eqs. (15)-(17) between frame k (`frame_a`) and frame k+1 (`frame_b`).
/// @throws argus::Error (kUsage) on empty, NaN/Inf or differently sized frames.
[[nodiscard]] HsDerivatives hs_derivatives(const cv::Mat& frame_a, const cv::Mat& frame_b);

/// Runs the iteration of eqs. (22)-(23) on `u`, `v` (CV_32FC1 on the cell grid, the start
/// estimate on entry, usually zeros; the result on return). The border is replicated
/// (Neumann). Optimised: several sweeps are done at once on a band of rows that moves down
/// the image (temporal blocking), with explicit SIMD rows and no allocation per sweep; the
/// result is bit for bit that of hs_iterate_reference().
/// @throws argus::Error (kUsage) on bad params or if the sizes/types do not match.
HsReport hs_iterate(const HsDerivatives& d, cv::Mat& u, cv::Mat& v, const HornSchunckParams& params);

/// hs_iterate() as plain whole sweeps one after another, each row by the kernel of the first
/// implementation; slower, and kept as the definition of hs_iterate()'s result (its tests
/// compare every float). Same arguments, report and exceptions.
HsReport hs_iterate_reference(const HsDerivatives& d, cv::Mat& u, cv::Mat& v, const HornSchunckParams& params);

/// The row kernel hs_iterate() uses in this build on this CPU: "avx512", "avx2", "sse2" (SIMD
/// kernels, each used only where it gives hs_iterate_reference()'s floats) or "reference" (the
/// first implementation's kernel in the banded schedule).
[[nodiscard]] const char* hs_sweep_kernel();

/// Scratch buffers of hs_iterate(), kept by a caller that runs it frame after frame so that
/// nothing is allocated after the first frame (DESIGN §7). Contents are scratch; one per thread.
struct HsWorkspace {
  std::vector<float> coefficients, flow, band;
};

/// hs_iterate() with the caller's scratch buffers.
HsReport hs_iterate(const HsDerivatives& d, cv::Mat& u, cv::Mat& v, const HornSchunckParams& params,
                    HsWorkspace& workspace);

/// Cell-grid flow (u, v as CV_32FC1) to a pixel-centred CV_32FC2 field: each pixel gets the
/// mean of the four cells around it (bilinear interpolation at the half-pixel offset).
[[nodiscard]] cv::Mat cells_to_pixels(const cv::Mat& u, const cv::Mat& v);

/// Single-level Horn-Schunck flow from `frame_a` to `frame_b` (pixel-centred CV_32FC2).
/// A flat image gives a zero field (no gradient, nothing to move). The scratch (workspace,
/// derivatives, flow planes) is kept per thread, so that a caller running it frame after frame
/// allocates only the returned field.
/// @throws argus::Error (kUsage) on empty, NaN/Inf or differently sized frames, or bad params.
[[nodiscard]] cv::Mat horn_schunck(const cv::Mat& frame_a, const cv::Mat& frame_b,
                                   const HornSchunckParams& params, HsReport* report = nullptr);

struct HsPyramidParams {
  /// Per-level solver; `level.iterations` sweeps are run after each warp.
  HornSchunckParams level{};
  /// Levels including the full-resolution one (>= 1).
  int max_levels = 5;
  /// [px] No level is made whose width or height would fall below this (>= 4).
  int min_size_px = 16;
  /// Warps (re-linearisations) per level (>= 1).
  int warps = 3;
};

/// Coarse-to-fine Horn-Schunck: Gaussian pyramids of both frames; on each level frame B is
/// warped towards A by the current flow, eqs. (15)-(17) are taken between A and the warped B
/// and eqs. (22)-(23) are iterated on the total flow (the constraint Ix·du + Iy·dv + It = 0
/// written for u = u0 + du); cells whose 2x2x2 cube reaches outside frame B after the warp get
/// no data term (smoothness only). The flow is doubled and carried to the next finer level.
/// @throws argus::Error (kUsage) as horn_schunck().
[[nodiscard]] cv::Mat horn_schunck_pyramid(const cv::Mat& frame_a, const cv::Mat& frame_b,
                                           const HsPyramidParams& params);

}  // namespace argus::vision
