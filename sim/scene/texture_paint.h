#pragma once
// Internal to sim_scene: the canvas, noise and drawing helpers the procedural
// texture generators (textures.cc) paint with. Coordinates are texels; every
// shape may cross the tile edge, the canvas wraps.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "sim/scene/scene.h"
#include "slam/core/angles.h"
#include "slam/core/random.h"

namespace ptisim::sim::paint {

// A display-referred (sRGB-encoded) colour, components in [0, 1].
struct Rgb {
  float r = 0.0f, g = 0.0f, b = 0.0f;  // red, green, blue
};
// Colour c with every component scaled by s.
inline Rgb operator*(Rgb c, float s) { return {c.r * s, c.g * s, c.b * s}; }
// Component-wise sum.
inline Rgb operator+(Rgb a, Rgb b) { return {a.r + b.r, a.g + b.g, a.b + b.b}; }
// Component-wise difference.
inline Rgb operator-(Rgb a, Rgb b) { return {a.r - b.r, a.g - b.g, a.b - b.b}; }
// Linear blend from a (t = 0) to b (t = 1).
inline Rgb Lerp(Rgb a, Rgb b, float t) { return a + (b - a) * t; }
// White, (1, 1, 1).
inline constexpr Rgb kWhite{1.0f, 1.0f, 1.0f};

// v clamped to [0, 1].
inline float Clamp01(float v) { return std::min(1.0f, std::max(0.0f, v)); }
// Hermite step from 0 at x = e0 to 1 at x = e1 (e1 < e0 gives a falling step).
inline float SmoothStep(float e0, float e1, float x) {
  const float t = Clamp01((x - e0) / (e1 - e0));
  return t * t * (3.0f - 2.0f * t);
}

// Calls fn(x, y, i) for every texel of a size x size tile, i = y * size + x.
template <typename Fn>
void ForEachTexel(int size, Fn&& fn) {
  for (int y = 0, i = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x, ++i) fn(x, y, i);
  }
}

// A square tile of 8-bit sRGB colours that wraps at its edges (seamless tiling).
class Canvas {
 public:
  // A size x size tile (size a power of two) filled with colour `fill`.
  Canvas(int size, Rgb fill);
  // Width and height in texels.
  int size() const { return size_; }
  // Colour of texel i = y * size + x.
  Rgb Get(size_t i) const {
    const uint8_t* p = &srgb_[3 * i];
    return Rgb{float(p[0]), float(p[1]), float(p[2])} * (1.0f / 255.0f);
  }
  // Sets texel i = y * size + x to colour c (clamped, rounded to bytes).
  void Set(size_t i, Rgb c) {
    uint8_t* p = &srgb_[3 * i];
    p[0] = ToByte(c.r), p[1] = ToByte(c.g), p[2] = ToByte(c.b);
  }
  // Blends colour c at opacity alpha over texel (x, y), wrapping.
  void Blend(int x, int y, Rgb c, float alpha) {
    const size_t i = Index(x, y);
    Set(i, alpha >= 1.0f ? c : Lerp(Get(i), c, alpha));
  }
  // Multiplies texel (x, y), wrapping, by s.
  void Scale(int x, int y, float s) {
    const size_t i = Index(x, y);
    Set(i, Get(i) * s);
  }
  // Shifts the picture cyclically by (dx, dy) texels; the tile stays seamless.
  void Roll(int dx, int dy);
  // Moves the bytes into a texture named `name` with mips built; empties the canvas.
  Texture ToTexture(const char* name);

 private:
  // v in [0, 1] (clamped) as a rounded byte.
  static uint8_t ToByte(float v) {
    return static_cast<uint8_t>(Clamp01(v) * 255.0f + 0.5f);
  }
  // Texel index of (x, y), wrapped into the tile.
  size_t Index(int x, int y) const {
    return static_cast<size_t>(y & mask_) * size_ + (x & mask_);
  }
  int size_, mask_;            // tile size in texels, size_ - 1
  std::vector<uint8_t> srgb_;  // size_ * size_ * 3, row-major
};

