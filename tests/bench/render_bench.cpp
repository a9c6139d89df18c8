// Synthetic-world renderer: milliseconds per frame (one thread) at 320x240 and 640x480 for a
// city view (UAV in a street, 10 m up, looking along it) and a plaza view (surveillance
// camera 8 m up, 90 degree field of view, looking down), beside baselines measured in the
// same run on the same machine: cv::remap of a 640x480 BGR texture (bilinear, one lookup per
// pixel) and a memset + copy of the frame. Target (issue): 640x480 in at most 5 ms. Also the
// time to generate the textures (once per Renderer), and the head's eye through the thin-lens
// defocus beside the same eye without (--view head_eye for that part alone).
//
//   build/bench/render_bench [--repeats 50] [--save DIR] [--view NAME]
//                                 (--save writes the views as PNG; --view: only views whose
//                                  name contains NAME, e.g. for perf)
//   build/bench/render_bench --digest          (no timing: one FNV-1a digest per rendered
//                                               frame, colour and depth, and per texture set)
// --digest is the regression check for renderer optimisations that must not change a single
// pixel: record its output before a change, compare (diff) after.

#include <CLI/CLI.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <functional>
#include <string>
#include <vector>

#include "common/world/hash.hpp"
#include "common/world/renderer.hpp"
#include "common/world/thin_lens.hpp"
#include "world.pb.h"

namespace {

using Clock = std::chrono::steady_clock;

// Per-thread CPU time [ms] of `repeats` runs after two warm-ups: the median and the minimum.
// CPU time, not wall time, so that other processes on a shared machine do not count; the
// minimum is the figure least disturbed by them (caches shared with other work still are).
struct Timing {
  double median_ms, min_ms;
};
double thread_ms() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) * 1e-6;
}
Timing time_ms(int repeats, const std::function<void(int)>& f) {
  f(0);
  f(1);
  std::vector<double> t;
  for (int r = 0; r < repeats; ++r) {
    const double t0 = thread_ms();
    f(r);
    t.push_back(thread_ms() - t0);
  }
  std::sort(t.begin(), t.end());
  return {t[t.size() / 2], t.front()};
}

struct View {
  std::string name;
  argus::config::WorldConfig config;
  Eigen::Vector3d position_m;
  double yaw_rad, pitch_down_rad, hfov_rad;
  double speed_mps;  // the camera moves along its heading between frames (30 Hz)
};

// FNV-1a, 64 bit.
uint64_t fnv1a(const void* data, size_t n, uint64_t h = 0xcbf29ce484222325ULL) {
  const auto* p = static_cast<const uint8_t*>(data);
  for (size_t k = 0; k < n; ++k) {
    h ^= p[k];
    h *= 0x100000001b3ULL;
  }
  return h;
}
uint64_t mat_digest(const cv::Mat& m) {
  uint64_t h = 0xcbf29ce484222325ULL;
  for (int j = 0; j < m.rows; ++j) h = fnv1a(m.ptr(j), m.cols * m.elemSize(), h);
  return h;
}

