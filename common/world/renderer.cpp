#include "common/world/renderer.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
// SSE2 (every x86-64) for the span set-up, shading and sky search; the portable scalar code
// gives the same bytes (build with -DARGUS_WORLD_NO_SSE2 to check it with the digests of
// tests/bench/render_bench --digest).
#if defined(__SSE2__) && !defined(ARGUS_WORLD_NO_SSE2)
#define ARGUS_WORLD_SSE2 1
#include <emmintrin.h>
#endif

#include "common/core/error.hpp"
#include "common/world/hash.hpp"
#include "world.pb.h"

namespace argus::world {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

constexpr double kTexturePeriodM = 32.0;  // common period of all tiles (8 texels/m x 256)

// Sky colour (B, G, R) by the sine of the elevation of the view ray, kSkyLut steps over
// [-1, 1]: haze at and below the horizon, deepening blue towards the zenith.
constexpr int kSkyLut = 1024;
struct SkyLut {
  uint8_t bgr[kSkyLut][3];
  SkyLut() {
    for (int k = 0; k < kSkyLut; ++k) {
      const double s = 2.0 * (k + 0.5) / kSkyLut - 1.0;
      const double t = s <= 0.0 ? 0.0 : std::sqrt(s);
      const double horizon[3] = {228.0, 218.0, 205.0};
      const double zenith[3] = {190.0, 125.0, 70.0};
      for (int c = 0; c < 3; ++c) {
        bgr[k][c] = static_cast<uint8_t>(std::lround(horizon[c] + t * (zenith[c] - horizon[c])));
      }
    }
  }
};
const SkyLut& sky_lut() {
  static const SkyLut lut;
  return lut;
}

// Clips a convex polygon (camera frame) to z >= near. Intersections are computed from the
// edge's endpoints in a canonical order, so that faces sharing an edge get the same point.
int clip_near(const Vector3d* in, int n, double near, Vector3d* out) {
  int m = 0;
  for (int k = 0; k < n; ++k) {
    const Vector3d& a = in[k];
    const Vector3d& b = in[(k + 1) % n];
    const bool ia = a.z() >= near, ib = b.z() >= near;
    if (ia) out[m++] = a;
    if (ia != ib) {
      const bool a_first = a.z() < b.z();
      const Vector3d& p = a_first ? a : b;
      const Vector3d& q = a_first ? b : a;
      const double s = (near - p.z()) / (q.z() - p.z());
      Vector3d x = p + s * (q - p);
      x.z() = near;
      out[m++] = x;
    }
  }
  return m;
}

inline int lod_exponent(float x) {
  uint32_t bits = 0;
  std::memcpy(&bits, &x, sizeof bits);
  return static_cast<int>((bits >> 23U) & 255U) - 127;
}

bool finite_pose(const Eigen::Isometry3d& T) { return T.matrix().allFinite(); }

// Fixed sun light per face: ambient plus a Lambert term, scaled so that the ground (normal
// up) keeps its texture colours. Faces of one box then differ in brightness as in daylight.
float sun_light(const Vector3d& normal) {
  const Vector3d sun = Vector3d(0.45, 0.3, 0.84).normalized();
  const double ambient = 0.6, direct = 0.4;
  return static_cast<float>((ambient + direct * std::max(0.0, normal.dot(sun))) /
                            (ambient + direct * sun.z()));
}

}  // namespace

PinholeCamera pinhole_from_hfov(int width_px, int height_px, double hfov_rad) {
  PinholeCamera c;
  c.width_px = width_px;
  c.height_px = height_px;
  c.fx_px = 0.5 * width_px / std::tan(0.5 * hfov_rad);
  c.fy_px = c.fx_px;
  c.cx_px = 0.5 * (width_px - 1);
  c.cy_px = 0.5 * (height_px - 1);
  return c;
}

RenderParams render_params(const config::WorldConfig& config) {
  RenderParams p;
  p.noise_stddev = config.render().noise_stddev();
  p.exposure_gain = config.render().exposure_gain();
  p.near_clip_m = config.render().near_clip_m();
  return p;
}

Eigen::Isometry3d camera_pose(const Vector3d& position_m, double yaw_rad, double pitch_down_rad,
                              double roll_rad) {
  Matrix3d base;  // columns: camera x, y, z axes in the world for yaw = pitch = roll = 0
  base.col(0) = Vector3d(0, -1, 0);
  base.col(1) = Vector3d(0, 0, -1);
  base.col(2) = Vector3d(1, 0, 0);
  const Matrix3d R = Eigen::AngleAxisd(yaw_rad, Vector3d::UnitZ()).toRotationMatrix() * base *
                     Eigen::AngleAxisd(-pitch_down_rad, Vector3d::UnitX()).toRotationMatrix() *
                     Eigen::AngleAxisd(roll_rad, Vector3d::UnitZ()).toRotationMatrix();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = R;
  T.translation() = position_m;
  return T;
}

