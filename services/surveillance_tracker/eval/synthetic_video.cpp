#include "services/surveillance_tracker/eval/synthetic_video.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "common/core/error.hpp"

namespace argus::surveillance::eval {

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
/// [m] one walking cycle (two steps); the legs and arms swing with the distance walked.
constexpr double kStrideM = 1.4;

struct Axes {
  Eigen::Vector3d right, forward, down;
};

Axes axes(const CameraRig& rig) {
  const double t = rig.tilt_deg * kDeg;
  return {{1, 0, 0}, {0, std::cos(t), -std::sin(t)}, {0, -std::sin(t), -std::cos(t)}};
}

cv::Point fixed(double x, double y) {  // 4 fractional bits for the drawing functions (shift 4)
  return {static_cast<int>(std::lround(x * 16.0)), static_cast<int>(std::lround(y * 16.0))};
}

uint8_t sat(double v) { return static_cast<uint8_t>(std::clamp(std::lround(v), 0L, 255L)); }

cv::Vec3b scale(const cv::Vec3b& c, double k) { return {sat(c[0] * k), sat(c[1] * k), sat(c[2] * k)}; }

double grey_of(const cv::Vec3b& c) { return 0.114 * c[0] + 0.587 * c[1] + 0.299 * c[2]; }

// The parts of one person, drawn as binary masks in a local canvas `roi` (image pixels).
struct Body {
  cv::Rect roi;
  cv::Mat head, coat, legs;  // CV_8UC1 of roi.size(), 255 inside
  double height_px = 0.0, foot_y = 0.0;
};

Body draw_body(double foot_x, double foot_y, double height_px, double swing) {
  const double h = height_px;
  Body b;
  b.height_px = h;
  b.foot_y = foot_y;
  const int half_w = static_cast<int>(std::ceil(0.32 * h)) + 2;
  b.roi = cv::Rect(static_cast<int>(std::floor(foot_x)) - half_w, static_cast<int>(std::floor(foot_y - h)) - 2,
                   2 * half_w + 1, static_cast<int>(std::ceil(h)) + 4);
  for (cv::Mat* m : {&b.head, &b.coat, &b.legs}) *m = cv::Mat::zeros(b.roi.size(), CV_8UC1);
  const double x0 = foot_x - b.roi.x, y0 = foot_y - b.roi.y;  // foot in canvas pixels
  const auto at = [&](double dx, double up) { return fixed(x0 + dx * h, y0 - up * h); };
  constexpr int kShift = 4;
  // Head.
  cv::ellipse(b.head, at(0.0, 0.925), cv::Size(static_cast<int>(0.06 * h * 16), static_cast<int>(0.075 * h * 16)), 0,
              0, 360, cv::Scalar(255), cv::FILLED, cv::LINE_8, kShift);
  // Torso: shoulders to hips.
  const std::vector<cv::Point> torso{at(-0.13, 0.84), at(0.13, 0.84), at(0.11, 0.47), at(-0.11, 0.47)};
  cv::fillConvexPoly(b.coat, torso, cv::Scalar(255), cv::LINE_8, kShift);
  // Arms, swinging against the legs.
  const int arm = std::max(1, static_cast<int>(std::lround(0.055 * h)));
  cv::line(b.coat, at(-0.14, 0.80), at(-0.155 + 0.5 * swing, 0.48), cv::Scalar(255), arm, cv::LINE_8, kShift);
  cv::line(b.coat, at(0.14, 0.80), at(0.155 - 0.5 * swing, 0.48), cv::Scalar(255), arm, cv::LINE_8, kShift);
  // Legs: hip to foot, swinging.
  const double leg = 0.045;
  for (const double side : {-1.0, 1.0}) {
    const double hip = side * 0.055, foot = hip + side * swing;
    const std::vector<cv::Point> quad{at(hip - leg, 0.49), at(hip + leg, 0.49), at(foot + leg * 0.8, 0.0),
                                      at(foot - leg * 0.8, 0.0)};
    cv::fillConvexPoly(b.legs, quad, cv::Scalar(255), cv::LINE_8, kShift);
  }
  return b;
}

// Colour of a coat pixel `up` (fraction of the height above the foot) for the person's look.
cv::Vec3b coat_colour(const Person& p, double up, double across) {
  switch (p.look) {
    case Look::kTextured: {
      const int band = static_cast<int>(std::floor(up / p.texture_period));
      const int check = static_cast<int>(std::floor((across + 1.0) / p.texture_period));
      return ((band + check) % 2 == 0) ? p.coat_bgr : scale(p.coat_bgr, 0.5);
    }
    case Look::kPlain:
    case Look::kDark:
    case Look::kBright:
      // Plain cloth: one colour with a soft light from above (±4 %).
      return scale(p.coat_bgr, 0.96 + 0.08 * (up - 0.47) / 0.37);
  }
  return p.coat_bgr;
}

Eigen::Vector2d ground_or_throw(const CameraRig& rig, double u, double v) {
  Eigen::Vector2d g;
  if (!ground_at_pixel(rig, {u, v}, g)) throw usage_error("synthetic video: pixel above the horizon");
  return g;
}

// Whether a person of 1.95 m standing at `g` is wholly outside the image (below its bottom
// edge, or beyond a side by more than half a body width).
bool out_of_view(const CameraRig& rig, const Eigen::Vector2d& g) {
  const Eigen::Vector2d foot = project(rig, {g.x(), g.y(), 0.0});
  const Eigen::Vector2d head = project(rig, {g.x(), g.y(), 1.95});
  const double half_width = 0.35 * std::max(0.0, foot.y() - head.y());
  return head.y() > rig.size.height || foot.x() + half_width < 0.0 || foot.x() - half_width > rig.size.width;
}

// From `from` along `dir` [unit, ground] until the person is wholly outside the image.
Eigen::Vector2d exit_along(const CameraRig& rig, const Eigen::Vector2d& from, const Eigen::Vector2d& dir) {
  Eigen::Vector2d p = from;
  for (int i = 0; i < 400; ++i) {
    p += 0.25 * dir;
    if (p.y() < 0.5 || out_of_view(rig, p)) return p;
  }
  return p;
}

double person_height_px(const CameraRig& rig, const Eigen::Vector2d& g, double height_m) {
  return project(rig, {g.x(), g.y(), 0.0}).y() - project(rig, {g.x(), g.y(), height_m}).y();
}

}  // namespace

