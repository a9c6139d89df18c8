// Optical flow: time per frame (one thread) and average endpoint error (EPE) against known
// affine warps of real images, for our methods beside OpenCV's in the same run on the same
// inputs. Targets (issue): Horn-Schunck 320x240, 100 iterations <= 5 ms (aim 2.5 ms), with the
// result of hs_iterate_reference() bit for bit; pyramid HS EPE no worse than Farneback; LK
// pipeline (500 points, forward-backward) <= 1.5x PyrLK.
//
//   build/bench/flow_bench [--data DIR] [--repeats 20]

#include <CLI/CLI.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>
#include <opencv2/videoio.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <string>
#include <vector>

#include "common/vision/horn_schunck.hpp"
#include "common/vision/lucas_kanade.hpp"

namespace {

using Clock = std::chrono::steady_clock;

struct Pair {
  std::string name;
  cv::Mat a, b;   // CV_8UC1
  cv::Matx23d m;  // x in A is at m x in B
};

cv::Vec2d truth_at(const cv::Matx23d& m, double x, double y) {
  return {m(0, 0) * x + m(0, 1) * y + m(0, 2) - x, m(1, 0) * x + m(1, 1) * y + m(1, 2) - y};
}

// Mean EPE over pixels 16 px inside the image whose true target is inside too.
double dense_epe(const cv::Mat& flow, const cv::Matx23d& m) {
  const int margin = 16;
  double sum = 0.0;
  long n = 0;
  for (int y = margin; y < flow.rows - margin; ++y) {
    for (int x = margin; x < flow.cols - margin; ++x) {
      const cv::Vec2d t = truth_at(m, x, y);
      const double tx = x + t[0], ty = y + t[1];
      if (tx < margin || ty < margin || tx > flow.cols - 1 - margin || ty > flow.rows - 1 - margin) continue;
      const cv::Vec2f f = flow.at<cv::Vec2f>(y, x);
      sum += std::hypot(f[0] - t[0], f[1] - t[1]);
      ++n;
    }
  }
  return n > 0 ? sum / static_cast<double>(n) : NAN;
}

double sparse_epe(const std::vector<cv::Point2f>& p, const std::vector<cv::Point2f>& q,
                  const std::vector<bool>& keep, const cv::Matx23d& m, int* kept) {
  double sum = 0.0;
  int n = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!keep[i]) continue;
    const cv::Vec2d t = truth_at(m, p[i].x, p[i].y);
    sum += std::hypot(q[i].x - p[i].x - t[0], q[i].y - p[i].y - t[1]);
    ++n;
  }
  *kept = n;
  return n > 0 ? sum / n : NAN;
}