Renderer::Renderer(const World& world, const RenderParams& params)
    : world_(world), params_(params), textures_(world.scene().seed) {
  if (!(params.noise_stddev >= 0.0 && params.noise_stddev <= 64.0)) {
    throw usage_error("render params: noise_stddev must be in [0, 64]");
  }
  if (!(params.exposure_gain >= 0.0 && params.exposure_gain <= 16.0)) {
    throw usage_error("render params: exposure_gain must be in [0, 16]");
  }
  if (!(params.near_clip_m > 0.0 && params.near_clip_m <= 10.0)) {
    throw usage_error("render params: near_clip_m must be in (0, 10]");
  }
  for (int k = 0; k < 256; ++k) {
    gain_lut_[k] = static_cast<uint8_t>(std::clamp(std::lround(k * params.exposure_gain), 0L, 255L));
  }
  const Scene& scene = world.scene();
  for (const auto& b : scene.boxes) add_box(b, box_quads_);
  for (const auto& g : scene.ground) {
    Quad q;
    if (!g.u_along_y) {
      q.corner[0] = {g.x0_m, g.y0_m, 0.0};
      q.corner[1] = {g.x1_m, g.y0_m, 0.0};
      q.corner[2] = {g.x1_m, g.y1_m, 0.0};
      q.corner[3] = {g.x0_m, g.y1_m, 0.0};
      q.unit_u = Vector3d::UnitX();
      q.unit_v = Vector3d::UnitY();
    } else {
      q.corner[0] = {g.x1_m, g.y0_m, 0.0};
      q.corner[1] = {g.x1_m, g.y1_m, 0.0};
      q.corner[2] = {g.x0_m, g.y1_m, 0.0};
      q.corner[3] = {g.x0_m, g.y0_m, 0.0};
      q.unit_u = Vector3d::UnitY();
      q.unit_v = -Vector3d::UnitX();
    }
    q.normal = Vector3d::UnitZ();
    const Vector3d origin(g.texture_origin_m.x(), g.texture_origin_m.y(), 0.0);
    q.u_offset_m = (q.corner[0] - origin).dot(q.unit_u);
    q.v_offset_m = (q.corner[0] - origin).dot(q.unit_v);
    q.material = g.material;
    q.tint = g.tint;
    ground_quads_.push_back(q);
  }
  box_items_.reserve(box_quads_.size() + 5 * scene.movers.size());
  ground_items_.reserve(ground_quads_.size());
  mover_quads_.reserve(5 * scene.movers.size());
  movers_.reserve(scene.movers.size());
}

void Renderer::add_box(const Box& b, std::vector<Quad>& out) const {
  const Vector3d& lo = b.min_m;
  const Vector3d& hi = b.max_m;
  if (!(lo.array() < hi.array()).all()) return;
  auto face = [&](const Vector3d& c0, const Vector3d& c1, const Vector3d& c2, const Vector3d& c3,
                  Material m, double u_off) {
    Quad q;
    q.corner[0] = c0;
    q.corner[1] = c1;
    q.corner[2] = c2;
    q.corner[3] = c3;
    q.unit_u = (c1 - c0).normalized();
    q.unit_v = (c3 - c0).normalized();
    q.normal = q.unit_u.cross(q.unit_v);
    q.u_offset_m = u_off;
    q.v_offset_m = 0.0;
    q.material = m;
    q.tint = b.tint * sun_light(q.normal);
    out.push_back(q);
  };
  const double dx = hi.x() - lo.x(), dy = hi.y() - lo.y();
  const double off = b.texture_offset_m;
  // Sides counter-clockwise seen from above, u running on around the corners; v = height
  // above the box bottom.
  face({lo.x(), lo.y(), lo.z()}, {hi.x(), lo.y(), lo.z()}, {hi.x(), lo.y(), hi.z()},
       {lo.x(), lo.y(), hi.z()}, b.material, off);                                    // -y
  face({hi.x(), lo.y(), lo.z()}, {hi.x(), hi.y(), lo.z()}, {hi.x(), hi.y(), hi.z()},
       {hi.x(), lo.y(), hi.z()}, b.material, off + dx);                               // +x
  face({hi.x(), hi.y(), lo.z()}, {lo.x(), hi.y(), lo.z()}, {lo.x(), hi.y(), hi.z()},
       {hi.x(), hi.y(), hi.z()}, b.material, off + dx + dy);                          // +y
  face({lo.x(), hi.y(), lo.z()}, {lo.x(), lo.y(), lo.z()}, {lo.x(), lo.y(), hi.z()},
       {lo.x(), hi.y(), hi.z()}, b.material, off + 2 * dx + dy);                      // -x
  face({lo.x(), lo.y(), hi.z()}, {hi.x(), lo.y(), hi.z()}, {hi.x(), hi.y(), hi.z()},
       {lo.x(), hi.y(), hi.z()}, b.top_material, off);                                // top
  if (b.draw_bottom) {
    face({lo.x(), hi.y(), lo.z()}, {hi.x(), hi.y(), lo.z()}, {hi.x(), lo.y(), lo.z()},
         {lo.x(), lo.y(), lo.z()}, b.material, off);                                  // bottom
  }
}