const char* to_string(Look look) {
  switch (look) {
    case Look::kPlain: return "plain";
    case Look::kTextured: return "textured";
    case Look::kDark: return "dark";
    case Look::kBright: return "bright";
  }
  return "?";
}

Eigen::Vector2d project(const CameraRig& rig, const Eigen::Vector3d& world_m) {
  const Axes a = axes(rig);
  const Eigen::Vector3d rel = world_m - Eigen::Vector3d(0, 0, rig.height_m);
  const double zc = rel.dot(a.forward);
  const double cx = 0.5 * (rig.size.width - 1), cy = 0.5 * (rig.size.height - 1);
  return {cx + rig.focal_px * rel.dot(a.right) / zc, cy + rig.focal_px * rel.dot(a.down) / zc};
}

bool ground_at_pixel(const CameraRig& rig, const Eigen::Vector2d& pixel, Eigen::Vector2d& ground_m) {
  const Axes a = axes(rig);
  const double cx = 0.5 * (rig.size.width - 1), cy = 0.5 * (rig.size.height - 1);
  const Eigen::Vector3d dir =
      a.forward + (pixel.x() - cx) / rig.focal_px * a.right + (pixel.y() - cy) / rig.focal_px * a.down;
  if (!(dir.z() < -1e-6)) return false;
  const double s = rig.height_m / -dir.z();
  ground_m = {s * dir.x(), s * dir.y()};
  return true;
}

bool person_at(const Person& p, double t_s, Eigen::Vector2d& ground_m, double& walked_m, bool& paused) {
  if (p.path.empty() || t_s < p.start_s) return false;
  double t = t_s - p.start_s;
  walked_m = 0.0;
  for (std::size_t i = 0; i < p.path.size(); ++i) {
    if (t < p.path[i].pause_s) {
      ground_m = p.path[i].ground_m;
      paused = true;
      return true;
    }
    t -= p.path[i].pause_s;
    if (i + 1 == p.path.size()) return false;  // gone after the last stop
    const Eigen::Vector2d d = p.path[i + 1].ground_m - p.path[i].ground_m;
    const double duration = d.norm() / p.speed_mps;
    if (t < duration) {
      ground_m = p.path[i].ground_m + d * (t / duration);
      walked_m += t * p.speed_mps;
      paused = false;
      return true;
    }
    t -= duration;
    walked_m += d.norm();
  }
  return false;
}