// A smooth scalar field over a square tile on a wrapping grid, read bilinearly.
class Field {
 public:
  // A zero field over a `size` tile stored on grid x grid samples (grid: power of 2).
  Field(int size, int grid)
      : grid_(grid),
        scale_(static_cast<float>(grid) / size),
        v_(static_cast<size_t>(grid) * grid, 0.0f) {}
  // Grid row y (for filling).
  float* row(int y) { return &v_[static_cast<size_t>(y) * grid_]; }
  // All samples (for standardising).
  std::vector<float>& values() { return v_; }
  // Value at texel coordinates (px, py), wrapping; texel (x, y) spans [x, x + 1).
  float At(float px, float py) const {
    const float gx = px * scale_ - 0.5f, gy = py * scale_ - 0.5f;
    const float fx = std::floor(gx), fy = std::floor(gy), tx = gx - fx, ty = gy - fy;
    const int m = grid_ - 1, x0 = static_cast<int>(fx) & m, y0 = static_cast<int>(fy) & m;
    const float* r0 = &v_[static_cast<size_t>(y0) * grid_];
    const float* r1 = &v_[static_cast<size_t>((y0 + 1) & m) * grid_];
    const float a = r0[x0] + (r0[(x0 + 1) & m] - r0[x0]) * tx;
    const float b = r1[x0] + (r1[(x0 + 1) & m] - r1[x0]) * tx;
    return a + (b - a) * ty;
  }
  // Value at the centre of texel (x, y).
  float operator()(int x, int y) const { return At(x + 0.5f, y + 0.5f); }

 private:
  int grid_;              // samples per side
  float scale_;           // grid samples per texel
  std::vector<float> v_;  // grid_ * grid_, row-major
};

// Tileable fractal value noise, octaves from cells_x x cells_y up; mean 0, sigma 1.
Field Fbm(uint64_t seed, int size, int cells_x, int cells_y, int octaves,
          float gain = 0.5f);

// Tileable cellular (Worley) noise: one jittered point per cell, `cells` across.
class CellNoise {
 public:
  // What At() finds around a texel.
  struct Hit {
    float f1, f2, dx, dy;  // nearest, 2nd-nearest distance; offset from nearest (cells)
    int id;                // cell id of the nearest point
  };
  // Points and per-cell values for a `cells` x `cells` lattice drawn from `seed`.
  CellNoise(uint64_t seed, int cells);
  // Two uniform [0, 1) values (n = 0, 1) attached to cell `id`.
  float Value(int id, int n) const { return value_[2 * id + n]; }
  // Evaluates at texel (x, y) of a `size` tile.
  Hit At(int x, int y, int size) const {
    const float u = (x + 0.5f) * cells_ / size, v = (y + 0.5f) * cells_ / size;
    const int cu = static_cast<int>(u), cv = static_cast<int>(v);
    float d1 = 1e9f, d2 = 1e9f, bx = 0.0f, by = 0.0f;
    int best = 0;
    for (int j = cv - 1; j <= cv + 1; ++j) {
      const int row = (j < 0 ? j + cells_ : j >= cells_ ? j - cells_ : j) * cells_;
      for (int i = cu - 1; i <= cu + 1; ++i) {
        const int id = row + (i < 0 ? i + cells_ : i >= cells_ ? i - cells_ : i);
        const float dx = u - (i + px_[id]), dy = v - (j + py_[id]), d = dx * dx + dy * dy;
        if (d < d1) {
          d2 = d1, d1 = d, bx = dx, by = dy, best = id;
        } else if (d < d2) {
          d2 = d;
        }
      }
    }
    return {std::sqrt(d1), std::sqrt(d2), bx, by, best};
  }

 private:
  int cells_;                           // cells per side
  std::vector<float> px_, py_, value_;  // point offsets in its cell, 2 values per cell
};

// Calls fn(x, y, px, py) for every texel whose centre (px, py) is in [x0, x1] x [y0, y1].
template <typename Fn>
void ForBox(float x0, float y0, float x1, float y1, Fn&& fn) {
  const int ix0 = static_cast<int>(std::floor(x0)), ix1 = static_cast<int>(std::ceil(x1));
  const int iy0 = static_cast<int>(std::floor(y0)), iy1 = static_cast<int>(std::ceil(y1));
  for (int y = iy0; y <= iy1; ++y) {
    for (int x = ix0; x <= ix1; ++x) fn(x, y, x + 0.5f, y + 0.5f);
  }
}

// Calls fn(x, y, coverage, px, py) over the rectangle [x0, x1) x [y0, y1), anti-aliased.
template <typename Fn>
void ForRect(float x0, float y0, float x1, float y1, Fn&& fn) {
  ForBox(x0 - 1.0f, y0 - 1.0f, x1 + 1.0f, y1 + 1.0f,
         [&](int x, int y, float px, float py) {
           const float cov = Clamp01(std::min(px - x0, x1 - px) + 0.5f) *
                             Clamp01(std::min(py - y0, y1 - py) + 0.5f);
           if (cov > 0.0f) fn(x, y, cov, px, py);
         });
}