Status Renderer::render(const Eigen::Isometry3d& T_world_camera, const PinholeCamera& cam,
                        double t_s, cv::Mat& bgr, cv::Mat* depth_m) {
  if (cam.width_px < 1 || cam.height_px < 1 || cam.width_px > kMaxImageSide ||
      cam.height_px > kMaxImageSide) {
    return Status::kBadImageSize;
  }
  if (!(std::isfinite(cam.fx_px) && std::isfinite(cam.fy_px) && cam.fx_px > 0.0 &&
        cam.fy_px > 0.0 && std::isfinite(cam.cx_px) && std::isfinite(cam.cy_px))) {
    return Status::kBadIntrinsics;
  }
  if (!finite_pose(T_world_camera) || !std::isfinite(t_s)) return Status::kNonFinite;
  const Matrix3d R_wc = T_world_camera.linear();
  if (!(R_wc.transpose() * R_wc - Matrix3d::Identity()).isZero(1e-6) ||
      !(std::abs(R_wc.determinant() - 1.0) < 1e-6)) {
    return Status::kBadPose;
  }
  const Matrix3d R_cw = R_wc.transpose();
  const Vector3d t_wc = T_world_camera.translation();

  const int W = cam.width_px, H = cam.height_px;
  bgr.create(H, W, CV_8UC3);
  const size_t n_px = static_cast<size_t>(W) * static_cast<size_t>(H);
  if (inv_depth_.size() != n_px) inv_depth_.assign(n_px, 0.0F);
  std::fill(inv_depth_.begin(), inv_depth_.end(), 0.0F);

  // Boxes (static and movers at t) front to back, then the ground: the ground never hides a
  // box standing on it, so drawing it last shades only its visible pixels.
  mover_quads_.clear();
  (void)world_.movers_at(t_s, movers_);
  for (size_t k = 0; k < movers_.size(); ++k) {  // movers_at keeps the scene order
    Box b = movers_[k].box();
    const Mover& src = world_.scene().movers[k];
    b.material = src.material;
    b.top_material = src.material;
    b.tint = src.tint;
    add_box(b, mover_quads_);
  }
  box_items_.clear();
  ground_items_.clear();
  sort_and_draw(box_quads_, box_items_, R_cw, t_wc, cam, bgr, true);
  sort_and_draw(ground_quads_, ground_items_, R_cw, t_wc, cam, bgr, false);
  finish(R_wc, cam, t_s, bgr);

  if (depth_m != nullptr) {
    depth_m->create(H, W, CV_32FC1);
    for (int j = 0; j < H; ++j) {
      float* row = depth_m->ptr<float>(j);
      const float* w = inv_depth_.data() + static_cast<size_t>(j) * static_cast<size_t>(W);
      for (int i = 0; i < W; ++i) {
        row[i] = w[i] > 0.0F ? 1.0F / w[i] : std::numeric_limits<float>::infinity();
      }
    }
  }
  return Status::kOk;
}

