#pragma once
// Sparse Lucas-Kanade flow as seed 000 §3 (Yuan & Mallot) uses it:
//   1. point selection on the eigenvalues λ1 >= λ2 of the gradient matrix G of eq. (2)
//      (both large, the ratio λ1/λ2 bounded),
//   2. pyramidal, iterative sub-pixel solution of G v = b (eqs. (2)-(5); cv::calcOpticalFlowPyrLK
//      is the building block),
//   3. forward-backward check, eq. (6): track p_i from f_t to q_i in f_t+1, track q_i back to
//      p̂_i in f_t and keep the point only if e_i = ||p̂_i - p_i|| < 0.1 px (configurable).
//
// Points are (x, y) in pixels of the full-resolution image, x to the right, y down.

#include <opencv2/core.hpp>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace argus::vision {

struct PointSelectionParams {
  /// [px] Side of the neighbourhood W over which G is summed (odd, >= 3).
  int window_px = 7;
  /// λ2 (the smaller eigenvalue) must be at least this fraction of the largest λ2 in the
  /// image ("both should be big"), in (0, 1].
  float min_relative_eigenvalue = 0.01f;
  /// [grey level² / px²] and at least this much (G is averaged over W, gradients are in grey
  /// levels per pixel), >= 0. Keeps a flat or nearly flat image from yielding points.
  float min_eigenvalue = 1.0f;
  /// λ1 / λ2 must not exceed this ("the ratio should not be too big"), >= 1. Edges have a
  /// large ratio and only give the flow across the edge.
  float max_eigenvalue_ratio = 10.0f;
  /// Most points returned (the ones with the largest λ2), >= 1.
  int max_points = 500;
  /// [px] No two points closer than this, >= 0.
  float min_distance_px = 7.0f;
};

/// Points of `image` that satisfy the criteria of seed 000 §3, strongest (largest λ2) first,
/// at local maxima of λ2 and at least window_px / 2 from the border. A flat image gives none.
/// @throws argus::Error (kUsage) on an empty or NaN image or bad params.
[[nodiscard]] std::vector<cv::Point2f> select_points(const cv::Mat& image,
                                                     const PointSelectionParams& params);

/// The eigenvalues λ1 >= λ2 of G (eq. (2)) at every pixel, CV_32FC2 (λ1, λ2), G averaged over
/// a window_px x window_px neighbourhood.
[[nodiscard]] cv::Mat structure_eigenvalues(const cv::Mat& image, int window_px);

struct LucasKanadeParams {
  /// [px] Side of the tracking window W (odd, >= 3).
  int window_px = 15;
  /// Pyramid levels above the full image (0: no pyramid).
  int max_level = 3;
  /// Iterations of the sub-pixel refinement per level, and the step [px] below which it stops.
  int max_iterations = 30;
  float epsilon_px = 0.01f;
  /// [px] Forward-backward threshold on e_i of eq. (6): the seed's 0.1 px. > 0.
  float fb_threshold_px = 0.1f;
  /// A point is lost where the smaller eigenvalue of its G (normalised by the window area, as
  /// cv::calcOpticalFlowPyrLK does) falls below this.
  double min_eigen_threshold = 1e-4;
};

enum class TrackStatus {
  kOk,               ///< tracked both ways, e_i < fb_threshold_px
  kLost,             ///< the tracker lost it forwards or backwards, or it left the image
  kForwardBackward,  ///< tracked, but e_i >= fb_threshold_px
};

struct TrackedPoint {
  cv::Point2f p;            ///< [px] in frame A
  cv::Point2f q;            ///< [px] in frame B (p when lost)
  float fb_error_px = 0.f;  ///< e_i of eq. (6) (infinity when lost)
  TrackStatus status = TrackStatus::kLost;
  [[nodiscard]] cv::Point2f flow() const { return q - p; }
};

/// Tracks `points` from `frame_a` to `frame_b` and back (seed 000 §3). One result per input
/// point, in input order. Both pyramids are built once and used in both directions. The
/// scratch (pyramids, point buffers) is kept per thread, so that a caller tracking frame after
/// frame allocates nothing for it once the sizes are known.
/// @throws argus::Error (kUsage) on empty, NaN or differently sized frames, a NaN point or bad
///         params.
[[nodiscard]] std::vector<TrackedPoint> track_points(const cv::Mat& frame_a, const cv::Mat& frame_b,
                                                     const std::vector<cv::Point2f>& points,
                                                     const LucasKanadeParams& params);

/// Scratch buffers of track_points(): the two pyramids (with their derivatives) and the point
/// buffers of both passes. Contents are scratch; one per thread.
struct LkWorkspace {
  std::vector<cv::Mat> pyramid_a, pyramid_b;
  std::vector<cv::Point2f> forward, kept, backward;
  std::vector<uint8_t> status;
  std::vector<std::size_t> index;
};

/// track_points() with the caller's scratch buffers.
[[nodiscard]] std::vector<TrackedPoint> track_points(const cv::Mat& frame_a, const cv::Mat& frame_b,
                                                     const std::vector<cv::Point2f>& points,
                                                     const LucasKanadeParams& params, LkWorkspace& workspace);

/// Human-readable name of a status ("ok", "lost", "forward-backward").
[[nodiscard]] const char* to_string(TrackStatus status);

}  // namespace argus::vision
