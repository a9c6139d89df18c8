#include "services/binocular_tracker/offline/lens_calibration.hpp"

#include <cmath>
#include <sstream>
#include <vector>

#include "common/core/error.hpp"
#include "common/core/format.hpp"
#include "common/world/renderer.hpp"
#include "common/world/world.hpp"

namespace argus::gaze {

using format::fixed;

void validate(const LensCalibrationParams& p) {
  const auto fail = [](const std::string& field, const char* rule) {
    throw usage_error("LensCalibrationParams." + field + ": " + rule);
  };
  if (p.zooms_mm.empty()) fail("zooms_mm", "needs at least one zoom");
  for (const double z : p.zooms_mm) {
    if (!(z > 0.0) || !std::isfinite(z)) fail("zooms_mm", "must be > 0");
  }
  if (p.distances_m.empty()) fail("distances_m", "needs at least one distance");
  for (const double d : p.distances_m) {
    if (!std::isfinite(d) || !(d > 0.2)) fail("distances_m", "must be finite and > 0.2 m");
  }
  if (!std::isfinite(p.focus_min_dioptre) || !std::isfinite(p.focus_max_dioptre) || p.focus_min_dioptre < 0.0 ||
      !(p.focus_min_dioptre < p.focus_max_dioptre)) {
    fail("focus_min_dioptre/focus_max_dioptre", "must be finite with 0 <= min < max");
  }
  if (!(p.f_number > 0.0) || !std::isfinite(p.f_number)) fail("f_number", "must be > 0");
  if (p.evaluations < 3 || p.evaluations > FibonacciSearch::kMaxEvaluations) fail("evaluations", "must be in [3, 60]");
  if (p.coarse_samples < 3 || p.coarse_samples > 1000) fail("coarse_samples", "must be in [3, 1000]");
  if (p.order < 1 || p.order > BivariatePolynomial::kMaxOrder) fail("order", "must be in [1, 8] (as the gaze config)");
  if (!(p.centre_fraction > 0.0) || p.centre_fraction > 1.0) fail("centre_fraction", "must be in (0, 1]");
}

LensCalibration calibrate_lens(const LensCalibrationParams& params) {
  validate(params);
  camera::EyeOptics optics = params.eyes;
  if (!optics.defocus) optics.defocus = world::DefocusParams{};
  camera::EyeRenderer eye(optics);
  // One board, its face at x = 0, wider and taller than the widest view at 10 m; the eye
  // 1.5 m up looking along +x from x = −distance (moving the eye, not the board: the world and
  // its textures are built once).
  world::Scene scene;
  world::Box board;
  board.min_m = {0.0, -30.0, -20.0};
  board.max_m = {0.2, 30.0, 20.0};
  board.material = board.top_material = world::Material::kWall;
  board.draw_bottom = true;
  scene.boxes.push_back(board);
  const world::World world(std::move(scene));
  world::Renderer renderer(world, world::RenderParams{});
  const int w = optics.width_px, h = optics.height_px;
  const cv::Rect centre(static_cast<int>(std::lround(0.5 * w * (1.0 - params.centre_fraction))),
                        static_cast<int>(std::lround(0.5 * h * (1.0 - params.centre_fraction))),
                        std::max(3, static_cast<int>(std::lround(w * params.centre_fraction))),
                        std::max(3, static_cast<int>(std::lround(h * params.centre_fraction))));
  LensCalibration out;
  cv::Mat image;
  for (const double distance : params.distances_m) {
    const Eigen::Isometry3d T_world_eye = world::camera_pose({-distance, 0.0, 1.5}, 0.0, 0.0);
    for (const double zoom : params.zooms_mm) {
      const auto sharpness_at = [&](double focus) {
        const camera::EyeLens lens{.zoom_mm = zoom, .focus_dioptre = focus, .aperture_f_number = params.f_number};
        if (eye.render(renderer, T_world_eye, lens, 0.0, image) != world::Status::kOk) {
          throw usage_error("lens calibration: the board cannot be rendered at zoom " + fixed(zoom, 1) + " mm, focus " +
                            fixed(focus, 4) + " dpt");
        }
        ++out.renders;
        const Scalar t = tenengrad(image, centre);
        return t.ok() ? t.value : std::nan("");
      };
      // A coarse scan first: far from the focus the blur reaches the clip of the defocus and
      // the sharpness is flat, which a Fibonacci search over the whole range cannot climb (its
      // first two points both on the flat). The search then runs between the neighbours of the
      // sharpest sample.
      const int n = params.coarse_samples;
      const double step = (params.focus_max_dioptre - params.focus_min_dioptre) / (n - 1);
      std::vector<double> coarse(static_cast<std::size_t>(n));
      int best = 0;
      for (int k = 0; k < n; ++k) {
        coarse[static_cast<std::size_t>(k)] = sharpness_at(params.focus_min_dioptre + k * step);
        if (coarse[static_cast<std::size_t>(k)] > coarse[static_cast<std::size_t>(best)]) best = k;
      }
      const double best_value = coarse[static_cast<std::size_t>(best)];
      // (Samples as sharp as the sharpest next to it are on its flat top: the bracket holds them.)
      int last = best;
      while (last + 1 < n && coarse[static_cast<std::size_t>(last) + 1] >= best_value) ++last;
      const double lo = params.focus_min_dioptre + std::max(0, best - 1) * step;
      const double hi = params.focus_min_dioptre + std::min(n - 1, last + 1) * step;
      // Blur below about a third of a pixel does not change an 8-bit image: the sharpness has a
      // flat top around the focus. One search keeps ties on the upper side, one on the lower:
      // they end at its two ends, and the focus is their middle.
      double ends[2] = {0.0, 0.0};
      double sharpness = best_value;
      for (int side = 0; side < 2; ++side) {
        FibonacciSearch search(lo, hi, params.evaluations,
                               side == 0 ? FibonacciSearch::Ties::kKeepUpper : FibonacciSearch::Ties::kKeepLower);
        while (!search.done()) search.report(sharpness_at(search.next()));
        ends[side] = search.best();
        sharpness = std::max(sharpness, search.best_value());
      }
      LensCalibrationRow row;
      row.zoom_mm = zoom;
      row.distance_m = distance;
      row.focus_dioptre = 0.5 * (ends[0] + ends[1]);
      row.flat_top_dpt = std::fabs(ends[0] - ends[1]);
      row.sharpness = sharpness;
      const world::ThinLens thin = camera::eye_thin_lens(
          optics, {.zoom_mm = zoom, .focus_dioptre = 1.0 / distance, .aperture_f_number = params.f_number});
      const world::DepthOfField field = world::depth_of_field(thin, 1.0);
      row.half_field_dpt = field.near_m > 0.0 ? 1.0 / field.near_m - 1.0 / distance : 0.0;
      out.rows.push_back(row);
      out.table.push_back({row.focus_dioptre, zoom, distance});
    }
  }
  out.order = params.order;
  out.fit = fit_bivariate_polynomial(params.order, out.table);
  return out;
}

std::string format_calibration_pbtxt(const LensCalibration& calibration) {
  const int order = calibration.order;
  std::ostringstream o;
  o << "# seed 001 §3.2: the sharpest focus (Fibonacci search of the Tenengrad) of a board at each distance and\n"
    << "# zoom; eq. (19) of order " << order << " fits it with a residual of "
    << (calibration.fit.status == Status::kOk ? fixed(100.0 * calibration.fit.rms_residual, 1) + " cm (rms)"
                                              : std::string("- (") + std::string(to_string(calibration.fit.status)) + ")")
    << "\n";
  o << "lens {\n  order: " << order << "\n";
  for (const LensCalibrationRow& r : calibration.rows) {
    o << "  calibration { focus_dioptre: " << fixed(r.focus_dioptre, 5) << " zoom_mm: " << fixed(r.zoom_mm, 1)
      << " distance_m: " << fixed(r.distance_m, 3) << " }\n";
  }
  o << "}\n";
  return o.str();
}

}  // namespace argus::gaze