void Renderer::sort_and_draw(const std::vector<Quad>& quads, std::vector<Item>& items,
                             const Matrix3d& R_cw, const Vector3d& t_wc, const PinholeCamera& cam,
                             cv::Mat& bgr, bool boxes) {
  // Frustum planes in the camera frame through the image border (half a pixel out).
  const double W = cam.width_px, H = cam.height_px;
  const double xl = (-0.5 - cam.cx_px) / cam.fx_px, xr = (W - 0.5 - cam.cx_px) / cam.fx_px;
  const double yt = (-0.5 - cam.cy_px) / cam.fy_px, yb = (H - 0.5 - cam.cy_px) / cam.fy_px;
  const double near = params_.near_clip_m;
  auto consider = [&](const Quad& q, uint32_t index) {
    if (!(q.normal.dot(q.corner[0] - t_wc) < 0.0)) return;  // back face or edge-on
    int out_l = 0, out_r = 0, out_t = 0, out_b = 0, out_n = 0;
    for (const auto& c : q.corner) {
      const Vector3d p = R_cw * (c - t_wc);
      out_n += p.z() < near;
      out_l += p.x() < xl * p.z();
      out_r += p.x() > xr * p.z();
      out_t += p.y() < yt * p.z();
      out_b += p.y() > yb * p.z();
    }
    if (out_n == 4 || out_l == 4 || out_r == 4 || out_t == 4 || out_b == 4) return;
    // Sort key: distance from the camera to the quad's bounding box.
    const Vector3d lo = q.corner[0].cwiseMin(q.corner[1]).cwiseMin(q.corner[2]).cwiseMin(q.corner[3]);
    const Vector3d hi = q.corner[0].cwiseMax(q.corner[1]).cwiseMax(q.corner[2]).cwiseMax(q.corner[3]);
    const Vector3d d = (lo - t_wc).cwiseMax(t_wc - hi).cwiseMax(Vector3d::Zero());
    items.push_back({static_cast<float>(d.squaredNorm()), index});
  };
  for (uint32_t k = 0; k < quads.size(); ++k) consider(quads[k], k);
  const auto n_static = static_cast<uint32_t>(quads.size());
  if (boxes) {
    for (uint32_t k = 0; k < mover_quads_.size(); ++k) consider(mover_quads_[k], n_static + k);
  }
  // Stable order for equal keys: the index breaks ties (deterministic).
  std::sort(items.begin(), items.end(), [](const Item& a, const Item& b) {
    return a.key < b.key || (a.key == b.key && a.index < b.index);
  });
  for (const Item& it : items) {
    const Quad& q = it.index < n_static ? quads[it.index] : mover_quads_[it.index - n_static];
    draw(q, R_cw, t_wc, cam, bgr);
  }
}