// Prints a digest line per frame for a fixed, wide set of scenes, render params, intrinsics,
// poses (hand-picked ones: along streets, near walls, at the ground, among people, inside
// boxes, below ground; plus seeded random ones) and times, with and without depth; and per
// texture set for a few seeds. The last line digests all lines.
int run_digest() {
  namespace w = argus::world;
  uint64_t all = 0xcbf29ce484222325ULL;
  auto line = [&all](const std::string& s) {
    std::printf("%s\n", s.c_str());
    all = fnv1a(s.data(), s.size(), all);
  };
  char buf[512];
  for (const uint64_t seed : {1ULL, 2ULL, 77ULL, 123456789ULL}) {
    const w::TextureSet ts(seed);
    uint64_t h = fnv1a(ts.detail().data(), ts.detail().size());
    for (int m = 0; m < w::kMaterialCount; ++m) {
      const auto& mt = ts.material(static_cast<w::Material>(m));
      h = fnv1a(mt.texels.data(), mt.texels.size() * sizeof(uint32_t), h);
      h = fnv1a(mt.level_offset.data(), sizeof mt.level_offset, h);
      h = fnv1a(&mt.texels_per_m_log2, sizeof mt.texels_per_m_log2, h);
    }
    for (int l = 0; l < w::kDetailLevels; ++l) {
      const uint32_t o = ts.detail_level_offset(l);
      h = fnv1a(&o, sizeof o, h);
    }
    std::snprintf(buf, sizeof buf, "textures seed %llu %016llx", static_cast<unsigned long long>(seed),
                  static_cast<unsigned long long>(h));
    line(buf);
  }

  struct Pose {
    Eigen::Vector3d p;
    double yaw, pitch, roll, t;
  };
  struct Case {
    std::string name;
    argus::config::WorldConfig config;
    std::vector<Pose> poses;
  };
  std::vector<Case> cases;
  {
    Case c;
    c.name = "city";
    c.poses = {{{48.0, 6.0, 10.0}, M_PI / 2, 0.15, 0.0, 0.0},
               {{48.0, 6.0, 10.0}, M_PI / 2, 0.15, 0.0, 1.0 / 30},
               {{48.0, 30.0, 10.0}, M_PI / 2, 0.15, 0.0, 0.8},
               {{48.0, 6.0, 3.0}, M_PI / 2, 0.05, 0.0, 0.0},
               {{48.0, 6.0, 1.0}, 0.3, 0.6, 0.1, 2.0},        // low, at the ground
               {{48.0, 6.0, 10.0}, 1.0, M_PI / 2, 0.0, 0.0},  // straight down
               {{44.5, 20.0, 5.0}, M_PI, 0.0, 0.0, 0.0},      // near a facade
               {{44.1, 20.0, 5.0}, M_PI + 0.4, -0.2, 0.3, 0.0},
               {{20.0, 20.0, 5.0}, 0.0, 0.0, 0.0, 0.0},       // inside a building
               {{48.0, 6.0, -1.0}, 0.5, 0.1, 0.0, 0.0},       // below ground
               {{100.0, -50.0, 60.0}, 0.8, 0.4, 0.0, 3.0},    // high above, outside
               {{48.0, 6.0, 10.0}, 2.0, -0.5, 0.0, 0.0},      // looking up: sky
               {{0.0, 0.0, 2.0}, 0.785, 0.02, -0.05, 5.0}};   // junction
    cases.push_back(c);
  }
  {
    Case c;
    c.name = "plaza";
    c.config.set_scene(argus::config::WorldConfig::PLAZA);
    c.poses = {{{-20.0, -15.0, 8.0}, std::atan2(15.0, 20.0), 0.45, 0.0, 0.0},
               {{-20.0, -15.0, 8.0}, std::atan2(15.0, 20.0), 0.45, 0.0, 7.3},
               {{0.0, 0.0, 1.6}, 0.0, 0.0, 0.0, 2.0},          // eye height among people
               {{0.0, 0.0, 1.6}, 2.1, 0.1, 0.0, 11.0},
               {{5.0, -3.0, 1.6}, -1.0, 0.2, 0.0, 20.0},
               {{0.0, 0.0, 30.0}, 0.0, M_PI / 2, 0.0, 4.0},    // overhead
               {{19.0, 0.0, 1.5}, 0.0, 0.0, 0.0, 0.0},         // against the wall
               {{-10.0, 8.0, 0.3}, 0.7, 0.3, 0.2, 33.3}};
    cases.push_back(c);
  }
  {
    Case c;
    c.name = "course";
    c.config.set_scene(argus::config::WorldConfig::OBSTACLE_COURSE);
    c.poses = {{{2.0, 0.0, 1.5}, 0.0, 0.05, 0.0, 0.0},
               {{2.0, 0.0, 1.5}, 0.0, 0.05, 0.0, 1.0 / 30},
               {{25.0, 0.0, 1.5}, 0.0, 0.05, 0.0, 3.0},   // under the ceiling, mover ahead
               {{30.0, -2.0, 1.0}, 0.3, 0.0, 0.0, 6.0},   // near the crossing object
               {{44.0, -1.0, 1.5}, 0.0, 0.0, 0.0, 0.0},   // at the frontal obstacle
               {{10.0, 4.8, 2.0}, M_PI / 2, 0.0, 0.0, 0.0},  // nose at a wall
               {{10.0, 0.0, 1.5}, -0.7, 0.8, -0.3, 9.0}};
    cases.push_back(c);
  }
  // Seeded random poses in each scene, times in [0, 60) s.
  argus::world::detail::Rng rng(20240607);
  for (auto& c : cases) {
    const argus::world::World world(c.config);
    const Eigen::Vector3d lo = world.bounds_min_m(), hi = world.bounds_max_m();
    for (int k = 0; k < 12; ++k) {
      Pose p;
      p.p = {rng.uniform(std::max(lo.x(), -60.0), std::min(hi.x(), 260.0)),
             rng.uniform(std::max(lo.y(), -60.0), std::min(hi.y(), 260.0)), rng.uniform(0.2, 25.0)};
      p.yaw = rng.uniform(-M_PI, M_PI);
      p.pitch = rng.uniform(-0.6, 1.4);
      p.roll = rng.uniform(-0.4, 0.4);
      p.t = rng.uniform(0.0, 60.0);
      c.poses.push_back(p);
    }
  }

  std::vector<argus::world::PinholeCamera> cams;
  for (const auto& size : {cv::Size(320, 240), cv::Size(640, 480)}) {
    for (const double hfov_deg : {60.0, 90.0}) {
      cams.push_back(argus::world::pinhole_from_hfov(size.width, size.height, hfov_deg * M_PI / 180.0));
    }
  }
  {
    argus::world::PinholeCamera c;  // odd size, fx != fy, off-centre principal point
    c.width_px = 97;
    c.height_px = 61;
    c.fx_px = 70.0;
    c.fy_px = 64.5;
    c.cx_px = 40.25;
    c.cy_px = 33.7;
    cams.push_back(c);
    c.width_px = 752;  // stereo-head-like: long lens
    c.height_px = 480;
    c.fx_px = c.fy_px = 1400.0;
    c.cx_px = 375.5;
    c.cy_px = 239.5;
    cams.push_back(c);
  }

  for (const auto& c : cases) {
    const argus::world::World world(c.config);
    for (int variant = 0; variant < 2; ++variant) {
      argus::world::RenderParams params = argus::world::render_params(c.config);
      if (variant == 1) {
        params.noise_stddev = 3.5;
        params.exposure_gain = 1.3;
        params.near_clip_m = 0.4;
      }
      argus::world::Renderer renderer(world, params);
      cv::Mat img, depth;
      for (size_t pi = 0; pi < c.poses.size(); ++pi) {
        const Pose& p = c.poses[pi];
        const auto T = argus::world::camera_pose(p.p, p.yaw, p.pitch, p.roll);
        for (size_t ci = 0; ci < cams.size(); ++ci) {
          if (variant == 1 && ci % 2 == 1) continue;
          const bool with_depth = (pi + ci) % 2 == 0;
          const auto st = renderer.render(T, cams[ci], p.t, img, with_depth ? &depth : nullptr);
          std::snprintf(buf, sizeof buf, "%s v%d pose %2zu cam %zu status %d bgr %016llx depth %016llx",
                        c.name.c_str(), variant, pi, ci, static_cast<int>(st),
                        static_cast<unsigned long long>(mat_digest(img)),
                        static_cast<unsigned long long>(with_depth ? mat_digest(depth) : 0));
          line(buf);
        }
      }
    }
  }
  {  // The thin-lens defocus of a plaza frame at a few lens settings (thin_lens.hpp).
    argus::config::WorldConfig config;
    config.set_scene(argus::config::WorldConfig::PLAZA);
    const argus::world::World world(config);
    argus::world::Renderer renderer(world, argus::world::render_params(config));
    cv::Mat img, depth, out;
    const auto T = argus::world::camera_pose({0.0, -14.0, 1.5}, M_PI / 2, 0.08, 0.0);
    (void)renderer.render(T, cams[0], 2.0, img, &depth);
    argus::world::Defocus defocus;
    for (const double focus : {0.0, 0.2, 1.0}) {
      for (const double n : {1.2, 4.0, 16.0}) {
        const auto st = defocus.apply(img, depth, {.focal_length_mm = 25.0, .f_number = n, .focus_dioptre = focus,
                                                   .pixel_pitch_mm = 0.0275}, out);
        std::snprintf(buf, sizeof buf, "defocus %.1f dpt f/%.1f status %d bgr %016llx", focus, n,
                      static_cast<int>(st), static_cast<unsigned long long>(mat_digest(out)));
        line(buf);
      }
    }
  }
  std::snprintf(buf, sizeof buf, "all %016llx", static_cast<unsigned long long>(all));
  line(buf);
  return 0;
}