// Median time [ms] of `repeats` runs after one warm-up.
double time_ms(int repeats, const std::function<void()>& f) {
  f();
  std::vector<double> t;
  for (int r = 0; r < repeats; ++r) {
    const auto t0 = Clock::now();
    f();
    t.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

struct Row {
  std::string name;
  double ms = 0.0, epe = 0.0;
  std::string note;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("Optical flow speed (one thread) and accuracy on warped real images");
  std::string data = OPENCV_DATA_DIR;
  int repeats = 20;
  app.add_option("--data", data, "Folder with rubberwhale1.png and vtest.avi (Debian package opencv-doc)")
      ->capture_default_str();
  app.add_option("--repeats", repeats, "Timed runs per method and input (the median counts)")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  cv::setNumThreads(1);

  const cv::Size size(320, 240);
  std::vector<cv::Mat> sources;
  cv::Mat whale = cv::imread(data + "/rubberwhale1.png", cv::IMREAD_GRAYSCALE);
  cv::VideoCapture cap(data + "/vtest.avi");
  cv::Mat frame;
  for (int i = 0; i < 10 && cap.isOpened(); ++i) cap >> frame;
  if (whale.empty() || frame.empty()) {
    std::fprintf(stderr, "cannot read rubberwhale1.png / vtest.avi in %s: install the Debian package opencv-doc\n",
                 data.c_str());
    return 2;
  }
  cv::Mat street;
  cv::cvtColor(frame, street, cv::COLOR_BGR2GRAY);
  for (const cv::Mat& img : {whale, street}) {
    cv::Mat r;
    cv::resize(img, r, size, 0, 0, cv::INTER_AREA);
    sources.push_back(r);
  }
  // Known motions: sub-pixel and several-pixel translations, rotation, zoom.
  struct Motion {
    const char* name;
    double deg, scale, tx, ty;
  };
  const Motion motions[] = {{"shift(0.6,-0.4)", 0, 1, 0.6, -0.4},
                            {"shift(3.5,2.2)", 0, 1, 3.5, 2.2},
                            {"rot2deg", 2, 1, 0.5, 0},
                            {"zoom1.04", 0, 1.04, 0, 0.8}};
  std::vector<Pair> pairs;
  for (std::size_t s = 0; s < sources.size(); ++s) {
    for (const Motion& mo : motions) {
      const cv::Mat r = cv::getRotationMatrix2D(cv::Point2f(static_cast<float>(size.width - 1) / 2.0f,
                                                              static_cast<float>(size.height - 1) / 2.0f),
                                                mo.deg, mo.scale);
      cv::Matx23d m(r);
      m(0, 2) += mo.tx;
      m(1, 2) += mo.ty;
      Pair p;
      p.name = std::string(s == 0 ? "rubberwhale " : "vtest ") + mo.name;
      p.a = sources[s];
      cv::warpAffine(p.a, p.b, cv::Mat(m), size, cv::INTER_CUBIC, cv::BORDER_REFLECT101);
      p.m = m;
      pairs.push_back(p);
    }
  }

  // Our methods' settings.
  argus::vision::HornSchunckParams hs;
  hs.alpha = 6.0f;
  hs.iterations = 100;
  hs.presmooth_sigma = 0.8f;
  argus::vision::HsPyramidParams hsp;
  hsp.level = hs;
  hsp.level.iterations = 30;
  hsp.warps = 2;
  argus::vision::PointSelectionParams sel;
  sel.max_points = 500;
  sel.min_distance_px = 5.0f;
  sel.min_relative_eigenvalue = 0.001f;
  const argus::vision::LucasKanadeParams lk;

  std::vector<Row> rows;
  auto dense = [&](const std::string& name, const std::function<cv::Mat(const Pair&)>& f, const std::string& note) {
    Row row{name, 0, 0, note};
    for (const Pair& p : pairs) {
      cv::Mat flow;
      row.ms += time_ms(repeats, [&] { flow = f(p); });
      row.epe += dense_epe(flow, p.m);
    }
    row.ms /= static_cast<double>(pairs.size());
    row.epe /= static_cast<double>(pairs.size());
    rows.push_back(row);
    return row;
  };
  // The sweeps alone (derivatives given), the figure of the 5 ms target; beside them the same
  // sweeps by hs_iterate_reference() (whole sweeps one after another with the first kernel),
  // whose result the fast path must give bit for bit.
  double sweep_ms = 0.0, reference_ms = 0.0;
  bool identical = true;
  for (const Pair& p : pairs) {
    const argus::vision::HsDerivatives d = argus::vision::hs_derivatives(p.a, p.b);
    cv::Mat u(size, CV_32F), v(size, CV_32F), ur(size, CV_32F), vr(size, CV_32F);
    argus::vision::HsWorkspace ws;  // as a frame-by-frame caller keeps it
    sweep_ms += time_ms(repeats, [&] {
      u.setTo(0);
      v.setTo(0);
      (void)argus::vision::hs_iterate(d, u, v, hs, ws);
    });
    reference_ms += time_ms(std::max(repeats / 4, 1), [&] {
      ur.setTo(0);
      vr.setTo(0);
      (void)argus::vision::hs_iterate_reference(d, ur, vr, hs);
    });
    identical = identical && std::memcmp(u.ptr(), ur.ptr(), u.total() * sizeof(float)) == 0 &&
                std::memcmp(v.ptr(), vr.ptr(), v.total() * sizeof(float)) == 0;
  }
  sweep_ms /= static_cast<double>(pairs.size());
  reference_ms /= static_cast<double>(pairs.size());
  const Row hs1 = dense("HS 1 level, 100 it", [&](const Pair& p) { return argus::vision::horn_schunck(p.a, p.b, hs); },
                        "whole call");
  const Row hsp_row = dense("HS pyramid", [&](const Pair& p) { return argus::vision::horn_schunck_pyramid(p.a, p.b, hsp); },
                            std::to_string(hsp.warps) + " warps x " + std::to_string(hsp.level.iterations) + " it/level");
  const Row fb = dense("Farneback", [&](const Pair& p) {
    cv::Mat flow;
    cv::calcOpticalFlowFarneback(p.a, p.b, flow, 0.5, 3, 15, 3, 5, 1.2, 0);
    return flow;
  }, "OpenCV sample settings");
  for (const auto& [preset, name] : {std::pair{cv::DISOpticalFlow::PRESET_ULTRAFAST, "DIS ultrafast"},
                                     std::pair{cv::DISOpticalFlow::PRESET_FAST, "DIS fast"},
                                     std::pair{cv::DISOpticalFlow::PRESET_MEDIUM, "DIS medium"}}) {
    auto dis = cv::DISOpticalFlow::create(preset);
    dense(name, [&](const Pair& p) {
      cv::Mat flow;
      dis->calc(p.a, p.b, flow);
      return flow;
    }, "OpenCV");
  }

  // Sparse: the same 500 points for both.
  double lk_ms = 0, plain_ms = 0, lk_epe = 0, plain_epe = 0;
  long lk_kept = 0, plain_kept = 0, total = 0;
  for (const Pair& p : pairs) {
    const auto pts = argus::vision::select_points(p.a, sel);
    total += static_cast<long>(pts.size());
    std::vector<argus::vision::TrackedPoint> tracks;
    lk_ms += time_ms(repeats, [&] { tracks = argus::vision::track_points(p.a, p.b, pts, lk); });
    std::vector<cv::Point2f> q;
    std::vector<uint8_t> st;
    std::vector<float> err;
    const cv::Size win(lk.window_px, lk.window_px);
    const cv::TermCriteria term(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, lk.max_iterations, lk.epsilon_px);
    plain_ms += time_ms(repeats, [&] {
      cv::calcOpticalFlowPyrLK(p.a, p.b, pts, q, st, err, win, lk.max_level, term, 0, lk.min_eigen_threshold);
    });
    std::vector<cv::Point2f> tq;
    std::vector<bool> keep, plain_keep;
    for (const auto& t : tracks) {
      tq.push_back(t.q);
      keep.push_back(t.status == argus::vision::TrackStatus::kOk);
    }
    for (uint8_t s : st) plain_keep.push_back(s != 0);
    int k1 = 0, k2 = 0;
    lk_epe += sparse_epe(pts, tq, keep, p.m, &k1);
    plain_epe += sparse_epe(pts, q, plain_keep, p.m, &k2);
    lk_kept += k1;
    plain_kept += k2;
  }
  const double np = static_cast<double>(pairs.size());
  rows.push_back({"LK pipeline (ours)", lk_ms / np, lk_epe / np,
                  std::to_string(lk_kept * 100 / std::max(total, 1L)) + "% kept, fwd+bwd, e<0.1px"});
  rows.push_back({"PyrLK (OpenCV)", plain_ms / np, plain_epe / np,
                  std::to_string(plain_kept * 100 / std::max(total, 1L)) + "% status ok, forward only"});

  std::printf("Optical flow on %zu pairs (rubberwhale1 and vtest frame 10 at 320x240, each moved by %zu known\n"
              "affine warps), one thread, median of %d runs; EPE = mean endpoint error [px] (sparse: over kept points)\n\n",
              pairs.size(), std::size(motions), repeats);
  std::printf("%-22s %9s %9s   %s\n", "method", "ms/frame", "EPE px", "");
  std::printf("%-22s %9.2f %9s   %s\n", "HS sweeps only", sweep_ms, "", "100 Jacobi sweeps 320x240 (eqs. 22-23)");
  std::printf("%-22s %9.2f %9s   %s\n", "HS reference sweeps", reference_ms, "",
              identical ? "same sweeps, plain schedule; result bit-identical to the above"
                        : "same sweeps, plain schedule; RESULT DIFFERS from the above");
  for (const Row& r : rows) std::printf("%-22s %9.2f %9.3f   %s\n", r.name.c_str(), r.ms, r.epe, r.note.c_str());
  std::printf("\nTargets\n");
  std::printf("  HS 320x240 x 100 it:  %.2f ms sweeps (%.2f ms whole call)   target <= 5 ms (aim 2.5): %s\n", sweep_ms,
              hs1.ms, sweep_ms <= 5.0 ? "met" : "MISSED");
  std::printf("  HS result = reference bit for bit on all %zu pairs: %s (row kernel: %s)\n", pairs.size(),
              identical ? "yes" : "NO", argus::vision::hs_sweep_kernel());
  std::printf("  HS pyramid EPE / Farneback EPE = %.3f / %.3f = %.2f   target <= 1: %s\n", hsp_row.epe, fb.epe,
              hsp_row.epe / fb.epe, hsp_row.epe <= fb.epe ? "met" : "MISSED");
  std::printf("  LK pipeline / PyrLK time = %.2f / %.2f ms = %.2fx   target <= 1.5x: %s\n", lk_ms / np, plain_ms / np,
              lk_ms / plain_ms, lk_ms <= 1.5 * plain_ms ? "met" : "MISSED");
  return 0;
}