void Renderer::draw(const Quad& q, const Matrix3d& R_cw, const Vector3d& t_wc,
                    const PinholeCamera& cam, cv::Mat& bgr) {
  const double c = q.normal.dot(q.corner[0] - t_wc);  // signed plane distance, < 0: in front
  if (!(c < 0.0)) return;
  Vector3d cam_pts[4];
  for (int k = 0; k < 4; ++k) cam_pts[k] = R_cw * (q.corner[k] - t_wc);
  Vector3d poly[8];
  const int n = clip_near(cam_pts, 4, params_.near_clip_m, poly);
  if (n < 3) return;

  const double fx = cam.fx_px, fy = cam.fy_px, cx = cam.cx_px, cy = cam.cy_px;
  double px[8], py[8];
  double ymin = std::numeric_limits<double>::infinity(), ymax = -ymin;
  for (int k = 0; k < n; ++k) {
    px[k] = fx * poly[k].x() / poly[k].z() + cx;
    py[k] = fy * poly[k].y() / poly[k].z() + cy;
    ymin = std::min(ymin, py[k]);
    ymax = std::max(ymax, py[k]);
  }
  const int W = cam.width_px, H = cam.height_px;
  const int j0 = static_cast<int>(std::max(0.0, std::ceil(ymin)));
  const int j1 = static_cast<int>(std::min(static_cast<double>(H), std::ceil(ymax)));  // exclusive
  if (j0 >= j1) return;

  // Inverse depth w = 1/z and texture coordinates over z are affine in the pixel (x, y):
  // with d = ((x - cx)/fx, (y - cy)/fy, 1) the ray through the pixel, the plane
  // n_c . X = c gives w = n_c . d / c, and u = a . X + b gives u w = a . d + b w.
  const Vector3d nc = R_cw * q.normal;
  const double aw = nc.x() / (fx * c), bw = nc.y() / (fy * c);
  const double cw = (nc.z() - nc.x() * cx / fx - nc.y() * cy / fy) / c;
  const double D = kDetailTexelsPerM;
  auto coeffs = [&](const Vector3d& unit, double offset_m, double* A, double* B, double* C) {
    const Vector3d a = D * (R_cw * unit);
    const double off = offset_m - kTexturePeriodM * std::floor(offset_m / kTexturePeriodM);
    const double b = D * ((t_wc - q.corner[0]).dot(unit) + off);
    *A = a.x() / fx + b * aw;
    *B = a.y() / fy + b * bw;
    *C = a.z() - a.x() * cx / fx - a.y() * cy / fy + b * cw;
  };
  double au, bu, cu, av, bv, cv_;
  coeffs(q.unit_u, q.u_offset_m, &au, &bu, &cu);
  coeffs(q.unit_v, q.v_offset_m, &av, &bv, &cv_);
  // Mip level from the pixel footprint (geometric mean of its two axes on the plane), in
  // detail texels: fp^2 = D^2 z^3 / (f^2 dist), dist = camera-to-plane distance.
  const double f = std::max(fx, fy);
  const auto kq = static_cast<float>(std::min(1e30, 2.0 * D * D / (f * f * -c)));

  const MaterialTexture& mt = textures_.material(q.material);
  const int shift = mt.shift();
  const uint32_t* base = mt.texels.data();
  const uint8_t* det = textures_.detail().data();
  uint32_t det_off[kDetailLevels];
  for (int l = 0; l < kDetailLevels; ++l) det_off[l] = textures_.detail_level_offset(l);
  const auto tint = [&](int ch) {
    return static_cast<uint32_t>(std::clamp(std::lround(q.tint[ch] * 256.0F), 0L, 1024L));
  };
  const uint32_t tb = tint(0), tg = tint(1), tr = tint(2);

  const auto faw = static_cast<float>(aw), fau = static_cast<float>(au), fav = static_cast<float>(av);
#ifdef ARGUS_WORLD_SSE2
  const __m128 vfaw = _mm_set1_ps(faw);
  // Shading in float lanes (B, G, R, -): channel * d * tint / 65536 with the division folded
  // into the tint (a power of two: exact). channel * d < 2^24 is exact in float, and so is
  // the whole product while it is below 2^24, so truncation gives (channel * d * tint) >> 16
  // exactly; from 2^24 on (above 255 * 65536) both saturate to 255.
  const __m128 vtint = _mm_setr_ps(static_cast<float>(tb) * 0x1p-16F, static_cast<float>(tg) * 0x1p-16F,
                                   static_cast<float>(tr) * 0x1p-16F, 0.0F);
  const __m128 v255 = _mm_set1_ps(255.0F);
  const __m128i zero = _mm_setzero_si128();
#endif
  // Polygon edges oriented downwards (ya < yb, or left to right when horizontal), once per
  // quad instead of once per row; the crossing x per row is the same expression.
  struct Edge {
    double xa, ya, yb, dx, dy;
  };
  Edge edges[8];
  for (int k = 0; k < n; ++k) {
    double xa = px[k], ya = py[k], xb = px[(k + 1) % n], yb = py[(k + 1) % n];
    if (ya > yb || (ya == yb && xa > xb)) {
      std::swap(xa, xb);
      std::swap(ya, yb);
    }
    edges[k] = {xa, ya, yb, xb - xa, yb - ya};
  }
  // Rows are drawn in spans of up to kSpan pixels (below).
  constexpr int kSpan = 8;
  constexpr float kCoordLimit = 1e9F;  // keeps float-to-int conversions defined
  // 1 / (pixels - 1) of a span, 0 for one pixel: a table instead of a division per span
  // (constant evaluation rounds the quotient as the division at run time does).
  static constexpr std::array<float, kSpan> kInvSteps = [] {
    std::array<float, kSpan> a{};
    for (int k = 1; k < kSpan; ++k) a[static_cast<size_t>(k)] = 1.0F / static_cast<float>(k);
    return a;
  }();
  for (int j = j0; j < j1; ++j) {
    const double y = j;
    double xl = std::numeric_limits<double>::infinity(), xr = -xl;
    for (int k = 0; k < n; ++k) {
      const Edge& e = edges[k];
      if (e.ya <= y && y < e.yb) {
        const double x = e.xa + (y - e.ya) * e.dx / e.dy;
        xl = std::min(xl, x);
        xr = std::max(xr, x);
      }
    }
    if (!(xl < xr)) continue;
    const int i0 = static_cast<int>(std::max(0.0, std::ceil(xl)));
    const int i1 = static_cast<int>(std::min(static_cast<double>(W), std::ceil(xr)));
    if (i0 >= i1) continue;
    const auto rw = static_cast<float>(bw * y + cw);
    const auto ru = static_cast<float>(bu * y + cu);
    const auto rv = static_cast<float>(bv * y + cv_);
#ifdef ARGUS_WORLD_SSE2
    const __m128 vrw = _mm_set1_ps(rw);
#endif
    float* zrow = inv_depth_.data() + static_cast<size_t>(j) * static_cast<size_t>(W);
    uint8_t* crow = bgr.ptr<uint8_t>(j);
    // Spans of up to kSpan pixels: texture coordinates exact (perspective-divided) at both
    // ends and affine between, one mip level per span (from the farther end); the inverse
    // depth is exact at every pixel.
    for (int s0 = i0; s0 < i1; s0 += kSpan) {
      const int n_span = std::min(kSpan, i1 - s0);
      const int last = s0 + n_span - 1;
      // Early z rejection: the depth test of every pixel of the span first (the same
      // expression per pixel as before; a pixel is tested once per quad, so testing ahead
      // of the writes gives the same answers). Most spans of a street view are hidden behind
      // nearer facades (about 70% in city_forward): they skip the texture set-up below.
      float wpx[kSpan];
      uint32_t visible = 0;
      const float* zspan = zrow + s0;
      if (n_span == kSpan) {
#ifdef ARGUS_WORLD_SSE2
        // Two groups of four lanes: the same IEEE single operations as the scalar code
        // (int to float, multiply, add; no fused multiply-add), so the same values.
        const __m128i lane = _mm_add_epi32(_mm_set1_epi32(s0), _mm_setr_epi32(0, 1, 2, 3));
        const __m128 w0 = _mm_add_ps(_mm_mul_ps(vfaw, _mm_cvtepi32_ps(lane)), vrw);
        const __m128 w1 = _mm_add_ps(
            _mm_mul_ps(vfaw, _mm_cvtepi32_ps(_mm_add_epi32(lane, _mm_set1_epi32(4)))), vrw);
        _mm_storeu_ps(wpx, w0);
        _mm_storeu_ps(wpx + 4, w1);
        visible = static_cast<uint32_t>(_mm_movemask_ps(_mm_cmpgt_ps(w0, _mm_loadu_ps(zspan)))) |
                  static_cast<uint32_t>(_mm_movemask_ps(_mm_cmpgt_ps(w1, _mm_loadu_ps(zspan + 4))))
                      << 4U;
#else
        for (int k = 0; k < kSpan; ++k) {
          wpx[k] = faw * static_cast<float>(s0 + k) + rw;
          visible |= static_cast<uint32_t>(wpx[k] > zspan[k]) << k;
        }
#endif
      } else {
        for (int k = 0; k < n_span; ++k) {
          wpx[k] = faw * static_cast<float>(s0 + k) + rw;
          visible |= static_cast<uint32_t>(wpx[k] > zspan[k]) << k;
        }
      }
      if (visible == 0) continue;
      const auto fa = static_cast<float>(s0), fb = static_cast<float>(last);
      // wpx[] holds faw * x + rw of both ends already.
      const float wa = std::max(wpx[0], 1e-20F), wb = std::max(wpx[n_span - 1], 1e-20F);
      const float za = 1.0F / wa, zb = 1.0F / wb;
      const float ua = std::clamp((fau * fa + ru) * za, -kCoordLimit, kCoordLimit);
      const float va = std::clamp((fav * fa + rv) * za, -kCoordLimit, kCoordLimit);
      const float ub = std::clamp((fau * fb + ru) * zb, -kCoordLimit, kCoordLimit);
      const float vb = std::clamp((fav * fb + rv) * zb, -kCoordLimit, kCoordLimit);
      const float zmax = std::min(std::max(za, zb), 1e12F);
      const int ld = std::clamp(lod_exponent(zmax * zmax * zmax * kq) >> 1, 0, kDetailLog2);
      const int lb = std::clamp(ld - shift, 0, kBaseLog2);
      const int bs = shift + lb, bsize_log2 = kBaseLog2 - lb, bm = (1 << bsize_log2) - 1;
      const uint32_t* blevel = base + mt.level_offset[static_cast<size_t>(lb)];
      const int dsize_log2 = kDetailLog2 - ld, dm = (1 << dsize_log2) - 1;
      const uint8_t* dlevel = det + det_off[ld];
      const float inv_n = kInvSteps[static_cast<size_t>(last - s0)];
      const float du = (ub - ua) * inv_n, dv = (vb - va) * inv_n;
      // Texel indices of the whole span first: the texture coordinates are the same running
      // sums as in a pixel-by-pixel walk (u += du), then truncation and index arithmetic
      // four lanes at a time (the shifts and masks are uniform over the span).
      uint32_t bidx[kSpan], didx[kSpan];
#ifdef ARGUS_WORLD_SSE2
      {
        // The running sums in registers (storing them one by one and loading them four at
        // a time would stall on store forwarding). Lanes past the end of a short span are
        // computed but not drawn; the SSE conversion is defined for any value.
        float uk[kSpan], vk[kSpan];
        uk[0] = ua;
        vk[0] = va;
        for (int k = 1; k < kSpan; ++k) {
          uk[k] = uk[k - 1] + du;
          vk[k] = vk[k - 1] + dv;
        }
        const __m128i cbs = _mm_cvtsi32_si128(bs), cbl = _mm_cvtsi32_si128(bsize_log2);
        const __m128i cld = _mm_cvtsi32_si128(ld), cdl = _mm_cvtsi32_si128(dsize_log2);
        const __m128i vbm = _mm_set1_epi32(bm), vdm = _mm_set1_epi32(dm);
        for (int h = 0; h < kSpan; h += 4) {
          const __m128i iu = _mm_cvttps_epi32(_mm_setr_ps(uk[h], uk[h + 1], uk[h + 2], uk[h + 3]));
          const __m128i iv = _mm_cvttps_epi32(_mm_setr_ps(vk[h], vk[h + 1], vk[h + 2], vk[h + 3]));
          const __m128i b = _mm_or_si128(_mm_sll_epi32(_mm_and_si128(_mm_sra_epi32(iv, cbs), vbm), cbl),
                                         _mm_and_si128(_mm_sra_epi32(iu, cbs), vbm));
          const __m128i d = _mm_or_si128(_mm_sll_epi32(_mm_and_si128(_mm_sra_epi32(iv, cld), vdm), cdl),
                                         _mm_and_si128(_mm_sra_epi32(iu, cld), vdm));
          _mm_storeu_si128(reinterpret_cast<__m128i*>(bidx + h), b);
          _mm_storeu_si128(reinterpret_cast<__m128i*>(didx + h), d);
        }
      }
#else
      {
        float u = ua, v = va;
        for (int k = 0; k < n_span; ++k, u += du, v += dv) {
          const int iu = static_cast<int>(u), iv = static_cast<int>(v);
          bidx[k] = static_cast<uint32_t>((((iv >> bs) & bm) << bsize_log2) | ((iu >> bs) & bm));
          didx[k] = static_cast<uint32_t>((((iv >> ld) & dm) << dsize_log2) | ((iu >> ld) & dm));
        }
      }
#endif
      uint8_t* cspan = crow + 3 * s0;
      float* zw = zrow + s0;
      // wide: store 4 bytes, the 4th being the next pixel's blue, which the caller writes
      // next (one store instead of two).
      auto shade = [&](int k, bool wide) {
        const uint32_t t = blevel[bidx[k]];
        const uint32_t d = dlevel[didx[k]] + 128U;
        uint8_t* px3 = cspan + 3 * k;
#ifdef ARGUS_WORLD_SSE2
        const __m128i ch = _mm_unpacklo_epi16(
            _mm_unpacklo_epi8(_mm_cvtsi32_si128(static_cast<int>(t)), zero), zero);
        const __m128 x = _mm_min_ps(
            _mm_mul_ps(_mm_mul_ps(_mm_cvtepi32_ps(ch), _mm_set1_ps(static_cast<float>(d))), vtint), v255);
        const __m128i r = _mm_cvttps_epi32(x);
        const auto packed = static_cast<uint32_t>(_mm_cvtsi128_si32(_mm_packus_epi16(_mm_packs_epi32(r, r), r)));
        std::memcpy(px3, &packed, wide ? 4 : 3);  // little endian: B, G, R
#else
        (void)wide;
        px3[0] = static_cast<uint8_t>(std::min(255U, ((t & 255U) * d * tb) >> 16U));
        px3[1] = static_cast<uint8_t>(std::min(255U, (((t >> 8U) & 255U) * d * tg) >> 16U));
        px3[2] = static_cast<uint8_t>(std::min(255U, (((t >> 16U) & 255U) * d * tr) >> 16U));
#endif
        zw[k] = wpx[k];
      };
      if (visible == (1U << kSpan) - 1U) {  // the common case: no test per pixel
        for (int k = 0; k < kSpan - 1; ++k) shade(k, true);
        shade(kSpan - 1, false);
      } else {
        for (int k = 0; k < n_span; ++k) {
          if ((visible & (1U << k)) != 0U) shade(k, false);
        }
      }
    }
  }
}

