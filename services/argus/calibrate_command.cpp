// argus calibrate lens [--camera CAMERA.pbtxt] [--zooms …] [--distances …] [-o ROWS.pbtxt]
// [--plot FOCUS.png]: seed 001 §3.2's calibration of the head's lens on the simulated eye
// (services/binocular_tracker/offline/lens_calibration.hpp does the work).

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>

#include "camera_source.pb.h"
#include "common/config/loader.hpp"
#include "common/core/error.hpp"
#include "common/core/format.hpp"
#include "common/viz/line_plot.hpp"
#include "services/argus/commands.hpp"
#include "services/binocular_tracker/offline/lens_calibration.hpp"

namespace argus::cli {

namespace {

using format::fixed;

struct CalibrateOptions {
  std::string camera = "deploy/surveillance/camera_head.pbtxt";
  std::vector<double> zooms_mm, distances_m;
  double f_number = 1.2;
  int evaluations = 20;
  int order = 3;
  std::string output, plot;
};

int run_lens(const CalibrateOptions& o) {
  gaze::LensCalibrationParams p;
  config::CameraSourceConfig cfg;
  config::LoadedConfig loaded;
  config::load(o.camera, {}, &cfg, &loaded);
  p.eyes = camera::eye_optics(cfg);
  p.eyes.reference_f_number = 0.0;  // the exposure does not matter to where the image is sharpest
  if (!o.zooms_mm.empty()) p.zooms_mm = o.zooms_mm;
  if (!o.distances_m.empty()) p.distances_m = o.distances_m;
  p.f_number = o.f_number;
  p.evaluations = o.evaluations;
  p.order = o.order;
  std::cout << "calibrating the lens of " << o.camera << " (" << p.eyes.width_px << "x" << p.eyes.height_px << ", "
            << fixed(p.eyes.sensor_width_mm, 1) << " mm sensor) at f/" << fixed(p.f_number, 1) << ": "
            << p.zooms_mm.size() << " zooms x " << p.distances_m.size() << " distances, " << p.coarse_samples << " + 2 x "
            << p.evaluations << " renders each" << std::endl;
  const gaze::LensCalibration c = gaze::calibrate_lens(p);
  if (c.fit.status != gaze::Status::kOk) {
    throw runtime_error(std::string("the rows do not determine the order-") + std::to_string(p.order) +
                        " polynomial of eq. (19) (" + std::string(gaze::to_string(c.fit.status)) +
                        "): give more zooms and distances or a lower --order");
  }
  // Per row: the sharpest focus found, and the auto-focus of §3.3 through the fit (eq. (20)
  // solved for the focus at the row's distance), both against the thin lens' 1 / distance.
  std::cout << "zoom mm  distance m  sharpest dpt  1/distance  error dpt  eq.(20) focus dpt  its error  half depth of "
               "field dpt\n";
  double worst = 0.0, worst_fit = 0.0;
  for (const auto& r : c.rows) {
    const double err = r.focus_dioptre - 1.0 / r.distance_m;
    const gaze::Scalar f = gaze::focus_for_depth(c.fit.polynomial, r.distance_m, r.zoom_mm,
                                                 {.focus_min = p.focus_min_dioptre, .focus_max = p.focus_max_dioptre});
    const double fit_err = f.value - 1.0 / r.distance_m;
    worst = std::max(worst, std::fabs(err) / std::max(r.half_field_dpt, 1e-12));
    worst_fit = std::max(worst_fit, std::fabs(fit_err));
    std::cout << fixed(r.zoom_mm, 1) << "  " << fixed(r.distance_m, 2) << "  " << fixed(r.focus_dioptre, 5) << "  "
              << fixed(1.0 / r.distance_m, 5) << "  " << fixed(err, 5) << "  " << fixed(f.value, 5) << "  "
              << fixed(fit_err, 5) << "  " << fixed(r.half_field_dpt, 4) << "\n";
  }
  std::cout << "renders: " << c.renders << "; worst error of the sharpest focus: " << fixed(100.0 * worst, 1)
            << " % of the half depth of field (1 px circle at f/" << fixed(p.f_number, 1)
            << "); worst error of the auto-focus through eq. (20): " << fixed(worst_fit, 4) << " dpt\n";
  std::cout << "eq. (19) of order " << p.order << " fits the rows with a residual of "
            << fixed(100.0 * c.fit.rms_residual, 2) << " cm (rms)\n";
  const std::string rows = gaze::format_calibration_pbtxt(c);
  if (!o.output.empty()) {
    std::ofstream out(o.output);
    if (!(out << rows)) throw runtime_error("cannot write " + o.output);
    std::cout << "rows for the gaze config (lens { … }): " << o.output << "\n";
  } else {
    std::cout << "\n" << rows;
  }
  if (!o.plot.empty()) {
    std::vector<viz::Series> series;
    for (const double zoom : p.zooms_mm) {
      viz::Series found, truth;
      found.label = fixed(zoom, 1) + " mm: sharpest focus";
      std::vector<std::pair<double, double>> points;
      for (const auto& r : c.rows) {
        if (r.zoom_mm == zoom) points.emplace_back(r.distance_m, r.focus_dioptre);
      }
      std::sort(points.begin(), points.end());
      for (const auto& [d, f] : points) {
        found.x.push_back(d);
        found.y.push_back(f);
      }
      series.push_back(std::move(found));
    }
    viz::Series ideal;
    ideal.label = "1 / distance (the thin lens)";
    const auto [nearest, farthest] = std::minmax_element(p.distances_m.begin(), p.distances_m.end());
    for (double d = *nearest; d <= *farthest + 1e-9; d += 0.05) {
      ideal.x.push_back(d);
      ideal.y.push_back(1.0 / d);
    }
    series.push_back(std::move(ideal));
    viz::PlotOptions po;
    po.title = "lens calibration (seed 001 3.2): Fibonacci search of the Tenengrad";
    po.x_label = "board distance [m]";
    po.y_label = "focus setting [dpt]";
    po.y_from_zero = true;
    viz::write_png(o.plot, viz::plot_lines(series, po));
    std::cout << "picture: " << o.plot << "\n";
  }
  return 0;
}

}  // namespace

Command add_calibrate(CLI::App& app) {
  app.require_subcommand(1);
  auto o = std::make_shared<CalibrateOptions>();
  auto* lens = app.add_subcommand(
      "lens",
      "seed 001 §3.2 on the simulated eye: for each zoom and board distance, the sharpest focus by a Fibonacci "
      "search of the Tenengrad through the thin lens; the rows for the gaze config's lens { calibration … } and "
      "the fit of eq. (19)");
  lens->add_option("--camera", o->camera, "The eyes' camera config (synthetic:stereo_head): image size, sensor width")
      ->check(CLI::ExistingFile)
      ->capture_default_str();
  lens->add_option("--zooms", o->zooms_mm, "Zoom settings [mm] (default 12.5 25 37.5 50 62.5 75)")
      ->check(CLI::Range(1.0, 1000.0));
  lens->add_option("--distances", o->distances_m, "Board distances [m] (default 1.25 1.5 2 2.5 3 4 5 6.5 8 10)")
      ->check(CLI::Range(0.25, 1000.0));
  lens->add_option("--f-number", o->f_number, "Aperture of the calibration (wide: the sharpest maximum)")
      ->check(CLI::Range(0.5, 64.0))
      ->capture_default_str();
  lens->add_option("--evaluations", o->evaluations,
                   "Evaluations of each of a row's two Fibonacci searches, after a coarse scan of 21 renders (20 "
                   "bracket the focus to 1/8856 of the two scan steps around its sharpest sample)")
      ->check(CLI::Range(3, 60))
      ->capture_default_str();
  lens->add_option("--order", o->order, "Order of the polynomial of eq. (19) (the gaze config takes 1-8)")
      ->check(CLI::Range(1, 8))
      ->capture_default_str();
  lens->add_option("-o,--output", o->output, "Write the config rows here (default: print them)");
  lens->add_option("--plot", o->plot, "Picture of the sharpest focus against the distance, per zoom (PNG)");
  return [o, lens]() -> int { return lens->parsed() ? run_lens(*o) : -1; };
}

}  // namespace argus::cli