Frame render(const Scene& scene, int index) {
  const CameraRig& rig = scene.camera;
  if (scene.background_bgr.type() != CV_8UC3 || scene.background_bgr.size() != rig.size) {
    throw usage_error("synthetic video: the background must be CV_8UC3 of the camera size");
  }
  Frame f;
  f.index = index;
  const double t = index / scene.fps;
  f.stamp_ns = static_cast<int64_t>(std::llround(t * 1e9));
  f.bgr = scene.background_bgr.clone();
  const cv::Rect image(cv::Point(0, 0), rig.size);

  struct Placed {
    const Person* person;
    Body body;
    double depth;
    bool paused;
  };
  std::vector<Placed> placed;
  for (const Person& p : scene.people) {
    Eigen::Vector2d g;
    double walked = 0.0;
    bool paused = false;
    if (!person_at(p, t, g, walked, paused)) continue;
    const Eigen::Vector2d foot = project(rig, {g.x(), g.y(), 0.0});
    const double h = person_height_px(rig, g, p.height_m);
    if (!(h > 2.0) || !std::isfinite(foot.x())) continue;
    const double swing = paused ? 0.0 : 0.16 * std::sin(2.0 * std::numbers::pi * walked / kStrideM);
    Body body = draw_body(foot.x(), foot.y(), h, swing);
    if ((body.roi & image).empty()) continue;
    placed.push_back({&p, std::move(body), g.y(), paused});
  }
  // Far ones first: the nearer person hides the farther one.
  std::stable_sort(placed.begin(), placed.end(), [](const Placed& a, const Placed& b) { return a.depth > b.depth; });

  // Shadows on the ground, under everyone, before anyone is drawn.
  if (scene.disturbances.shadow_strength > 0.0) {
    cv::Mat shade(rig.size, CV_8UC1, cv::Scalar(0));
    for (const Placed& pl : placed) {
      const double h = pl.body.height_px;
      const double fx = pl.body.roi.x + 0.5 * pl.body.roi.width - 0.5;
      cv::ellipse(shade, fixed(fx + 0.18 * h, pl.body.foot_y),
                  cv::Size(static_cast<int>(0.32 * h * 16), static_cast<int>(0.05 * h * 16 + 16)), 0, 0, 360,
                  cv::Scalar(255), cv::FILLED, cv::LINE_8, 4);
    }
    const double k = 1.0 - scene.disturbances.shadow_strength;
    for (int y = 0; y < rig.size.height; ++y) {
      const uint8_t* s = shade.ptr<uint8_t>(y);
      auto* px = f.bgr.ptr<cv::Vec3b>(y);
      for (int x = 0; x < rig.size.width; ++x) {
        if (s[x]) px[x] = scale(px[x], k);
      }
    }
  }

  cv::Mat owner(rig.size, CV_32SC1, cv::Scalar(-1));
  std::vector<long> full(placed.size(), 0);
  std::vector<cv::Rect> extent(placed.size());
  for (std::size_t i = 0; i < placed.size(); ++i) {
    const Placed& pl = placed[i];
    const Body& b = pl.body;
    const Person& p = *pl.person;
    int x_min = INT32_MAX, y_min = INT32_MAX, x_max = INT32_MIN, y_max = INT32_MIN;
    for (int y = 0; y < b.roi.height; ++y) {
      const uint8_t* hd = b.head.ptr<uint8_t>(y);
      const uint8_t* ct = b.coat.ptr<uint8_t>(y);
      const uint8_t* lg = b.legs.ptr<uint8_t>(y);
      const int iy = b.roi.y + y;
      const double up = (b.foot_y - iy) / b.height_px;
      for (int x = 0; x < b.roi.width; ++x) {
        if (!(hd[x] | ct[x] | lg[x])) continue;
        ++full[i];
        const int ix = b.roi.x + x;
        if (ix < 0 || iy < 0 || ix >= rig.size.width || iy >= rig.size.height) continue;
        x_min = std::min(x_min, ix);
        y_min = std::min(y_min, iy);
        x_max = std::max(x_max, ix);
        y_max = std::max(y_max, iy);
        const double across = (x - 0.5 * b.roi.width) / b.height_px;
        cv::Vec3b c = hd[x] ? p.skin_bgr : ct[x] ? coat_colour(p, up, across) : p.trousers_bgr;
        if (!hd[x] && !ct[x] && p.look == Look::kTextured) c = coat_colour(p, up + 0.5 * p.texture_period, across);
        f.bgr.at<cv::Vec3b>(iy, ix) = c;
        owner.at<int>(iy, ix) = static_cast<int>(i);
      }
    }
    if (x_max >= x_min) extent[i] = cv::Rect(x_min, y_min, x_max - x_min + 1, y_max - y_min + 1);
  }
  std::vector<long> owned(placed.size(), 0);
  for (int y = 0; y < rig.size.height; ++y) {
    const int* o = owner.ptr<int>(y);
    for (int x = 0; x < rig.size.width; ++x) {
      if (o[x] >= 0) ++owned[static_cast<std::size_t>(o[x])];
    }
  }
  for (std::size_t i = 0; i < placed.size(); ++i) {
    if (extent[i].empty()) continue;
    f.truth.push_back({placed[i].person->id, cv::Rect2d(extent[i]),
                       full[i] > 0 ? static_cast<double>(owned[i]) / static_cast<double>(full[i]) : 0.0,
                       placed[i].paused});
  }
  std::sort(f.truth.begin(), f.truth.end(), [](const TruthBox& a, const TruthBox& b) { return a.id < b.id; });

  // The camera: a little optical blur, the global gain (flicker, light steps), noise, JPEG.
  cv::GaussianBlur(f.bgr, f.bgr, cv::Size(0, 0), 0.6);
  cv::RNG rng(scene.seed * 0x9E3779B97F4A7C15ULL + static_cast<uint64_t>(index) * 1000003ULL + 1);
  const Disturbances& d = scene.disturbances;
  double gain = 1.0 + d.flicker * (0.6 * std::sin(2.0 * std::numbers::pi * t / 4.0) + 0.4 * rng.uniform(-1.0, 1.0));
  if (d.brightness_step > 0.0 && std::fmod(t, 8.0) >= 5.0 && std::fmod(t, 8.0) < 6.5) {
    gain *= (static_cast<int>(t / 8.0) % 2 == 0) ? 1.0 + d.brightness_step : 1.0 - d.brightness_step;
  }
  if (gain != 1.0 || d.noise_sigma > 0.0) {
    cv::Mat work;
    f.bgr.convertTo(work, CV_32FC3, gain);
    if (d.noise_sigma > 0.0) {
      cv::Mat noise(work.size(), CV_32FC3);
      rng.fill(noise, cv::RNG::NORMAL, 0.0, d.noise_sigma);
      work += noise;
    }
    work.convertTo(f.bgr, CV_8UC3);
  }
  if (d.jpeg_quality > 0) {
    std::vector<uint8_t> bytes;
    cv::imencode(".jpg", f.bgr, bytes, {cv::IMWRITE_JPEG_QUALITY, d.jpeg_quality});
    f.bgr = cv::imdecode(bytes, cv::IMREAD_COLOR);
  }
  return f;
}