// Calls fn(x, y, coverage, u, v) over an ellipse turned by `angle` (rad), edge `soft`.
template <typename Fn>
void ForEllipse(float cx, float cy, float rx, float ry, float angle, float soft,
                Fn&& fn) {
  // (u, v) are ellipse coordinates, u^2 + v^2 = 1 on the rim; the edge fades
  // over `soft` texels.
  const float c = std::cos(angle), s = std::sin(angle), r_min = std::min(rx, ry);
  const float q_max = 1.0f + 0.5f * soft / r_min, reach = std::max(rx, ry) * q_max;
  ForBox(cx - reach, cy - reach, cx + reach, cy + reach,
         [&](int x, int y, float px, float py) {
           const float u = (c * (px - cx) + s * (py - cy)) / rx;
           const float v = (-s * (px - cx) + c * (py - cy)) / ry;
           const float q2 = u * u + v * v;
           if (q2 >= q_max * q_max) return;
           fn(x, y, Clamp01(0.5f - (std::sqrt(q2) - 1.0f) * r_min / soft), u, v);
         });
}

// Calls fn(x, y, coverage) over a thick line (capsule) from a to b.
template <typename Fn>
void ForSegment(float ax, float ay, float bx, float by, float half_width, Fn&& fn) {
  const float reach = half_width + 1.0f, ex = bx - ax, ey = by - ay;
  const float len2 = std::max(1e-6f, ex * ex + ey * ey);
  // Walk along the major axis and, across it, only the band the line covers.
  const bool steep = std::fabs(ey) > std::fabs(ex);
  const float a0 = steep ? ay : ax, a1 = steep ? by : bx, b0 = steep ? ax : ay;
  const float slope = steep ? ex / ey : ey / (ex + 1e-9f);
  const float band = reach * std::sqrt(1.0f + slope * slope);
  const float lo = std::min(a0, a1), hi = std::max(a0, a1);
  for (int m = static_cast<int>(std::floor(lo - reach));
       m <= static_cast<int>(hi + reach); ++m) {
    const float centre = b0 + slope * (std::min(hi, std::max(lo, m + 0.5f)) - a0);
    const int n1 = static_cast<int>(centre + band);
    for (int n = static_cast<int>(std::floor(centre - band)); n <= n1; ++n) {
      const int x = steep ? n : m, y = steep ? m : n;
      const float t = Clamp01(((x + 0.5f - ax) * ex + (y + 0.5f - ay) * ey) / len2);
      const float dx = x + 0.5f - ax - t * ex, dy = y + 0.5f - ay - t * ey;
      const float cov = Clamp01(half_width + 0.5f - std::sqrt(dx * dx + dy * dy));
      if (cov > 0.0f) fn(x, y, cov);
    }
  }
}

// Blends colour c at opacity `alpha` over a rectangle.
void FillRect(Canvas* canvas, float x0, float y0, float x1, float y1, Rgb c,
              float alpha = 1.0f);
// Multiplies a rectangle by s (shadows, laps, grooves).
void ScaleRect(Canvas* canvas, float x0, float y0, float x1, float y1, float s);
// Blends colour c at opacity `alpha` over a disc of radius r, edge `soft` texels.
void FillDisc(Canvas* canvas, float cx, float cy, float r, Rgb c, float alpha = 1.0f,
              float soft = 1.0f);
// A streak fading out downwards from (cx, y0) over `len` texels (rust, dirt).
void DrawRunoff(Canvas* canvas, float cx, float y0, float half_width, float len, Rgb c,
                float alpha);
// Multiplies every texel by 1 +- amount of per-texel white noise from `seed`.
void Grain(Canvas* canvas, uint64_t seed, float amount);
// `count` specks of radius r_min..r_max, half dark, half light, opacity alpha_min..1.
void Speckle(Canvas* canvas, slam::Rng* rng, int count, float r_min, float r_max,
             Rgb dark, Rgb light, float alpha_min);
// One faceted or rounded stone seen from above, lit from the upper left, shadowed.
void DrawStone(Canvas* canvas, slam::Rng* rng, float cx, float cy, float radius,
               Rgb color);
// A crack: a random walk of `steps` short segments that now and then forks.
void DrawCrack(Canvas* canvas, slam::Rng* rng, float x, float y, float heading, int steps,
               float half_width, Rgb color);
// A lapped membrane seam over [x0, x1) x [y0, y1); k = tile size / 1024.
void DrawLap(Canvas* canvas, float x0, float y0, float x1, float y1, float k);
// A roof drain of radius r seen from above: sump stain, metal ring, slotted grate.
void DrawDrain(Canvas* canvas, float cx, float cy, float r);

}  // namespace ptisim::sim::paint
