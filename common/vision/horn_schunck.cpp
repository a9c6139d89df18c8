#include "common/vision/horn_schunck.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <utility>
#include <vector>

#include "common/core/error.hpp"
#include "common/vision/image.hpp"

#if defined(__SSE__)
#include <xmmintrin.h>
#endif
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#include <immintrin.h>
#endif

// The reference kernel sweep_row() is compiled three times on x86-64 (x86-64-v4 = AVX-512,
// v3 = AVX2+FMA, and baseline SSE2) and picked at load time, as it was when it was the fast
// path; its clones' roundings define the result, and the fast kernels (horn_schunck_sweep.inc)
// follow the clone the CPU picks.
// Not under ThreadSanitizer: the clones' ifunc resolver is instrumented too and runs during
// relocation, before the TSan runtime exists (every binary with it crashed at load); that
// build keeps the baseline clone, and pick_kernel() follows it.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(__SANITIZE_THREAD__)
#define ARGUS_HS_CLONES __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#else
#define ARGUS_HS_CLONES
#endif

namespace argus::vision {

namespace {

void check_params(const HornSchunckParams& p) {
  if (!(p.alpha > 0.0f) || !std::isfinite(p.alpha)) {
    throw usage_error("Horn-Schunck: alpha must be a finite value > 0, got " + std::to_string(p.alpha));
  }
  if (p.iterations < 0) throw usage_error("Horn-Schunck: iterations must be >= 0");
  if (!(p.tolerance >= 0.0f)) throw usage_error("Horn-Schunck: tolerance must be >= 0");
  if (p.check_every < 1) throw usage_error("Horn-Schunck: check_every must be >= 1");
  if (!(p.presmooth_sigma >= 0.0f)) throw usage_error("Horn-Schunck: presmooth_sigma must be >= 0");
}

cv::Mat presmooth(const cv::Mat& grey, float sigma) {
  if (sigma <= 0.0f) return grey;
  cv::Mat out;
  cv::GaussianBlur(grey, out, cv::Size(0, 0), sigma, sigma, cv::BORDER_REPLICATE);
  return out;
}

// presmooth() into `out` (reused when the size is the same); returns the frame to use.
const cv::Mat& presmooth(const cv::Mat& grey, float sigma, cv::Mat& out) {
  if (sigma <= 0.0f) return grey;
  cv::GaussianBlur(grey, out, cv::Size(0, 0), sigma, sigma, cv::BORDER_REPLICATE);
  return out;
}

// Eqs. (15)-(17) on two grey CV_32FC1 frames of the same size (row i+1 and column j+1
// clamped at the last row/column), into `d` (its planes reused when the size is the same).
void derivatives_f32(const cv::Mat& a, const cv::Mat& b, HsDerivatives& d) {
  const int h = a.rows, w = a.cols;
  d.ix.create(h, w, CV_32F);
  d.iy.create(h, w, CV_32F);
  d.it.create(h, w, CV_32F);
  for (int i = 0; i < h; ++i) {
    const int i1 = std::min(i + 1, h - 1);
    const float* a0 = a.ptr<float>(i);
    const float* a1 = a.ptr<float>(i1);
    const float* b0 = b.ptr<float>(i);
    const float* b1 = b.ptr<float>(i1);
    float* ix = d.ix.ptr<float>(i);
    float* iy = d.iy.ptr<float>(i);
    float* it = d.it.ptr<float>(i);
    for (int j = 0; j < w; ++j) {
      const int j1 = std::min(j + 1, w - 1);
      // seed 002 eq. (15): I_x, mean of the four x-differences of the cube (I_{i,j,k} is row i,
      // column j, frame k; the OCR's "i+1 . j+1" is "i+1, j+1").
      ix[j] = 0.25f * ((a0[j1] - a0[j]) + (a1[j1] - a1[j]) + (b0[j1] - b0[j]) + (b1[j1] - b1[j]));
      // seed 002 eq. (16): I_y, the four y-differences.
      iy[j] = 0.25f * ((a1[j] - a0[j]) + (a1[j1] - a0[j1]) + (b1[j] - b0[j]) + (b1[j1] - b0[j1]));
      // seed 002 eq. (17): I_t, the four differences between frame k+1 and frame k.
      it[j] = 0.25f * ((b0[j] - a0[j]) + (b1[j] - a1[j]) + (b0[j1] - a0[j1]) + (b1[j1] - a1[j1]));
    }
  }
}

HsDerivatives derivatives_f32(const cv::Mat& a, const cv::Mat& b) {
  HsDerivatives d;
  derivatives_f32(a, b, d);
  return d;
}

// Per-cell constants of eqs. (22)-(23), so that a sweep is
//   t = cx·ū + cy·v̄ + ct,  u' = ū - Ix·t,  v' = v̄ - Iy·t
// with cx = Ix/D, cy = Iy/D, ct = It/D and D = α² + Ix² + Iy², for row i of the derivatives.
// One function for both schedules below, so that both round D alike.
[[gnu::noinline]] void coefficient_row(const HsDerivatives& d, int i, float alpha, float* ix_o, float* iy_o,
                                       float* cx_o, float* cy_o, float* ct_o) {
  const float a2 = alpha * alpha;
  const float* ix = d.ix.ptr<float>(i);
  const float* iy = d.iy.ptr<float>(i);
  const float* it = d.it.ptr<float>(i);
  for (int j = 0; j < d.ix.cols; ++j) {
    const float den = a2 + ix[j] * ix[j] + iy[j] * iy[j];
    ix_o[j] = ix[j];
    iy_o[j] = iy[j];
    cx_o[j] = ix[j] / den;
    cy_o[j] = iy[j] / den;
    ct_o[j] = it[j] / den;
  }
}

// ---------------------------------------------------------------------------------------------
// The reference schedule: whole sweeps one after another, each row by sweep_row(). This is the
// previous implementation's kernel, unchanged (hs_iterate() must keep returning its result bit
// for bit); hs_iterate_reference() runs it.

// Five planes in one buffer.
struct Coefficients {
  int w = 0, h = 0;
  const float* ix = nullptr;
  const float* iy = nullptr;
  const float* cx = nullptr;
  const float* cy = nullptr;
  const float* ct = nullptr;
};

Coefficients make_coefficients(const HsDerivatives& d, float alpha, std::vector<float>& storage) {
  Coefficients c;
  c.w = d.ix.cols;
  c.h = d.ix.rows;
  const auto n = static_cast<std::size_t>(c.w) * static_cast<std::size_t>(c.h);
  if (storage.size() < 5 * n) storage.resize(5 * n);
  float* ix_o = storage.data();
  float* iy_o = ix_o + n;
  float* cx_o = iy_o + n;
  float* cy_o = cx_o + n;
  float* ct_o = cy_o + n;
  c.ix = ix_o;
  c.iy = iy_o;
  c.cx = cx_o;
  c.cy = cy_o;
  c.ct = ct_o;
  for (int i = 0; i < c.h; ++i) {
    const std::size_t o = static_cast<std::size_t>(i) * static_cast<std::size_t>(c.w);
    coefficient_row(d, i, alpha, ix_o + o, iy_o + o, cx_o + o, cy_o + o, ct_o + o);
  }
  return c;
}

struct RowIn {
  const float* uu;  // row above
  const float* um;  // this row
  const float* ud;  // row below
  const float* vu;
  const float* vm;
  const float* vd;
};

struct RowCoef {
  const float* ix;
  const float* iy;
  const float* cx;
  const float* cy;
  const float* ct;
};

// One cell of eqs. (22)-(23), with the column neighbours given by index (used at the two ends
// of a row where they are clamped).
inline void sweep_cell(const RowIn& in, const RowCoef& c, float* uo, float* vo, int j, int jl,
                       int jr, bool classic) {
  float ub, vb;
  if (classic) {
    ub = (in.um[jl] + in.um[jr] + in.uu[j] + in.ud[j]) * (1.0f / 6.0f) +
         (in.uu[jl] + in.uu[jr] + in.ud[jl] + in.ud[jr]) * (1.0f / 12.0f);
    vb = (in.vm[jl] + in.vm[jr] + in.vu[j] + in.vd[j]) * (1.0f / 6.0f) +
         (in.vu[jl] + in.vu[jr] + in.vd[jl] + in.vd[jr]) * (1.0f / 12.0f);
  } else {
    ub = (in.um[jl] + in.um[jr] + in.uu[j] + in.ud[j]) * 0.25f;
    vb = (in.vm[jl] + in.vm[jr] + in.vu[j] + in.vd[j]) * 0.25f;
  }
  const float t = c.cx[j] * ub + c.cy[j] * vb + c.ct[j];
  uo[j] = ub - c.ix[j] * t;
  vo[j] = vb - c.iy[j] * t;
}

// One row of one sweep: seed 002 eqs. (22)-(23). First the vertical neighbour sums
// (row above + row below) into `vs` (2w floats of scratch), which the edge and corner terms of
// the average share; then the update. Both loops have no branches and no aliasing, so that the
// compiler vectorises them. (Which products the compiler fuses into FMAs, and where, defines
// the roundings that horn_schunck_sweep.inc reproduces: keep this function as it is.)
ARGUS_HS_CLONES
void sweep_row(const RowIn& in, const RowCoef& c, float* __restrict uo, float* __restrict vo,
               float* __restrict vs, int w, bool classic) {
  if (w == 1) {
    sweep_cell(in, c, uo, vo, 0, 0, 0, classic);
    return;
  }
  sweep_cell(in, c, uo, vo, 0, 0, 1, classic);
  const float* __restrict uu = in.uu;
  const float* __restrict um = in.um;
  const float* __restrict ud = in.ud;
  const float* __restrict vu = in.vu;
  const float* __restrict vm = in.vm;
  const float* __restrict vd = in.vd;
  const float* __restrict ix = c.ix;
  const float* __restrict iy = c.iy;
  const float* __restrict cx = c.cx;
  const float* __restrict cy = c.cy;
  const float* __restrict ct = c.ct;
  float* __restrict su = vs;
  float* __restrict sv = vs + w;
  for (int j = 0; j < w; ++j) {
    su[j] = uu[j] + ud[j];
    sv[j] = vu[j] + vd[j];
  }
  if (classic) {
    // μ = (edge neighbours) / 6 + (corner neighbours) / 12 = (um[j±1] + s[j]) / 6 + s[j±1] / 12
    for (int j = 1; j < w - 1; ++j) {
      const float ub = (um[j - 1] + um[j + 1] + su[j]) * (1.0f / 6.0f) + (su[j - 1] + su[j + 1]) * (1.0f / 12.0f);
      const float vb = (vm[j - 1] + vm[j + 1] + sv[j]) * (1.0f / 6.0f) + (sv[j - 1] + sv[j + 1]) * (1.0f / 12.0f);
      const float t = cx[j] * ub + cy[j] * vb + ct[j];
      uo[j] = ub - ix[j] * t;
      vo[j] = vb - iy[j] * t;
    }
  } else {
    for (int j = 1; j < w - 1; ++j) {
      const float ub = (um[j - 1] + um[j + 1] + su[j]) * 0.25f;
      const float vb = (vm[j - 1] + vm[j + 1] + sv[j]) * 0.25f;
      const float t = cx[j] * ub + cy[j] * vb + ct[j];
      uo[j] = ub - ix[j] * t;
      vo[j] = vb - iy[j] * t;
    }
  }
  sweep_cell(in, c, uo, vo, w - 1, w - 2, w - 1, classic);
}

ARGUS_HS_CLONES
float max_change(const float* __restrict a, const float* __restrict b, const float* __restrict c,
                 const float* __restrict d, int w) {
  float m = 0.0f;
  for (int j = 0; j < w; ++j) {
    m = std::max(m, std::max(std::fabs(a[j] - b[j]), std::fabs(c[j] - d[j])));
  }
  return m;
}

// Flushes denormal floats to zero while it lives (x86 MXCSR FTZ and DAZ bits), restoring the
// caller's mode after. The flow far from any gradient decays towards zero over the sweeps and
// would otherwise pass through denormals, which cost ~100x per operation on x86. Changes results
// by less than 1e-37.
class FlushDenormals {
 public:
#if defined(__SSE__)
  FlushDenormals() : saved_(_mm_getcsr()) { _mm_setcsr(saved_ | 0x8040u); }
  ~FlushDenormals() { _mm_setcsr(saved_); }

