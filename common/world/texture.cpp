#include "common/world/texture.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>

#include "common/world/hash.hpp"

namespace argus::world {
namespace {

using detail::hash_combine;
using detail::unit_double;

// Tileable value noise over an n x n tile: `cells` lattice cells per tile side (cells
// divides n), smoothstep interpolation, values in [-1, 1].
class ValueNoise {
 public:
  ValueNoise(int n, int cells, uint64_t seed) : n_(n), cells_(cells) {
    lattice_.resize(static_cast<size_t>(cells) * static_cast<size_t>(cells));
    for (int y = 0; y < cells; ++y) {
      for (int x = 0; x < cells; ++x) {
        const uint64_t h = hash_combine(seed, static_cast<uint64_t>(y) * 65536U +
                                                  static_cast<uint64_t>(x));
        lattice_[static_cast<size_t>(y * cells + x)] = static_cast<float>(2.0 * unit_double(h) - 1.0);
      }
    }
    // The lattice cells and smoothstep weight of a texel depend on one coordinate only, and
    // the same way for both axes: one table for texel coordinates 0..n-1 replaces the floor,
    // four modulos and smoothstep per axis and lookup (the same float operations as
    // axis(), done once: the same values).
    axis_.resize(static_cast<size_t>(n));
    for (int k = 0; k < n; ++k) axis_[static_cast<size_t>(k)] = axis(k);
  }
  [[nodiscard]] float operator()(int i, int j) const {
    if (i >= 0 && i < n_ && j >= 0 && j < n_) {
      return blend(axis_[static_cast<size_t>(i)], axis_[static_cast<size_t>(j)]);
    }
    return blend(axis(i), axis(j));
  }

 private:
  struct Axis {
    int c0, c1;  ///< lattice index of the cell below and above, wrapped into [0, cells)
    float t;     ///< smoothstep weight of c1
  };
  [[nodiscard]] Axis axis(int i) const {
    const float scale = static_cast<float>(cells_) / static_cast<float>(n_);
    const float x = (static_cast<float>(i) + 0.5F) * scale - 0.5F;
    const float fx0 = std::floor(x);
    const int x0 = static_cast<int>(fx0);
    float tx = x - fx0;
    tx = tx * tx * (3.0F - 2.0F * tx);
    auto wrap = [this](int xx) { return ((xx % cells_) + cells_) % cells_; };
    return {wrap(x0), wrap(x0 + 1), tx};
  }
  [[nodiscard]] float blend(const Axis& ax, const Axis& ay) const {
    auto at = [&](int xx, int yy) { return lattice_[static_cast<size_t>(yy * cells_ + xx)]; };
    const float tx = ax.t, ty = ay.t;
    const float a = at(ax.c0, ay.c0) + tx * (at(ax.c1, ay.c0) - at(ax.c0, ay.c0));
    const float b = at(ax.c0, ay.c1) + tx * (at(ax.c1, ay.c1) - at(ax.c0, ay.c1));
    return a + ty * (b - a);
  }

  int n_, cells_;
  std::vector<float> lattice_;
  std::vector<Axis> axis_;
};

// Fractal sum of octaves from `cells0` lattice cells up, amplitude halving; about [-1, 1].
class Fbm {
 public:
  Fbm(int n, int cells0, int octaves, uint64_t seed) {
    int cells = cells0;
    for (int o = 0; o < octaves && cells <= n; ++o, cells *= 2) {
      octaves_.emplace_back(n, cells, hash_combine(seed, static_cast<uint64_t>(o)));
    }
  }
  [[nodiscard]] float operator()(int i, int j) const {
    float sum = 0.0F, amp = 1.0F, norm = 0.0F;
    for (const auto& o : octaves_) {
      sum += amp * o(i, j);
      norm += amp;
      amp *= 0.5F;
    }
    return norm > 0.0F ? sum / norm * 1.6F : 0.0F;
  }