// The binocular head's eye (deploy/surveillance: 320x240, 25 mm on an 8.8 mm sensor, 1.5 m up
// at the south end of the plaza looking north at people 3-8 m away) rendered as a pinhole
// frame, beside the same frame with its depth and the thin-lens defocus (common/world/
// thin_lens.hpp) at three lens settings. Target (issue 30): with blur within 2x of without.
int run_defocus(int repeats, const std::string& save_dir) {
  namespace w = argus::world;
  argus::config::WorldConfig config;
  config.set_scene(argus::config::WorldConfig::PLAZA);
  const w::World world(config);
  w::Renderer renderer(world, w::render_params(config));
  w::PinholeCamera cam = w::pinhole_from_hfov(320, 240, 1.0);
  cam.fx_px = cam.fy_px = 25.0 * 320 / 8.8;
  const Eigen::Vector3d eye(0.0, -14.0, 1.5);
  const auto pose = [&](int r) {
    return w::camera_pose(eye, M_PI / 2 + 0.05 * std::sin(r * 0.3), 0.08, 0.0);
  };
  cv::Mat img, depth, out;
  const Timing plain = time_ms(repeats, [&](int r) { (void)renderer.render(pose(r), cam, r / 25.0, img); });
  std::printf("\nhead eye 320x240, 25 mm (fx %.0f px): pinhole render %.3f ms min / %.3f median\n", cam.fx_px,
              plain.min_ms, plain.median_ms);
  const Timing with_depth =
      time_ms(repeats, [&](int r) { (void)renderer.render(pose(r), cam, r / 25.0, img, &depth); });
  std::printf("%-34s %10s %10s %12s %12s\n", "lens", "min ms", "median ms", "/ pinhole", "max blur px");
  std::printf("%-34s %10.3f %10.3f %12.2f %12s\n", "(pinhole with its depth)", with_depth.min_ms,
              with_depth.median_ms, with_depth.min_ms / plain.min_ms, "");
  struct Setting {
    const char* name;
    double focus_dioptre, f_number;
  };
  for (const Setting& st : {Setting{"focused at 5 m, f/4", 0.2, 4.0}, Setting{"focused at 5 m, f/1.2", 0.2, 1.2},
                            Setting{"focused at 1 m, f/1.2 (worst)", 1.0, 1.2}}) {
    w::Defocus defocus;
    const w::ThinLens lens{.focal_length_mm = 25.0, .f_number = st.f_number, .focus_dioptre = st.focus_dioptre,
                           .pixel_pitch_mm = 8.8 / 320};
    bool ok = true;
    const Timing t = time_ms(repeats, [&](int r) {
      ok = ok && renderer.render(pose(r), cam, r / 25.0, img, &depth) == w::Status::kOk &&
           defocus.apply(img, depth, lens, out) == w::Status::kOk;
    });
    if (!ok) {
      std::fprintf(stderr, "defocus failed at %s\n", st.name);
      return 1;
    }
    std::printf("%-34s %10.3f %10.3f %12.2f %12.1f\n", st.name, t.min_ms, t.median_ms, t.min_ms / plain.min_ms,
                defocus.last_max_blur_px());
    if (!save_dir.empty()) {
      std::string name = std::string("head_eye_") + st.name;
      for (char& c : name) c = std::isalnum(static_cast<unsigned char>(c)) != 0 ? c : '_';
      cv::imwrite(save_dir + "/" + name + ".png", out);
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Renderer time per frame beside cv::remap and memcpy baselines"};
  int repeats = 50;
  std::string save_dir;
  app.add_option("--repeats", repeats, "timed runs per case (median reported)")->check(CLI::PositiveNumber);
  app.add_option("--save", save_dir, "write each view as PNG into this folder");
  std::string only_view;
  app.add_option("--view", only_view, "time only the views whose name contains this");
  bool digest = false;
  app.add_flag("--digest", digest, "print digests of a fixed set of frames and textures, no timing");
  CLI11_PARSE(app, argc, argv);
  if (digest) return run_digest();

  cv::setNumThreads(1);

  // Baselines at 640x480.
  cv::Mat texture(480, 640, CV_8UC3);
  cv::randu(texture, 0, 255);
  cv::Mat mapx(480, 640, CV_32F), mapy(480, 640, CV_32F), remapped, frame(480, 640, CV_8UC3), copy;
  for (int j = 0; j < 480; ++j) {
    for (int i = 0; i < 640; ++i) {
      mapx.at<float>(j, i) = static_cast<float>(i) * 0.97F + 7.3F;
      mapy.at<float>(j, i) = static_cast<float>(j) * 0.97F + 5.1F;
    }
  }
  const Timing remap = time_ms(repeats, [&](int) {
    cv::remap(texture, remapped, mapx, mapy, cv::INTER_LINEAR, cv::BORDER_WRAP);
  });
  const Timing copy_t = time_ms(repeats, [&](int r) {
    std::memset(frame.data, r & 255, frame.total() * frame.elemSize());
    frame.copyTo(copy);
  });
  const double remap_ms = remap.min_ms, copy_ms = copy_t.min_ms;
  std::printf("baseline 640x480 (min / median ms): cv::remap bilinear %.3f / %.3f, "
              "memset+copy %.3f / %.3f\n",
              remap.min_ms, remap.median_ms, copy_t.min_ms, copy_t.median_ms);

  std::vector<View> views;
  {
    View v;
    v.name = "city_forward";
    v.position_m = {48.0, 6.0, 10.0};  // street 1 (8 m wide), 10 m up (seed 002 cruise height)
    v.yaw_rad = M_PI / 2;             // along the street (+y)
    v.pitch_down_rad = 0.15;
    v.hfov_rad = 60.0 * M_PI / 180.0;
    v.speed_mps = 1.0;
    views.push_back(v);
    v.name = "city_street_3m";
    v.position_m = {48.0, 6.0, 3.0};  // street 1, 3 m up
    v.pitch_down_rad = 0.05;
    views.push_back(v);
  }
  {
    View v;
    v.name = "plaza_wide";
    v.config.set_scene(argus::config::WorldConfig::PLAZA);
    v.position_m = {-20.0, -15.0, 8.0};  // a pole at a corner of the plaza, 8 m up
    v.yaw_rad = std::atan2(15.0, 20.0);
    v.pitch_down_rad = 0.45;
    v.hfov_rad = 90.0 * M_PI / 180.0;
    v.speed_mps = 0.0;
    views.push_back(v);
  }
  {
    View v;
    v.name = "obstacle_course";
    v.config.set_scene(argus::config::WorldConfig::OBSTACLE_COURSE);
    v.position_m = {2.0, 0.0, 1.5};
    v.yaw_rad = 0.0;
    v.pitch_down_rad = 0.05;
    v.hfov_rad = 70.0 * M_PI / 180.0;
    v.speed_mps = 1.0;
    views.push_back(v);
  }

  // Texture generation: once per Renderer (every camera, test and mission start pays it).
  const Timing tex = time_ms(3, [](int r) {
    const argus::world::TextureSet ts(static_cast<uint64_t>(r) + 1U);
    if (ts.detail().empty()) std::abort();
  });
  std::printf("TextureSet (min / median ms): %.3f / %.3f\n", tex.min_ms, tex.median_ms);

  std::printf("%-16s %-8s %10s %10s %12s %12s\n", "view", "size", "min ms", "median ms",
              "min/remap", "min/copy");
  for (const auto& view : views) {
    if (view.name.find(only_view) == std::string::npos) continue;
    const argus::world::World world(view.config);
    argus::world::Renderer renderer(world, argus::world::render_params(view.config));
    const Eigen::Vector3d heading(std::cos(view.yaw_rad), std::sin(view.yaw_rad), 0.0);
    for (const auto& size : {cv::Size(320, 240), cv::Size(640, 480)}) {
      const auto cam = argus::world::pinhole_from_hfov(size.width, size.height, view.hfov_rad);
      cv::Mat img;
      bool ok = true;
      const Timing ms = time_ms(repeats, [&](int r) {
        const double t = r / 30.0;
        const auto T = argus::world::camera_pose(view.position_m + view.speed_mps * t * heading,
                                                 view.yaw_rad, view.pitch_down_rad);
        ok = ok && renderer.render(T, cam, t, img) == argus::world::Status::kOk;
      });
      if (!ok) {
        std::fprintf(stderr, "render failed for %s\n", view.name.c_str());
        return 1;
      }
      const std::string sz = std::to_string(size.width) + "x" + std::to_string(size.height);
      std::printf("%-16s %-8s %10.3f %10.3f %12.2f %12.2f\n", view.name.c_str(), sz.c_str(),
                  ms.min_ms, ms.median_ms, ms.min_ms / remap_ms, ms.min_ms / copy_ms);
      if (!save_dir.empty()) {
        const auto T = argus::world::camera_pose(view.position_m, view.yaw_rad, view.pitch_down_rad);
        (void)renderer.render(T, cam, 0.0, img);
        cv::imwrite(save_dir + "/" + view.name + "_" + sz + ".png", img);
      }
    }
  }
  if (std::string("head_eye_defocus").find(only_view) != std::string::npos) return run_defocus(repeats, save_dir);
  return 0;
}