 private:
  unsigned saved_;
#endif
};

void require_plane(const cv::Mat& m, const cv::Mat& like, const char* what) {
  if (m.type() != CV_32FC1 || m.size() != like.size() || !m.isContinuous()) {
    throw usage_error(std::string("hs_iterate: ") + what +
                      " must be a continuous CV_32FC1 plane of the size of the derivatives");
  }
}

void check_iterate_args(const HsDerivatives& d, const cv::Mat& u, const cv::Mat& v, const HornSchunckParams& params) {
  check_params(params);
  if (d.ix.empty() || d.ix.type() != CV_32FC1 || d.iy.size() != d.ix.size() ||
      d.it.size() != d.ix.size() || d.iy.type() != CV_32FC1 || d.it.type() != CV_32FC1) {
    throw usage_error("hs_iterate: the derivatives must be three CV_32FC1 planes of one size");
  }
  require_plane(u, d.ix, "u");
  require_plane(v, d.ix, "v");
}

// ---------------------------------------------------------------------------------------------
// The fast schedule. Temporal blocking: `levels` sweeps in one pass of a band of rows down the
// image (a wavefront: at each step every level computes a few rows, just above those the level
// below has just computed), so that the band's rows and coefficients are still in the cache for
// the next sweep instead of a whole image being streamed per sweep. A cell of sweep n still
// comes from the cells of sweep n - 1 only (Jacobi), so that the order changes nothing. Each row
// is computed by sweep() of horn_schunck_sweep.inc, one instruction set per CPU, with the
// operations of sweep_row(): the same values from the same inputs.

// One row of one sweep: rows i - 1, i, i + 1 of the previous sweep (clamped at the border),
// the coefficients of row i, the output row i. Every row starts on a 64-byte boundary, and the
// flow rows have kRowPad floats of padding before them and after their last vector (see
// padded_row()).
struct SweepRow {
  const float* uu;
  const float* um;
  const float* ud;
  const float* vu;
  const float* vm;
  const float* vd;
  const float* ix;
  const float* iy;
  const float* cx;
  const float* cy;
  const float* ct;
  float* uo;
  float* vo;
};

constexpr int kRowPad = 16;  // floats: one 64-byte line, the widest vector

// Floats from one flow row to the next: the row rounded up to whole vectors plus the padding,
// which serves as the padding after this row and before the next (buffers start with one more).
std::size_t padded_row(int w) {
  return (static_cast<std::size_t>(w) + 15) / 16 * 16 + static_cast<std::size_t>(kRowPad);
}

// The first 64-byte boundary in `storage`, grown (with zeros) to hold `n` floats from there.
// Padding keeps whatever finite values a previous frame's sweeps left in it.
float* aligned_floats(std::vector<float>& storage, std::size_t n) {
  if (storage.size() < n + 16) storage.resize(n + 16);
  const auto address = reinterpret_cast<std::uintptr_t>(storage.data());
  return storage.data() + ((64 - address % 64) % 64) / sizeof(float);
}

// The SIMD kernels reproduce sweep_row() as GCC 12 compiles it with -O3 -ffp-contract=fast, the
// flags CMakeLists.txt gives this file outside Debug builds. Without optimisation GCC fuses no
// products at all, and another compiler may vectorise (and fuse) differently: pick_kernel()
// checks the kernel against sweep_row() before it uses it.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define ARGUS_HS_X86_KERNELS 1

// The three instruction sets of sweep_row()'s clones, each with the loop widths GCC 12 gave
// that clone (read from its machine code; horn_schunck_test checks the result against
// hs_iterate_reference() bit for bit).
namespace avx512 {
#pragma GCC push_options
#pragma GCC target("arch=x86-64-v4")
struct V {
  using T = __m512;
  using Mask = __mmask16;
  static constexpr int kLanes = 16;
  // valignd costs one shuffle where an unaligned 64-byte load would read two cache lines.
  static constexpr bool kShift = true;
  static T load(const float* p) { return _mm512_load_ps(p); }
  static T loadu(const float* p) { return _mm512_loadu_ps(p); }
  static void store(float* p, T a) { _mm512_store_ps(p, a); }
  static T set1(float x) { return _mm512_set1_ps(x); }
  static T add(T a, T b) { return _mm512_add_ps(a, b); }
  static T mul(T a, T b) { return _mm512_mul_ps(a, b); }
  static T fma(T a, T b, T c) { return _mm512_fmadd_ps(a, b, c); }
  static T fnma(T a, T b, T c) { return _mm512_fnmadd_ps(a, b, c); }
  static T select(Mask m, T a, T b) { return _mm512_mask_blend_ps(m, a, b); }
  static Mask lane_range(int first, int end) {  // 0 <= first <= end <= 16
    return static_cast<Mask>(((1u << end) - 1u) & ~((1u << first) - 1u));
  }
  // (The masked form with all lanes set: the plain one trips GCC 12's -Wmaybe-uninitialized
  // on its undefined source operand.)
  static T shift_in_prev(T c, T p) {
    const __m512i ci = _mm512_castps_si512(c);
    return _mm512_castsi512_ps(_mm512_mask_alignr_epi32(ci, 0xFFFF, ci, _mm512_castps_si512(p), 15));
  }
  static T shift_in_next(T c, T n) {
    const __m512i ni = _mm512_castps_si512(n);
    return _mm512_castsi512_ps(_mm512_mask_alignr_epi32(ni, 0xFFFF, ni, _mm512_castps_si512(c), 1));
  }
};
constexpr bool kFused = true;
constexpr int kOldMain = 16, kOldTail = 8;
#include "common/vision/horn_schunck_sweep.inc"
#pragma GCC pop_options
}  // namespace avx512

namespace avx2 {
#pragma GCC push_options
#pragma GCC target("arch=x86-64-v3")
struct V {
  using T = __m256;
  using Mask = __m256;
  static constexpr int kLanes = 8;
  // A shift across the two halves takes two shuffles, an unaligned load one load.
  static constexpr bool kShift = false;
  static T load(const float* p) { return _mm256_load_ps(p); }
  static T loadu(const float* p) { return _mm256_loadu_ps(p); }
  static void store(float* p, T a) { _mm256_store_ps(p, a); }
  static T set1(float x) { return _mm256_set1_ps(x); }
  static T add(T a, T b) { return _mm256_add_ps(a, b); }
  static T mul(T a, T b) { return _mm256_mul_ps(a, b); }
  static T fma(T a, T b, T c) { return _mm256_fmadd_ps(a, b, c); }
  static T fnma(T a, T b, T c) { return _mm256_fnmadd_ps(a, b, c); }
  static T select(Mask m, T a, T b) { return _mm256_blendv_ps(a, b, m); }
  static Mask lane_range(int first, int end) {
    const __m256i lane = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
    const __m256i in = _mm256_and_si256(_mm256_cmpgt_epi32(lane, _mm256_set1_epi32(first - 1)),
                                        _mm256_cmpgt_epi32(_mm256_set1_epi32(end), lane));
    return _mm256_castsi256_ps(in);
  }
  static T shift_in_prev(T c, T) { return c; }  // not used (kShift false)
  static T shift_in_next(T c, T) { return c; }
};
constexpr bool kFused = true;
constexpr int kOldMain = 8, kOldTail = 4;
#include "common/vision/horn_schunck_sweep.inc"
#pragma GCC pop_options
}  // namespace avx2

// Baseline x86-64: no FMA, so no fused products and no pair cells.
namespace sse2 {
struct V {
  using T = __m128;
  using Mask = __m128;
  static constexpr int kLanes = 4;
  static constexpr bool kShift = false;
  static T load(const float* p) { return _mm_load_ps(p); }
  static T loadu(const float* p) { return _mm_loadu_ps(p); }
  static void store(float* p, T a) { _mm_store_ps(p, a); }
  static T set1(float x) { return _mm_set1_ps(x); }
  static T add(T a, T b) { return _mm_add_ps(a, b); }
  static T mul(T a, T b) { return _mm_mul_ps(a, b); }
  static T fma(T a, T b, T c) { return _mm_add_ps(_mm_mul_ps(a, b), c); }
  static T fnma(T a, T b, T c) { return _mm_sub_ps(c, _mm_mul_ps(a, b)); }
  static T select(Mask m, T a, T b) { return _mm_or_ps(_mm_and_ps(m, b), _mm_andnot_ps(m, a)); }
  static Mask lane_range(int first, int end) {
    const __m128i lane = _mm_setr_epi32(0, 1, 2, 3);
    const __m128i in = _mm_and_si128(_mm_cmpgt_epi32(lane, _mm_set1_epi32(first - 1)),
                                     _mm_cmpgt_epi32(_mm_set1_epi32(end), lane));
    return _mm_castsi128_ps(in);
  }
  static T shift_in_prev(T c, T) { return c; }  // not used (kShift false)
  static T shift_in_next(T c, T) { return c; }
};
constexpr bool kFused = false;
constexpr int kOldMain = 4, kOldTail = 2;
#include "common/vision/horn_schunck_sweep.inc"
}  // namespace sse2
#endif

using SweepFn = void (*)(const SweepRow&, int w, bool classic, float* scratch);

// The rows through sweep_row() itself: where no SIMD kernel gives its result (other CPUs or
// compilers, unoptimised builds).
void sweep_portable(const SweepRow& r, int w, bool classic, float* scratch) {
  const RowIn in{r.uu, r.um, r.ud, r.vu, r.vm, r.vd};
  const RowCoef c{r.ix, r.iy, r.cx, r.cy, r.ct};
  sweep_row(in, c, r.uo, r.vo, scratch, w, classic);
}

// True if `sweep` gives sweep_row()'s floats on rows of pseudo-random values, for every width
// up to 3 vectors of 16 and a few more (every remainder of the loop widths, rows shorter than a
// vector), both means. Which product the compiled sweep_row() fuses, and where, depends on the
// width alone, so that a kernel that models it wrongly differs on nearly every such row.
bool gives_reference_floats(SweepFn sweep) {
  constexpr int kMaxWidth = 50;
  const std::size_t rs = padded_row(kMaxWidth);
  std::vector<float> storage;
  float* base = aligned_floats(storage, 16 * rs + kRowPad) + kRowPad;
  auto row = [&](int k) { return base + static_cast<std::size_t>(k) * rs; };
  std::uint32_t state = 12345u;
  for (int k = 0; k < 11; ++k) {
    for (std::size_t j = 0; j < rs - kRowPad; ++j) {
      state = state * 1664525u + 1013904223u;  // LCG: values in [-1, 1)
      row(k)[j] = static_cast<float>(static_cast<std::int32_t>(state)) * (1.0f / 2147483648.0f);
    }
  }
  std::vector<float> scratch(2 * kMaxWidth);
  const FlushDenormals ftz;
  for (int w = 1; w <= kMaxWidth; ++w) {
    for (const bool classic : {true, false}) {
      const SweepRow fast{row(0), row(1), row(2), row(3), row(4), row(5), row(6), row(7), row(8), row(9), row(10),
                          row(11), row(12)};
      SweepRow ref = fast;
      ref.uo = row(13);
      ref.vo = row(14);
      sweep(fast, w, classic, scratch.data());
      sweep_portable(ref, w, classic, scratch.data());
      const auto n = static_cast<std::size_t>(w) * sizeof(float);
      if (std::memcmp(fast.uo, ref.uo, n) != 0 || std::memcmp(fast.vo, ref.vo, n) != 0) return false;
    }
  }
  return true;
}

struct Kernel {
  SweepFn sweep;
  const char* name;
};

// The kernel for this CPU, chosen as the loader chose sweep_row()'s clone, if it gives
// sweep_row()'s result; else the one without FMA (what unoptimised builds of sweep_row() do),
// if that gives it; else sweep_row() itself.
Kernel pick_kernel() {
#if defined(ARGUS_HS_X86_KERNELS)
  __builtin_cpu_init();
  const Kernel plain{[](const SweepRow& r, int w, bool classic, float*) { sse2::sweep(r, w, classic); }, "sse2"};
  Kernel simd = plain;
  if (__builtin_cpu_supports("x86-64-v4")) {
    simd = {[](const SweepRow& r, int w, bool classic, float*) { avx512::sweep(r, w, classic); }, "avx512"};
  } else if (__builtin_cpu_supports("x86-64-v3")) {
    simd = {[](const SweepRow& r, int w, bool classic, float*) { avx2::sweep(r, w, classic); }, "avx2"};
  }
  if (gives_reference_floats(simd.sweep)) return simd;
  if (gives_reference_floats(plain.sweep)) return plain;
#endif
  return {sweep_portable, "reference"};
}

const Kernel& kernel() {
  static const Kernel k = pick_kernel();
  return k;
}

// Sweeps in one pass of the band, and rows each level advances per step of the band. A level's
// block of kStepRows rows reads the block the level below has just written and, but for one
// row, the coefficient rows that level has just read, so that consecutive levels work in the
// L1 cache; the band (kStepRows + 2 rows of u and v per level) stays in L2.
constexpr int kMaxBlock = 16;
constexpr int kStepRows = 3;

// u and v on the cell grid in padded rows; row i of u at u + i * stride.
struct Planes {
  float* u = nullptr;
  float* v = nullptr;
  std::size_t stride = 0;
};

// The coefficients row by row: row i is [ix | iy | cx | cy | ct], each `stride` floats (the row
// rounded up to whole vectors), so that a row's five planes are one stream in memory.
struct RowCoefficients {
  int w = 0, h = 0;
  std::size_t stride = 0;
  const float* data = nullptr;
  [[nodiscard]] const float* row(int i) const { return data + static_cast<std::size_t>(i) * 5 * stride; }
};

RowCoefficients make_row_coefficients(const HsDerivatives& d, float alpha, std::vector<float>& storage) {
  RowCoefficients c;
  c.w = d.ix.cols;
  c.h = d.ix.rows;
  c.stride = (static_cast<std::size_t>(c.w) + 15) / 16 * 16;
  float* base = aligned_floats(storage, 5 * c.stride * static_cast<std::size_t>(c.h));
  c.data = base;
  const auto wz = static_cast<std::size_t>(c.w);
  for (int i = 0; i < c.h; ++i) {
    float* o = base + static_cast<std::size_t>(i) * 5 * c.stride;
    coefficient_row(d, i, alpha, o, o + c.stride, o + 2 * c.stride, o + 3 * c.stride, o + 4 * c.stride);
    // Zeros after the row, where the last vector computes cells that are never used: there the
    // sweep is a plain average and stays finite.
    for (std::size_t k = 0; k < 5; ++k) std::fill(o + k * c.stride + wz, o + (k + 1) * c.stride, 0.0f);
  }
  return c;
}

// `levels` sweeps from `src` to `dst`. Level 0 is src, level `levels` is dst, the levels in
// between live in rings of kStepRows + 2 rows in `ring_storage`. Returns the largest change of
// the last sweep if `measure`.
float blocked_sweeps(const RowCoefficients& c, const Planes& src, const Planes& dst, int levels, bool classic,
                     bool measure, std::vector<float>& ring_storage, SweepFn sweep) {
  const int w = c.w, h = c.h;
  constexpr int kRing = kStepRows + 2;  // the rows a level's block needs from the level below
  const std::size_t rs = padded_row(w);
  const std::size_t ring_level = 2 * kRing * rs;  // kRing rows of u, then kRing rows of v
  // Level 0 of the ring is unused by the levels: it holds the 2w floats of sweep_row scratch.
  float* ring = aligned_floats(ring_storage, kRowPad + ring_level * static_cast<std::size_t>(levels)) + kRowPad;
  float* scratch = ring;
  auto u_row = [&](int level, int row) -> float* {
    const auto r = static_cast<std::size_t>(std::clamp(row, 0, h - 1));
    if (level == 0) return src.u + r * src.stride;
    if (level == levels) return dst.u + r * dst.stride;
    return ring + ring_level * static_cast<std::size_t>(level) + (r % kRing) * rs;
  };
  auto v_row = [&](int level, int row) -> float* {
    const auto r = static_cast<std::size_t>(std::clamp(row, 0, h - 1));
    if (level == 0) return src.v + r * src.stride;
    if (level == levels) return dst.v + r * dst.stride;
    return ring + ring_level * static_cast<std::size_t>(level) + (kRing + r % kRing) * rs;
  };
  float change = 0.0f;
  // Step s: level l computes rows (s + 1)·kStepRows - l - kStepRows + 1 .. (s + 1)·kStepRows - l,
  // one row above the block of level l - 1, which it needs down to one row below its own.
  for (int s = 0; s * kStepRows - levels < h - 1; ++s) {  // until level `levels` has done row h - 1
    for (int l = 1; l <= levels; ++l) {
      const int bottom = (s + 1) * kStepRows - l;
      if (bottom < 0) break;  // the higher levels have not started yet
      const int top = std::max(bottom - kStepRows + 1, 0);
      for (int i = top; i <= std::min(bottom, h - 1); ++i) {
        const float* co = c.row(i);
        const SweepRow r{u_row(l - 1, i - 1), u_row(l - 1, i), u_row(l - 1, i + 1),
                         v_row(l - 1, i - 1), v_row(l - 1, i), v_row(l - 1, i + 1),
                         co, co + c.stride, co + 2 * c.stride, co + 3 * c.stride, co + 4 * c.stride,
                         u_row(l, i), v_row(l, i)};
        sweep(r, w, classic, scratch);
        if (measure && l == levels) change = std::max(change, max_change(r.uo, r.um, r.vo, r.vm, w));
      }
    }
  }
  return change;
}

// The scratch of the calls that take none (horn_schunck() frame after frame, the pyramid's
// levels and warps): kept per thread, so that they allocate nothing once the largest image has
// been seen. Fresh pages can cost as much as the sweeps: on the machine flow_bench was tuned on,
// a 320x240 call with this scratch made per call took 170-370 page faults and 2.5-4 ms more.
struct ThreadScratch {
  HsWorkspace iterate;
  cv::Mat grey_a, grey_b, smooth_a, smooth_b, u, v;
  HsDerivatives d;
};

// to_gray_f32() into `out` (reused when the size is the same) for 8-bit grey frames, what a
// frame-by-frame caller passes; any other frame goes through to_gray_f32() itself.
const cv::Mat& grey_frame(const cv::Mat& image, const char* what, cv::Mat& out) {
  if (image.empty() || image.dims != 2 || image.type() != CV_8UC1) {
    out = to_gray_f32(image, what);
  } else {
    image.convertTo(out, CV_32F);
  }
  return out;
}

ThreadScratch& thread_scratch() {
  thread_local ThreadScratch s;
  return s;
}

HsWorkspace& thread_workspace() { return thread_scratch().iterate; }

}  // namespace

HsDerivatives hs_derivatives(const cv::Mat& frame_a, const cv::Mat& frame_b) {
  const cv::Mat a = to_gray_f32(frame_a, "frame A");
  const cv::Mat b = to_gray_f32(frame_b, "frame B");
  require_same_size(a, b, "frame A", "frame B");
  return derivatives_f32(a, b);
}

HsReport hs_iterate_reference(const HsDerivatives& d, cv::Mat& u, cv::Mat& v, const HornSchunckParams& params) {
  check_iterate_args(d, u, v, params);
  HsReport report;
  if (params.iterations == 0) return report;
  const FlushDenormals ftz;
  std::vector<float> storage;
  const Coefficients c = make_coefficients(d, params.alpha, storage);
  const bool classic = params.average == LaplacianAverage::kHornSchunck;
  const int w = c.w, h = c.h;
  const auto wz = static_cast<std::size_t>(w);
  cv::Mat un(u.size(), CV_32F), vn(v.size(), CV_32F);
  std::vector<float> scratch(2 * wz);
  for (int n = 1; n <= params.iterations; ++n) {
    const bool at_check = params.tolerance > 0.0f && n % params.check_every == 0;
    float change = 0.0f;
    for (int i = 0; i < h; ++i) {
      const int up = std::max(i - 1, 0), down = std::min(i + 1, h - 1);
      const RowIn in{u.ptr<float>(up), u.ptr<float>(i), u.ptr<float>(down),
                     v.ptr<float>(up), v.ptr<float>(i), v.ptr<float>(down)};
      const std::size_t o = static_cast<std::size_t>(i) * wz;
      const RowCoef co{c.ix + o, c.iy + o, c.cx + o, c.cy + o, c.ct + o};
      sweep_row(in, co, un.ptr<float>(i), vn.ptr<float>(i), scratch.data(), w, classic);
      if (at_check) change = std::max(change, max_change(un.ptr<float>(i), in.um, vn.ptr<float>(i), in.vm, w));
    }
    un.copyTo(u);
    vn.copyTo(v);
    report.iterations = n;
    if (at_check) {
      report.last_change_px = change;
      if (change < params.tolerance) {
        report.converged = true;
        break;
      }
    }
  }
  return report;
}

HsReport hs_iterate(const HsDerivatives& d, cv::Mat& u, cv::Mat& v, const HornSchunckParams& params) {
  return hs_iterate(d, u, v, params, thread_workspace());
}

const char* hs_sweep_kernel() { return kernel().name; }

HsReport hs_iterate(const HsDerivatives& d, cv::Mat& u, cv::Mat& v, const HornSchunckParams& params,
                    HsWorkspace& ws) {
  check_iterate_args(d, u, v, params);
  HsReport report;
  if (params.iterations == 0) return report;
  const SweepFn sweep = kernel().sweep;
  const FlushDenormals ftz;
  const RowCoefficients c = make_row_coefficients(d, params.alpha, ws.coefficients);
  const bool classic = params.average == LaplacianAverage::kHornSchunck;
  const int w = c.w, h = c.h;
  const auto wz = static_cast<std::size_t>(w);
  // Two pairs of padded planes to ping-pong between; (u, v) is copied in and out.
  const std::size_t stride = padded_row(w);
  const std::size_t plane = stride * static_cast<std::size_t>(h);
  float* base = aligned_floats(ws.flow, kRowPad + 4 * plane) + kRowPad;
  Planes src{base, base + plane, stride};
  Planes dst{base + 2 * plane, base + 3 * plane, stride};
  for (int i = 0; i < h; ++i) {
    std::copy_n(u.ptr<float>(i), wz, src.u + static_cast<std::size_t>(i) * stride);
    std::copy_n(v.ptr<float>(i), wz, src.v + static_cast<std::size_t>(i) * stride);
  }
  const bool check = params.tolerance > 0.0f;
  int done = 0;
  while (done < params.iterations) {
    const int to_check = params.check_every - done % params.check_every;
    const int levels = std::min({kMaxBlock, params.iterations - done, to_check});
    const bool at_check = check && levels == to_check;
    const float change = blocked_sweeps(c, src, dst, levels, classic, at_check, ws.band, sweep);
    std::swap(src, dst);
    done += levels;
    if (at_check) {
      report.last_change_px = change;
      if (change < params.tolerance) {
        report.converged = true;
        break;
      }
    }
  }
  report.iterations = done;
  for (int i = 0; i < h; ++i) {
    std::copy_n(src.u + static_cast<std::size_t>(i) * stride, wz, u.ptr<float>(i));
    std::copy_n(src.v + static_cast<std::size_t>(i) * stride, wz, v.ptr<float>(i));
  }
  return report;
}

cv::Mat cells_to_pixels(const cv::Mat& u, const cv::Mat& v) {
  if (u.empty() || u.type() != CV_32FC1 || v.type() != CV_32FC1 || u.size() != v.size()) {
    throw usage_error("cells_to_pixels: u and v must be CV_32FC1 planes of one size");
  }
  const int h = u.rows, w = u.cols;
  cv::Mat flow(h, w, CV_32FC2);
  for (int i = 0; i < h; ++i) {
    const int i0 = std::max(i - 1, 0);
    const float* u0 = u.ptr<float>(i0);
    const float* u1 = u.ptr<float>(i);
    const float* v0 = v.ptr<float>(i0);
    const float* v1 = v.ptr<float>(i);
    auto* out = flow.ptr<cv::Vec2f>(i);
    for (int j = 0; j < w; ++j) {
      const int j0 = std::max(j - 1, 0);
      out[j][0] = 0.25f * (u0[j0] + u0[j] + u1[j0] + u1[j]);
      out[j][1] = 0.25f * (v0[j0] + v0[j] + v1[j0] + v1[j]);
    }
  }
  return flow;
}

cv::Mat horn_schunck(const cv::Mat& frame_a, const cv::Mat& frame_b, const HornSchunckParams& params,
                     HsReport* report) {
  check_params(params);
  ThreadScratch& s = thread_scratch();
  const cv::Mat& a = grey_frame(frame_a, "frame A", s.grey_a);
  const cv::Mat& b = grey_frame(frame_b, "frame B", s.grey_b);
  require_same_size(a, b, "frame A", "frame B");
  derivatives_f32(presmooth(a, params.presmooth_sigma, s.smooth_a), presmooth(b, params.presmooth_sigma, s.smooth_b),
                  s.d);
  s.u.create(a.size(), CV_32F);
  s.v.create(a.size(), CV_32F);
  s.u.setTo(0);
  s.v.setTo(0);
  const HsReport r = hs_iterate(s.d, s.u, s.v, params, s.iterate);
  if (report != nullptr) *report = r;
  return cells_to_pixels(s.u, s.v);
}

namespace {

// Pixel-centred flow to the cell grid: each cell gets the mean of its four corner pixels.
void pixels_to_cells(const cv::Mat& flow, cv::Mat& u, cv::Mat& v) {
  const int h = flow.rows, w = flow.cols;
  u.create(h, w, CV_32F);
  v.create(h, w, CV_32F);
  for (int i = 0; i < h; ++i) {
    const auto* f0 = flow.ptr<cv::Vec2f>(i);
    const auto* f1 = flow.ptr<cv::Vec2f>(std::min(i + 1, h - 1));
    float* uo = u.ptr<float>(i);
    float* vo = v.ptr<float>(i);
    for (int j = 0; j < w; ++j) {
      const int j1 = std::min(j + 1, w - 1);
      uo[j] = 0.25f * (f0[j][0] + f0[j1][0] + f1[j][0] + f1[j1][0]);
      vo[j] = 0.25f * (f0[j][1] + f0[j1][1] + f1[j][1] + f1[j1][1]);
    }
  }
}

// One warp of one level: derivatives between A and B warped by the current flow, rewritten for
// the total flow (It' = It - Ix·u0 - Iy·v0), then eqs. (22)-(23) from (u, v).
void warp_and_iterate(const cv::Mat& a, const cv::Mat& b, cv::Mat& u, cv::Mat& v,
                      const HornSchunckParams& p, HsWorkspace& ws) {
  const int h = a.rows, w = a.cols;
  const cv::Mat flow = cells_to_pixels(u, v);
  cv::Mat map(h, w, CV_32FC2);
  cv::Mat inside(h, w, CV_8U);
  for (int i = 0; i < h; ++i) {
    const auto* f = flow.ptr<cv::Vec2f>(i);
    auto* m = map.ptr<cv::Vec2f>(i);
    auto* in = inside.ptr<uint8_t>(i);
    for (int j = 0; j < w; ++j) {
      const float x = static_cast<float>(j) + f[j][0];
      const float y = static_cast<float>(i) + f[j][1];
      m[j] = cv::Vec2f(x, y);
      in[j] = (x >= 0.0f && y >= 0.0f && x <= static_cast<float>(w - 1) &&
               y <= static_cast<float>(h - 1))
                  ? 1
                  : 0;
    }
  }
  cv::Mat bw;
  cv::remap(b, bw, map, cv::noArray(), cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  HsDerivatives d = derivatives_f32(a, bw);
  for (int i = 0; i < h; ++i) {
    const int i1 = std::min(i + 1, h - 1);
    const uint8_t* in0 = inside.ptr<uint8_t>(i);
    const uint8_t* in1 = inside.ptr<uint8_t>(i1);
    const float* uu = u.ptr<float>(i);
    const float* vv = v.ptr<float>(i);
    float* ix = d.ix.ptr<float>(i);
    float* iy = d.iy.ptr<float>(i);
    float* it = d.it.ptr<float>(i);
    for (int j = 0; j < w; ++j) {
      const int j1 = std::min(j + 1, w - 1);
      if ((in0[j] & in0[j1] & in1[j] & in1[j1]) == 0) {
        ix[j] = iy[j] = it[j] = 0.0f;  // the cube left frame B: no brightness constraint here
      } else {
        it[j] -= ix[j] * uu[j] + iy[j] * vv[j];
      }
    }
  }
  (void)hs_iterate(d, u, v, p, ws);
}

}  // namespace

cv::Mat horn_schunck_pyramid(const cv::Mat& frame_a, const cv::Mat& frame_b, const HsPyramidParams& params) {
  check_params(params.level);
  if (params.max_levels < 1) throw usage_error("Horn-Schunck pyramid: max_levels must be >= 1");
  if (params.min_size_px < 4) throw usage_error("Horn-Schunck pyramid: min_size_px must be >= 4");
  if (params.warps < 1) throw usage_error("Horn-Schunck pyramid: warps must be >= 1");
  const cv::Mat a = to_gray_f32(frame_a, "frame A");
  const cv::Mat b = to_gray_f32(frame_b, "frame B");
  require_same_size(a, b, "frame A", "frame B");
  std::vector<cv::Mat> pa{presmooth(a, params.level.presmooth_sigma)};
  std::vector<cv::Mat> pb{presmooth(b, params.level.presmooth_sigma)};
  while (static_cast<int>(pa.size()) < params.max_levels) {
    const cv::Size next((pa.back().cols + 1) / 2, (pa.back().rows + 1) / 2);
    if (next.width < params.min_size_px || next.height < params.min_size_px) break;
    cv::Mat da, db;
    cv::pyrDown(pa.back(), da, next, cv::BORDER_REPLICATE);
    cv::pyrDown(pb.back(), db, next, cv::BORDER_REPLICATE);
    pa.push_back(da);
    pb.push_back(db);
  }
  cv::Mat flow;
  cv::Mat u, v;
  HsWorkspace& ws = thread_workspace();  // reused by every level and warp
  for (int level = static_cast<int>(pa.size()) - 1; level >= 0; --level) {
    const auto l = static_cast<std::size_t>(level);
    if (flow.empty()) {
      u = cv::Mat::zeros(pa[l].size(), CV_32F);
      v = cv::Mat::zeros(pa[l].size(), CV_32F);
    } else {
      cv::Mat up;
      cv::pyrUp(flow, up, pa[l].size());
      up *= 2.0;
      pixels_to_cells(up, u, v);
    }
    for (int k = 0; k < params.warps; ++k) warp_and_iterate(pa[l], pb[l], u, v, params.level, ws);
    flow = cells_to_pixels(u, v);
  }
  return flow;
}

}  // namespace argus::vision