Scene make_scene(const SceneRecipe& recipe, uint64_t seed) {
  if (recipe.background_bgr.empty()) throw usage_error("synthetic video: recipe '" + recipe.name + "' has no background");
  Scene s;
  s.name = recipe.name;
  s.seed = seed;
  s.fps = recipe.fps;
  s.frames = recipe.frames;
  s.disturbances = recipe.disturbances;
  uint64_t name_hash = 1469598103934665603ULL;
  for (const char c : recipe.name) name_hash = (name_hash ^ static_cast<uint8_t>(c)) * 1099511628211ULL;
  cv::RNG rng(name_hash ^ (seed * 0x9E3779B97F4A7C15ULL));
  CameraRig& rig = s.camera;
  rig.tilt_deg = rng.uniform(recipe.min_tilt_deg, recipe.max_tilt_deg);
  rig.height_m = rng.uniform(recipe.min_height_m, recipe.max_height_m);
  rig.focal_px = rng.uniform(recipe.min_focal_px, recipe.max_focal_px);

  // Background: cover-crop to the camera's aspect, resize.
  {
    const cv::Mat& bg = recipe.background_bgr;
    const double want = static_cast<double>(rig.size.width) / rig.size.height;
    cv::Rect crop(0, 0, bg.cols, bg.rows);
    if (static_cast<double>(bg.cols) / bg.rows > want) {
      crop.width = static_cast<int>(bg.rows * want);
      crop.x = (bg.cols - crop.width) / 2;
    } else {
      crop.height = static_cast<int>(bg.cols / want);
      crop.y = (bg.rows - crop.height) / 2;
    }
    cv::Mat colour = bg(crop);
    if (colour.channels() == 1) cv::cvtColor(colour, colour, cv::COLOR_GRAY2BGR);
    cv::resize(colour, s.background_bgr, rig.size, 0, 0, cv::INTER_AREA);
  }

  // The walking band: rows where a 1.75 m person is between 22 px and 55 % of the image tall.
  const double w = rig.size.width, h = rig.size.height;
  double band_top = h, band_bottom = 0.0;
  for (int v = 0; v < rig.size.height; ++v) {
    Eigen::Vector2d g;
    if (!ground_at_pixel(rig, {0.5 * w, v}, g)) continue;
    const double ph = person_height_px(rig, g, 1.75);
    if (ph >= 22.0 && ph <= 0.55 * h) {
      band_top = std::min(band_top, static_cast<double>(v));
      band_bottom = std::max(band_bottom, static_cast<double>(v));
    }
  }
  band_top = std::max(band_top, 0.35 * h);
  if (!(band_bottom > band_top + 0.15 * h)) band_bottom = std::min(h - 1.0, band_top + 0.4 * h);
  const auto band_row = [&](double a, double b) { return band_top + rng.uniform(a, b) * (band_bottom - band_top); };
  // (Every draw into a named value first: the order in which a call's arguments are
  // evaluated is unspecified, and the same seed must give the same clip with every compiler.)
  const auto inside = [&](double a, double b) {  // a ground point seen inside the band
    const double u = rng.uniform(0.2, 0.8) * w;
    const double v = band_row(a, b);
    return ground_or_throw(rig, u, v);
  };
  // Where walks start and end: 0 left, 1 right, 2 bottom (near), each wholly outside the
  // image; 3 the far end of the band, inside the image, where people are small (about 22 px).
  const auto border = [&](int side) {
    switch (side) {
      case 0: {
        const Eigen::Vector2d g = ground_or_throw(rig, 0.0, band_row(0.1, 1.0));
        return exit_along(rig, g, Eigen::Vector2d(-1.0, 0.0));
      }
      case 1: {
        const Eigen::Vector2d g = ground_or_throw(rig, w - 1.0, band_row(0.1, 1.0));
        return exit_along(rig, g, Eigen::Vector2d(1.0, 0.0));
      }
      case 2: {
        const Eigen::Vector2d g = ground_or_throw(rig, rng.uniform(0.2, 0.8) * w, h - 1.0);
        return exit_along(rig, g, Eigen::Vector2d(0.0, -1.0));
      }
      default: return ground_or_throw(rig, rng.uniform(0.25, 0.75) * w, band_top);
    }
  };

  // Background grey where people walk: coats are chosen to differ from it (a person of the
  // floor's colour is invisible to any camera-only method and would measure nothing).
  cv::Mat grey;
  cv::cvtColor(s.background_bgr, grey, cv::COLOR_BGR2GRAY);
  const double floor_grey =
      cv::mean(grey(cv::Rect(0, static_cast<int>(band_top), rig.size.width,
                             std::max(1, static_cast<int>(band_bottom - band_top)))))[0];

  uint64_t next_id = 1;
  const auto new_person = [&]() {
    Person p;
    p.id = next_id++;
    const double r = rng.uniform(0.0, 1.0);
    p.look = r < 0.4 ? Look::kPlain : r < 0.6 ? Look::kTextured : r < 0.8 ? Look::kDark : Look::kBright;
    p.height_m = rng.uniform(1.55, 1.95);
    p.speed_mps = rng.uniform(recipe.min_speed_mps, recipe.max_speed_mps);
    const auto colour = [&](double lo, double hi) {
      const int hue = rng.uniform(0, 180);
      const int saturation = rng.uniform(40, 200);
      const double value = rng.uniform(lo, hi);
      cv::Mat hsv(1, 1, CV_8UC3, cv::Scalar(hue, saturation, value));
      cv::Mat bgr;
      cv::cvtColor(hsv, bgr, cv::COLOR_HSV2BGR);
      return bgr.at<cv::Vec3b>(0, 0);
    };
    switch (p.look) {
      case Look::kDark: p.coat_bgr = colour(15, 45); break;
      case Look::kBright: p.coat_bgr = colour(205, 250); break;
      case Look::kPlain:
      case Look::kTextured: p.coat_bgr = colour(60, 220); break;
    }
    for (int tries = 0; tries < 8 && std::abs(grey_of(p.coat_bgr) - floor_grey) < 35.0; ++tries) {
      p.coat_bgr = floor_grey > 128 ? colour(15, std::max(20.0, floor_grey - 50)) : colour(std::min(250.0, floor_grey + 50), 250);
    }
    p.trousers_bgr = rng.uniform(0.0, 1.0) < 0.5 ? scale(p.coat_bgr, 0.8) : colour(25, 110);
    if (std::abs(grey_of(p.trousers_bgr) - floor_grey) < 25.0) p.trousers_bgr = scale(p.coat_bgr, 0.8);
    const cv::Vec3b skins[] = {{110, 140, 190}, {80, 110, 160}, {60, 80, 110}, {150, 180, 220}};
    p.skin_bgr = skins[rng.uniform(0, 4)];
    p.texture_period = rng.uniform(0.05, 0.09);
    return p;
  };
  const double duration = s.frames / s.fps;
  const auto time_to = [](const Eigen::Vector2d& a, const Eigen::Vector2d& b, double v) { return (b - a).norm() / v; };

  // 1. A crossing pair: both reach the crossing point at t_c.
  {
    const double t_c = rng.uniform(0.15, 0.3) * duration;
    const Eigen::Vector2d x = inside(0.3, 0.8);
    Person a = new_person(), b = new_person();
    const Eigen::Vector2d a0 = border(0), b0 = border(rng.uniform(0.0, 1.0) < 0.5 ? 1 : 2);
    a.path = {{a0}, {exit_along(rig, x, (x - a0).normalized())}};
    b.path = {{b0}, {exit_along(rig, x, (x - b0).normalized())}};
    a.start_s = t_c - time_to(a0, x, a.speed_mps);
    b.start_s = t_c - time_to(b0, x, b.speed_mps);
    s.people.push_back(a);
    s.people.push_back(b);
  }
  // 2. A meeting pair: they walk up to each other, stand together, and go back.
  {
    const double t_m = rng.uniform(0.4, 0.55) * duration;
    const Eigen::Vector2d m = inside(0.3, 0.9);
    Person a = new_person(), b = new_person();
    const Eigen::Vector2d a0 = border(0), b0 = border(1);
    const Eigen::Vector2d e = (b0 - a0).normalized();
    const Eigen::Vector2d am = m - 0.35 * e, bm = m + 0.35 * e;
    const double stand = rng.uniform(2.0, 4.0);
    a.path = {{a0}, {am, stand}, {a0}};
    b.path = {{b0}, {bm, stand}, {b0}};
    a.start_s = t_m - time_to(a0, am, a.speed_mps);
    b.start_s = t_m - time_to(b0, bm, b.speed_mps);
    s.people.push_back(a);
    s.people.push_back(b);
  }
  // 3. A person who walks in, stands for a few seconds, and walks out elsewhere.
  {
    Person p = new_person();
    p.speed_mps = std::max(recipe.min_speed_mps, 0.7 * p.speed_mps);
    const int from = rng.uniform(0, 4);
    p.path = {{border(from)}, {inside(0.2, 0.8), rng.uniform(3.0, 6.0)}, {border((from + 1 + rng.uniform(0, 3)) % 4)}};
    p.start_s = rng.uniform(0.05, 0.6) * duration;
    s.people.push_back(p);
  }
  // 4. Others, in every direction.
  for (int i = 0; i < recipe.extra_walkers; ++i) {
    Person p = new_person();
    const int from = rng.uniform(0, 4);
    const int to = (from + 1 + rng.uniform(0, 3)) % 4;
    p.path = {{border(from)}, {border(to)}};
    p.start_s = rng.uniform(0.0, 0.75) * duration;
    s.people.push_back(p);
  }
  // 5. Someone already in view in the first frame, who soon walks away (a background that
  //    learnt them leaves a "ghost" where they stood).
  if (recipe.person_in_first_frame) {
    Person p = new_person();
    const Eigen::Vector2d g = inside(0.3, 0.9);
    p.path = {{g, rng.uniform(0.5, 2.0)}, {border(rng.uniform(0, 3))}};
    p.start_s = 0.0;
    s.people.push_back(p);
  }
  return s;
}

}  // namespace argus::surveillance::eval
