#include "common/vision/lucas_kanade.hpp"

#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <tuple>

#include "common/core/error.hpp"
#include "common/vision/image.hpp"

namespace argus::vision {

namespace {

void check_window(int window_px, const char* who) {
  if (window_px < 3 || window_px % 2 == 0) {
    throw usage_error(std::string(who) + ": window_px must be odd and >= 3, got " +
                      std::to_string(window_px));
  }
}

// 8-bit grey for cv::calcOpticalFlowPyrLK (grey levels rounded and saturated to 0..255).
cv::Mat to_gray_u8(const cv::Mat& image, const std::string& what) {
  if (!image.empty() && image.type() == CV_8UC1) return image;
  cv::Mat out;
  to_gray_f32(image, what).convertTo(out, CV_8U);
  return out;
}

}  // namespace

cv::Mat structure_eigenvalues(const cv::Mat& image, int window_px) {
  check_window(window_px, "structure_eigenvalues");
  const cv::Mat g = to_gray_f32(image, "image");
  cv::Mat fx, fy;
  // Central-difference-like gradients in grey levels per pixel (Sobel / 8).
  cv::Sobel(g, fx, CV_32F, 1, 0, 3, 1.0 / 8.0, 0.0, cv::BORDER_REPLICATE);
  cv::Sobel(g, fy, CV_32F, 0, 1, 3, 1.0 / 8.0, 0.0, cv::BORDER_REPLICATE);
  cv::Mat gxx = fx.mul(fx), gxy = fx.mul(fy), gyy = fy.mul(fy);
  const cv::Size win(window_px, window_px);
  // seed 000 eq. (2): G = Σ_W [fx², fx fy; fx fy, fy²], here the mean over W.
  cv::boxFilter(gxx, gxx, CV_32F, win, cv::Point(-1, -1), true, cv::BORDER_REPLICATE);
  cv::boxFilter(gxy, gxy, CV_32F, win, cv::Point(-1, -1), true, cv::BORDER_REPLICATE);
  cv::boxFilter(gyy, gyy, CV_32F, win, cv::Point(-1, -1), true, cv::BORDER_REPLICATE);
  cv::Mat ev(g.size(), CV_32FC2);
  for (int y = 0; y < g.rows; ++y) {
    const float* a = gxx.ptr<float>(y);
    const float* b = gxy.ptr<float>(y);
    const float* c = gyy.ptr<float>(y);
    auto* out = ev.ptr<cv::Vec2f>(y);
    for (int x = 0; x < g.cols; ++x) {
      // Diagonalising G (seed 000 §3): eigenvalues of the symmetric 2x2 matrix.
      const float mean = 0.5f * (a[x] + c[x]);
      const float half = 0.5f * (a[x] - c[x]);
      const float r = std::sqrt(half * half + b[x] * b[x]);
      out[x] = cv::Vec2f(mean + r, std::max(mean - r, 0.0f));
    }
  }
  return ev;
}

std::vector<cv::Point2f> select_points(const cv::Mat& image, const PointSelectionParams& params) {
  check_window(params.window_px, "select_points");
  if (!(params.min_relative_eigenvalue > 0.0f && params.min_relative_eigenvalue <= 1.0f)) {
    throw usage_error("select_points: min_relative_eigenvalue must be in (0, 1]");
  }
  if (!(params.min_eigenvalue >= 0.0f)) throw usage_error("select_points: min_eigenvalue must be >= 0");
  if (!(params.max_eigenvalue_ratio >= 1.0f)) {
    throw usage_error("select_points: max_eigenvalue_ratio must be >= 1");
  }
  if (params.max_points < 1) throw usage_error("select_points: max_points must be >= 1");
  if (!(params.min_distance_px >= 0.0f)) throw usage_error("select_points: min_distance_px must be >= 0");
  const cv::Mat ev = structure_eigenvalues(image, params.window_px);
  cv::Mat l2;
  cv::extractChannel(ev, l2, 1);
  double best = 0.0;
  cv::minMaxLoc(l2, nullptr, &best);
  const float floor_value =
      std::max(params.min_eigenvalue, params.min_relative_eigenvalue * static_cast<float>(best));
  cv::Mat local_max;
  cv::dilate(l2, local_max, cv::Mat());
  struct Candidate {
    float score;
    int y, x;
  };
  std::vector<Candidate> cand;
  const int border = params.window_px / 2;
  for (int y = border; y < ev.rows - border; ++y) {
    const auto* e = ev.ptr<cv::Vec2f>(y);
    const float* m = local_max.ptr<float>(y);
    for (int x = border; x < ev.cols - border; ++x) {
      const float lam1 = e[x][0], lam2 = e[x][1];
      // Criterion 1: λ1 and λ2 big (λ2 is the smaller one). Criterion 2: λ1/λ2 bounded.
      if (lam2 <= 0.0f || lam2 < floor_value || lam2 < m[x]) continue;
      if (lam1 > params.max_eigenvalue_ratio * lam2) continue;
      cand.push_back({lam2, y, x});
    }
  }
  std::sort(cand.begin(), cand.end(), [](const Candidate& a, const Candidate& b) {
    return std::tie(b.score, a.y, a.x) < std::tie(a.score, b.y, b.x);
  });
  // Greedy minimum distance on a grid of cells of the distance's size.
  const float d = params.min_distance_px;
  const int cell = std::max(1, static_cast<int>(std::ceil(d)));
  const int gw = (ev.cols + cell - 1) / cell, gh = (ev.rows + cell - 1) / cell;
  std::vector<std::vector<cv::Point2f>> grid(static_cast<std::size_t>(gw * gh));
  std::vector<cv::Point2f> out;
  for (const Candidate& c : cand) {
    if (static_cast<int>(out.size()) >= params.max_points) break;
    const cv::Point2f p(static_cast<float>(c.x), static_cast<float>(c.y));
    const int cx = c.x / cell, cy = c.y / cell;
    bool free = true;
    for (int yy = std::max(cy - 1, 0); free && yy <= std::min(cy + 1, gh - 1); ++yy) {
      for (int xx = std::max(cx - 1, 0); free && xx <= std::min(cx + 1, gw - 1); ++xx) {
        for (const cv::Point2f& q : grid[static_cast<std::size_t>(yy * gw + xx)]) {
          const cv::Point2f dd = q - p;
          if (dd.dot(dd) < d * d) {
            free = false;
            break;
          }
        }
      }
    }
    if (!free) continue;
    grid[static_cast<std::size_t>(cy * gw + cx)].push_back(p);
    out.push_back(p);
  }
  return out;
}

std::vector<TrackedPoint> track_points(const cv::Mat& frame_a, const cv::Mat& frame_b,
                                       const std::vector<cv::Point2f>& points,
                                       const LucasKanadeParams& params) {
  // Fresh pyramids and buffers per call cost page faults (about 1.3 MB for two 320x240 frames
  // with derivatives); kept per thread, they are made once.
  thread_local LkWorkspace ws;
  return track_points(frame_a, frame_b, points, params, ws);
}

std::vector<TrackedPoint> track_points(const cv::Mat& frame_a, const cv::Mat& frame_b,
                                       const std::vector<cv::Point2f>& points,
                                       const LucasKanadeParams& params, LkWorkspace& ws) {
  check_window(params.window_px, "track_points");
  if (params.max_level < 0) throw usage_error("track_points: max_level must be >= 0");
  if (params.max_iterations < 1) throw usage_error("track_points: max_iterations must be >= 1");
  if (!(params.epsilon_px > 0.0f)) throw usage_error("track_points: epsilon_px must be > 0");
  if (!(params.fb_threshold_px > 0.0f)) throw usage_error("track_points: fb_threshold_px must be > 0");
  const cv::Mat a = to_gray_u8(frame_a, "frame A");
  const cv::Mat b = to_gray_u8(frame_b, "frame B");
  require_same_size(a, b, "frame A", "frame B");
  for (const cv::Point2f& p : points) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) throw usage_error("track_points: a point is NaN or infinite");
  }
  std::vector<TrackedPoint> out(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    out[i].p = out[i].q = points[i];
    out[i].fb_error_px = std::numeric_limits<float>::infinity();
  }
  if (points.empty()) return out;
  const cv::Size win(params.window_px, params.window_px);
  const cv::TermCriteria term(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, params.max_iterations,
                              static_cast<double>(params.epsilon_px));
  // Pyramids (with their derivatives) built once, used forwards and backwards; the Mats of the
  // workspace are reused when the sizes match.
  const int la = cv::buildOpticalFlowPyramid(a, ws.pyramid_a, win, params.max_level, true);
  const int lb = cv::buildOpticalFlowPyramid(b, ws.pyramid_b, win, params.max_level, true);
  const int levels = std::min(la, lb);
  // Forward: p_i in f_t to q_i in f_t+1 (seed 000 eqs. (2)-(5), iterated per level). No error
  // output: OpenCV then skips the extra window pass that measures it; status and positions are
  // the same.
  std::vector<cv::Point2f>& q = ws.forward;
  std::vector<uint8_t>& st = ws.status;
  cv::calcOpticalFlowPyrLK(ws.pyramid_a, ws.pyramid_b, points, q, st, cv::noArray(), win, levels, term, 0,
                           params.min_eigen_threshold);
  const cv::Rect2f inside(0.0f, 0.0f, static_cast<float>(a.cols - 1), static_cast<float>(a.rows - 1));
  std::vector<cv::Point2f>& fwd_q = ws.kept;
  std::vector<std::size_t>& index = ws.index;
  fwd_q.clear();
  index.clear();
  for (std::size_t i = 0; i < points.size(); ++i) {
    const bool in = q[i].x >= inside.x && q[i].y >= inside.y && q[i].x <= inside.br().x &&
                    q[i].y <= inside.br().y;
    if (st[i] != 0 && in) {
      fwd_q.push_back(q[i]);
      index.push_back(i);
    }
  }
  if (fwd_q.empty()) return out;
  // Backward: q_i in f_t+1 back to p̂_i in f_t, through all levels like the forward pass and,
  // as the forward pass, started at its own point q_i: no prior at p_i, so that a wrong
  // forward track cannot be pulled back to where a consistent one would end (that would make
  // the check pass on the very tracks it is there to reject).
  std::vector<cv::Point2f>& back = ws.backward;
  cv::calcOpticalFlowPyrLK(ws.pyramid_b, ws.pyramid_a, fwd_q, back, st, cv::noArray(), win, levels, term, 0,
                           params.min_eigen_threshold);
  for (std::size_t k = 0; k < index.size(); ++k) {
    TrackedPoint& t = out[index[k]];
    if (st[k] == 0) continue;
    t.q = fwd_q[k];
    // seed 000 eq. (6): e_i = ||p̂_i - p_i||.
    t.fb_error_px = static_cast<float>(cv::norm(back[k] - t.p));
    t.status = t.fb_error_px < params.fb_threshold_px ? TrackStatus::kOk : TrackStatus::kForwardBackward;
  }
  return out;
}

const char* to_string(TrackStatus status) {
  switch (status) {
    case TrackStatus::kOk: return "ok";
    case TrackStatus::kLost: return "lost";
    case TrackStatus::kForwardBackward: return "forward-backward";
  }
  return "unknown";
}

}  // namespace argus::vision