void Renderer::finish(const Matrix3d& R_wc, const PinholeCamera& cam, double t_s, cv::Mat& bgr) {
  const int W = cam.width_px, H = cam.height_px;
  const SkyLut& sky = sky_lut();
  const bool gain = params_.exposure_gain != 1.0;
  const bool noise = params_.noise_stddev > 0.0;
  // Noise: per pixel two 64-bit hashes of (seed, time, pixel); each channel sums four
  // uniform bytes (mean 510, standard deviation 147.8) scaled to noise_stddev.
  uint64_t t_bits = 0;
  std::memcpy(&t_bits, &t_s, sizeof t_bits);
  const uint64_t frame_key = detail::hash_combine(world_.scene().seed, t_bits);
  const auto noise_q16 = static_cast<int32_t>(std::lround(params_.noise_stddev / 147.8 * 65536.0));
  const double ifx = 1.0 / cam.fx_px, ify = 1.0 / cam.fy_px;
  // The terms of the sky ray that depend on the column only, once per frame rather than per
  // sky pixel (the same float expressions, so the same values).
  const auto dzx = static_cast<float>(R_wc(2, 0) * ifx);
  sky_columns_.resize(static_cast<size_t>(W));
  for (int i = 0; i < W; ++i) {
    const float xn = static_cast<float>((i - cam.cx_px) * ifx);
    sky_columns_[static_cast<size_t>(i)] = {dzx * static_cast<float>(i), xn * xn};
  }
  for (int j = 0; j < H; ++j) {
    const float* zrow = inv_depth_.data() + static_cast<size_t>(j) * static_cast<size_t>(W);
    uint8_t* crow = bgr.ptr<uint8_t>(j);
    const double yn = (j - cam.cy_px) * ify;
    // World z of the ray (x_n, y_n, 1) is linear in x_n; its squared length is quadratic.
    const auto dz0 = static_cast<float>(R_wc(2, 1) * yn + R_wc(2, 2) - R_wc(2, 0) * cam.cx_px * ifx);
    const auto len0 = static_cast<float>(yn * yn + 1.0);
    // Sky, gain and noise in separate passes over the row (each pixel's result is the same
    // as with the three steps in one loop): the common frame without gain or noise then
    // costs only the search for undrawn pixels, four at a time.
    for (int i = 0; i < W; ++i) {
#ifdef ARGUS_WORLD_SSE2
      if ((i & 3) == 0 && i + 4 <= W &&
          _mm_movemask_ps(_mm_cmpeq_ps(_mm_loadu_ps(zrow + i), _mm_setzero_ps())) == 0) {
        i += 3;  // no sky among these four
        continue;
      }
#endif
      if (zrow[i] == 0.0F) {
        uint8_t* p = crow + 3 * i;
        const SkyColumn& col = sky_columns_[static_cast<size_t>(i)];
        const float s = (dz0 + col.dz) / std::sqrt(len0 + col.xn2);
        const int k = std::clamp(static_cast<int>((s + 1.0F) * (0.5F * kSkyLut)), 0, kSkyLut - 1);
        p[0] = sky.bgr[k][0];
        p[1] = sky.bgr[k][1];
        p[2] = sky.bgr[k][2];
      }
    }
    if (gain) {
      for (int c = 0; c < 3 * W; ++c) crow[c] = gain_lut_[crow[c]];
    }
    if (noise) {
      for (int i = 0; i < W; ++i) {
        uint8_t* p = crow + 3 * i;
        const uint64_t idx = static_cast<uint64_t>(j) * static_cast<uint64_t>(W) + static_cast<uint64_t>(i);
        const uint64_t h1 = detail::mix64(frame_key + 2U * idx);
        const uint64_t h2 = detail::mix64(frame_key + 2U * idx + 1U);
        auto sum4 = [](uint64_t h) {
          return static_cast<int32_t>((h & 255U) + ((h >> 8U) & 255U) + ((h >> 16U) & 255U) +
                                      ((h >> 24U) & 255U)) - 510;
        };
        const int32_t n0 = sum4(h1), n1 = sum4(h1 >> 32U), n2 = sum4(h2);
        p[0] = static_cast<uint8_t>(std::clamp(p[0] + ((n0 * noise_q16 + 32768) >> 16), 0, 255));
        p[1] = static_cast<uint8_t>(std::clamp(p[1] + ((n1 * noise_q16 + 32768) >> 16), 0, 255));
        p[2] = static_cast<uint8_t>(std::clamp(p[2] + ((n2 * noise_q16 + 32768) >> 16), 0, 255));
      }
    }
  }
}

}  // namespace argus::world