 private:
  std::vector<ValueNoise> octaves_;
};

// Per-texel white noise in [-1, 1].
float grain(uint64_t seed, int i, int j) {
  return static_cast<float>(
      2.0 * unit_double(hash_combine(seed, static_cast<uint64_t>(j) * 65536U + static_cast<uint64_t>(i))) -
      1.0);
}
// One value in [0, 1) per cell (brick, slab, pane) of integer coordinates (ci, cj).
float cell_hash(uint64_t seed, int ci, int cj) {
  return static_cast<float>(unit_double(
      hash_combine(seed ^ 0xA5A5A5A5ULL, static_cast<uint64_t>(cj + 4096) * 65536U +
                                             static_cast<uint64_t>(ci + 4096))));
}

struct Rgb {
  float r, g, b;
};
// std::clamp(std::lround(v), 0L, 255L) without the library call (an out-of-line lroundf per
// channel and texel): v + 0.5 is exact in double for any float below 2^52 (beyond, only the
// clamp matters), and its floor is lround(v) for v >= 0 (halves away from zero); everything
// below 0.5 rounds to 0 or less and clamps to 0.
uint32_t to_byte(float v) {
  const double d = static_cast<double>(v) + 0.5;
  if (!(d >= 1.0)) return 0;
  if (d >= 256.0) return 255;
  return static_cast<uint32_t>(d);
}
uint32_t pack(Rgb c) { return pack_bgr(to_byte(c.b), to_byte(c.g), to_byte(c.r)); }
Rgb grey(float v) { return {v, v, v}; }

constexpr int kN = kBaseSize;

// Dark reflective glass of a window, varying with height in the pane and a cloudy reflection.
Rgb glass(float reflection, float height01, float g) {
  const float base = 55.0F + 30.0F * reflection + 25.0F * height01 + 6.0F * g;
  return {base * 0.85F, base * 0.95F, base * 1.15F};
}

using TexelFn = std::function<Rgb(int, int)>;

TexelFn material_fn(Material m, uint64_t seed, int* tpm_log2) {
  const uint64_t s = hash_combine(seed, static_cast<uint64_t>(m) + 1000U);
  auto fbm_lo = std::make_shared<Fbm>(kN, 4, 6, hash_combine(s, 1));
  auto fbm_hi = std::make_shared<Fbm>(kN, 32, 3, hash_combine(s, 2));
  auto asphalt = [s, fbm_lo, fbm_hi](int i, int j) {
    const float v = 88.0F + 18.0F * (*fbm_lo)(i, j) + 12.0F * (*fbm_hi)(i, j) + 14.0F * grain(s, i, j);
    return Rgb{v + 2.0F, v, v - 3.0F};
  };
  switch (m) {
    case Material::kAsphalt:
      *tpm_log2 = 4;
      return asphalt;
    case Material::kRoad:
      *tpm_log2 = 4;  // dashes 2 m on, 2 m off along u; 0.19 m wide centred on v = 0
      return [s, asphalt, fbm_hi](int i, int j) {
        const bool line = (j <= 1 || j >= kN - 1) && (i % 64) < 32;
        if (line && (*fbm_hi)(i, j) > -0.6F) return grey(200.0F + 20.0F * grain(s, i, j));
        return asphalt(i, j);
      };
    case Material::kSidewalk:
      *tpm_log2 = 4;  // 1 m slabs
      return [s, fbm_lo](int i, int j) {
        if (i % 16 == 0 || j % 16 == 0) return grey(95.0F + 10.0F * grain(s, i, j));
        const float v = 150.0F + 30.0F * cell_hash(s, i / 16, j / 16) + 14.0F * (*fbm_lo)(i, j) +
                        10.0F * grain(s, i, j);
        return Rgb{v + 4.0F, v, v - 6.0F};
      };
    case Material::kParking:
      *tpm_log2 = 4;  // stall lines every 16/6 m across u, stalls 5 m long at v 1-6, 10-15 m
      return [s, asphalt](int i, int j) {
        const bool in_row = (j >= 16 && j < 96) || (j >= 160 && j < 240);
        if (in_row && (i * 6) % kN < 12) return grey(205.0F + 20.0F * grain(s, i, j));
        return asphalt(i, j);
      };
    case Material::kGrass:
      *tpm_log2 = 3;
      return [s, fbm_lo, fbm_hi](int i, int j) {
        const float n = (*fbm_lo)(i, j), h = (*fbm_hi)(i, j), g = grain(s, i, j);
        if (n > 0.55F) return Rgb{105.0F + 20.0F * g, 90.0F + 15.0F * h, 60.0F};  // dirt
        return Rgb{55.0F + 15.0F * h, 105.0F + 30.0F * n + 25.0F * g, 40.0F + 10.0F * h};
      };
    case Material::kFacadeBrick:
      *tpm_log2 = 5;  // 4 m floors (128 texels), a 1.2 m x 2 m window every 2 m
      return [s, fbm_lo](int i, int j) {
        const int fi = i % 64, fj = j % 128;
        const float g = grain(s, i, j);
        if (fi >= 13 && fi < 51 && fj >= 32 && fj < 96) {
          if (fi < 15 || fi >= 49 || fj < 34 || fj >= 94 || fi == 31 || fi == 32) {
            return grey(205.0F + 15.0F * g);  // frame and mullion
          }
          return glass((*fbm_lo)(i, j), static_cast<float>(fj - 32) / 64.0F, g);
        }
        if (fj >= 28 && fj < 32 && fi >= 10 && fi < 54) return grey(175.0F + 15.0F * g);  // sill
        const int row = j / 3;
        const int off = (row % 2) * 4;
        if (j % 3 == 0 || (i + off) % 8 == 0) return grey(165.0F + 12.0F * g);  // mortar
        const float t = cell_hash(s, (i + off) / 8, row);
        return Rgb{140.0F + 40.0F * t + 12.0F * g, 62.0F + 18.0F * t + 8.0F * g,
                   48.0F + 12.0F * t + 6.0F * g};
      };
    case Material::kFacadePanel:
      *tpm_log2 = 4;  // 2 m x 4 m panels, one window each
      return [s, fbm_lo, fbm_hi](int i, int j) {
        const int pi = i % 32, pj = j % 64;
        const float g = grain(s, i, j);
        if (pi == 0 || pj == 0) return grey(90.0F + 10.0F * g);
        if (pi >= 6 && pi < 26 && pj >= 14 && pj < 50) {
          if (pi == 6 || pi == 25 || pj == 14 || pj == 49) return grey(60.0F);
          return glass((*fbm_lo)(i, j), static_cast<float>(pj - 14) / 36.0F, g);
        }
        // Stains run down the facade: noise stretched along v.
        const float streak = (*fbm_hi)(i, j / 8);
        const float v = 175.0F + 25.0F * cell_hash(s, i / 32, j / 64) + 14.0F * streak + 9.0F * g;
        return Rgb{v + 8.0F, v + 2.0F, v - 8.0F};
      };
    case Material::kFacadeGlass:
      *tpm_log2 = 4;  // 2 m x 2 m panes, a spandrel band every 4 m
      return [s, fbm_lo](int i, int j) {
        const int pi = i % 32, pj = j % 64;
        const float g = grain(s, i, j);
        if (pi < 2 || pj < 2 || pj == 32 || pj == 33) return grey(45.0F + 8.0F * g);  // mullions
        if (pj < 12) {
          const float v = 110.0F + 20.0F * cell_hash(s, i / 32, j / 64) + 8.0F * g;
          return grey(v);  // spandrel panel
        }
        const float pane = cell_hash(s, i / 32, j / 32);
        const float refl = (*fbm_lo)(i, j);
        return Rgb{70.0F + 30.0F * refl + 20.0F * pane + 6.0F * g,
                   95.0F + 35.0F * refl + 20.0F * pane + 6.0F * g,
                   120.0F + 40.0F * refl + 25.0F * pane + 6.0F * g};
      };
    case Material::kRoof:
      *tpm_log2 = 4;
      return [s, fbm_lo](int i, int j) {
        const float g = grain(s, i, j);
        const int ci = i / 64, cj = j / 64, li = i % 64, lj = j % 64;
        if (cell_hash(s, ci, cj) > 0.6F && li >= 16 && li < 40 && lj >= 20 && lj < 36) {
          return grey(75.0F + 10.0F * g);  // a vent unit
        }
        return grey(118.0F + 16.0F * (*fbm_lo)(i, j) + 24.0F * g);  // gravel
      };
    case Material::kPaving:
      *tpm_log2 = 5;  // 0.25 m cobbles, rows staggered by half a stone
      return [s, fbm_lo](int i, int j) {
        const float g = grain(s, i, j);
        const int row = j / 8, off = (row % 2) * 4;
        if (j % 8 == 0 || (i + off) % 8 == 0) return grey(70.0F + 10.0F * g);
        const float t = cell_hash(s, (i + off) / 8, row);
        const float v = 130.0F + 55.0F * t + 10.0F * (*fbm_lo)(i, j) + 10.0F * g;
        return Rgb{v + 6.0F, v, v - 10.0F};
      };
    case Material::kWall:
      *tpm_log2 = 4;  // 0.5 m x 0.25 m stone blocks
      return [s, fbm_lo](int i, int j) {
        const float g = grain(s, i, j);
        const int row = j / 4, off = (row % 2) * 4;
        if (j % 4 == 0 || (i + off) % 8 == 0) return grey(185.0F + 10.0F * g);
        const float t = cell_hash(s, (i + off) / 8, row);
        const float v = 105.0F + 60.0F * t + 12.0F * (*fbm_lo)(i, j) + 10.0F * g;
        return Rgb{v + 10.0F, v + 4.0F, v - 6.0F};
      };
    case Material::kConcrete:
      *tpm_log2 = 4;  // formwork panels 2 m x 1 m with tie holes
      return [s, fbm_lo, fbm_hi](int i, int j) {
        const float g = grain(s, i, j);
        if (i % 32 == 0 || j % 16 == 0) return grey(120.0F + 8.0F * g);
        if ((i % 32 == 15 || i % 32 == 16) && (j % 16 == 7 || j % 16 == 8)) return grey(50.0F);
        return grey(150.0F + 22.0F * (*fbm_lo)(i, j) + 10.0F * (*fbm_hi)(i, j) + 10.0F * g);
      };
    case Material::kClothing:
      *tpm_log2 = 6;  // v = height above the feet, 64 texels/m
      return [s, fbm_hi](int i, int j) {
        const float g = grain(s, i, j), h = (*fbm_hi)(i, j);
        const float v = static_cast<float>(j) / 64.0F;
        if (v < 0.08F) return grey(30.0F + 10.0F * g);                         // shoes
        if (v < 0.85F) return Rgb{55.0F + 15.0F * h, 60.0F + 15.0F * h + 8.0F * g, 85.0F};  // trousers
        if (v < 1.45F) {
          const float stripe = (j % 8) < 4 ? 35.0F : 0.0F;
          return grey(150.0F + stripe + 12.0F * h + 10.0F * g);  // shirt (tinted)
        }
        if (v < 1.56F) return Rgb{200.0F + 10.0F * g, 160.0F + 10.0F * g, 130.0F};  // face
        return grey(40.0F + 12.0F * g);                                         // hair
      };
    case Material::kHazard:
      *tpm_log2 = 4;  // 0.5 m diagonal stripes
      return [s](int i, int j) {
        const float g = grain(s, i, j);
        if (((i + j) / 8) % 2 == 0) return Rgb{230.0F + 15.0F * g, 185.0F + 15.0F * g, 25.0F};
        return grey(30.0F + 12.0F * g);
      };
    case Material::kCarBody:
      *tpm_log2 = 5;  // v = height: wheels, painted body, windows, painted roof
      return [s, fbm_lo](int i, int j) {
        const float g = grain(s, i, j);
        const float v = static_cast<float>(j) / 32.0F;
        if (v < 0.35F) return grey(25.0F + 10.0F * g);
        if (v >= 0.9F && v < 1.35F && (i % 48) > 3) return glass((*fbm_lo)(i, j), v - 0.9F, g);
        return grey(170.0F + 30.0F * (*fbm_lo)(i, j) + 6.0F * g);
      };
    case Material::kCount: break;
  }
  *tpm_log2 = 4;
  return asphalt;
}

// Texels of a whole mip chain from a side of 2^size_log2 down to 1: the texel vectors
// reserve them up front, so that adding the levels neither reallocates nor copies.
constexpr size_t mip_chain_texels(int size_log2) {
  size_t n = 0;
  for (int l = 0; l <= size_log2; ++l) n += size_t{1} << (2 * (size_log2 - l));
  return n;
}

template <typename T, typename Avg>
void build_mips(std::vector<T>& texels, int size_log2, uint32_t* offsets, Avg avg) {
  offsets[0] = 0;
  int size = 1 << size_log2;
  uint32_t src = 0;
  for (int l = 1; l <= size_log2; ++l) {
    const int half = size / 2;
    const auto dst = static_cast<uint32_t>(texels.size());
    offsets[l] = dst;
    texels.resize(texels.size() + static_cast<size_t>(half) * static_cast<size_t>(half));
    for (int j = 0; j < half; ++j) {
      for (int i = 0; i < half; ++i) {
        auto at = [&](int x, int y) { return texels[src + static_cast<uint32_t>(y * size + x)]; };
        texels[dst + static_cast<uint32_t>(j * half + i)] =
            avg(at(2 * i, 2 * j), at(2 * i + 1, 2 * j), at(2 * i, 2 * j + 1), at(2 * i + 1, 2 * j + 1));
      }
    }
    src = dst;
    size = half;
  }
}

}  // namespace

uint32_t MaterialTexture::at(int level, int i, int j) const {
  const int size = kBaseSize >> level;
  const int m = size - 1;
  return texels[level_offset[static_cast<size_t>(level)] + static_cast<uint32_t>((j & m) * size + (i & m))];
}

TextureSet::TextureSet(uint64_t seed) {
  for (int k = 0; k < kMaterialCount; ++k) {
    auto& mt = materials_[static_cast<size_t>(k)];
    const TexelFn fn = material_fn(static_cast<Material>(k), seed, &mt.texels_per_m_log2);
    mt.texels.reserve(mip_chain_texels(kBaseLog2));
    mt.texels.resize(static_cast<size_t>(kBaseSize) * kBaseSize);
    for (int j = 0; j < kBaseSize; ++j) {
      for (int i = 0; i < kBaseSize; ++i) mt.texels[static_cast<size_t>(j * kBaseSize + i)] = pack(fn(i, j));
    }
    build_mips(mt.texels, kBaseLog2, mt.level_offset.data(),
               [](uint32_t a, uint32_t b, uint32_t c, uint32_t d) {
                 uint32_t out = 0;
                 for (uint32_t sh = 0; sh < 24; sh += 8) {
                   const uint32_t sum = ((a >> sh) & 255U) + ((b >> sh) & 255U) +
                                        ((c >> sh) & 255U) + ((d >> sh) & 255U) + 2U;
                   out |= (sum / 4U) << sh;
                 }
                 return out;
               });
  }
  // Detail: fine fBm (cells of 8 to 1 detail texels: 6 cm down to 8 mm) around 128.
  const uint64_t ds = hash_combine(seed, 77);
  const Fbm fine(kDetailSize, 64, 4, ds);
  detail_.reserve(mip_chain_texels(kDetailLog2));
  detail_.resize(static_cast<size_t>(kDetailSize) * kDetailSize);
  for (int j = 0; j < kDetailSize; ++j) {
    for (int i = 0; i < kDetailSize; ++i) {
      const float v = 128.0F + 42.0F * fine(i, j) + 14.0F * grain(ds, i, j);
      detail_[static_cast<size_t>(j * kDetailSize + i)] = static_cast<uint8_t>(to_byte(v));
    }
  }
  build_mips(detail_, kDetailLog2, detail_offset_.data(),
             [](uint8_t a, uint8_t b, uint8_t c, uint8_t d) {
               return static_cast<uint8_t>((a + b + c + d + 2) / 4);
             });
}

}  // namespace argus::world
