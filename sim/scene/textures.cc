#include "sim/scene/textures.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "slam/core/check.h"
#include "slam/core/random.h"

namespace ptisim::sim {
namespace {

using slam::HashCombine;
using slam::HashUniform;
using slam::Rng;

constexpr float kPi = 3.14159265358979f;

// A display-referred (sRGB-encoded) colour, components in [0, 1].
struct Rgb {
  float r = 0.0f, g = 0.0f, b = 0.0f;
};
Rgb operator*(Rgb c, float s) { return {c.r * s, c.g * s, c.b * s}; }
Rgb operator+(Rgb a, Rgb b) { return {a.r + b.r, a.g + b.g, a.b + b.b}; }
Rgb operator-(Rgb a, Rgb b) { return {a.r - b.r, a.g - b.g, a.b - b.b}; }
Rgb Lerp(Rgb a, Rgb b, float t) { return a + (b - a) * t; }
constexpr Rgb kWhite{1.0f, 1.0f, 1.0f};

float Clamp01(float v) { return std::min(1.0f, std::max(0.0f, v)); }
float SmoothStep(float e0, float e1, float x) {
  const float t = Clamp01((x - e0) / (e1 - e0));
  return t * t * (3.0f - 2.0f * t);
}
// Picks one of `n` entries from a uniform draw in [0, 1).
int Pick(double u, int n) { return std::min(n - 1, static_cast<int>(u * n)); }

void CheckSize(int size) {
  PTISIM_CHECK(size >= 64 && (size & (size - 1)) == 0) << "texture size " << size;
}

// Calls fn(x, y, i) for every texel of a size x size tile, i = y * size + x.
template <typename Fn>
void ForEachTexel(int size, Fn&& fn) {
  for (int y = 0, i = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x, ++i) fn(x, y, i);
  }
}

// A square tile of colours that wraps at its edges, so shapes drawn across an
// edge continue on the opposite side and the texture tiles seamlessly.
class Canvas {
 public:
  Canvas(int size, Rgb fill)
      : size_(size), mask_(size - 1), px_(static_cast<size_t>(size) * size, fill) {}
  int size() const { return size_; }
  Rgb& operator[](size_t i) { return px_[i]; }
  Rgb& At(int x, int y) {
    return px_[static_cast<size_t>(y & mask_) * size_ + (x & mask_)];
  }
  void Blend(int x, int y, Rgb c, float alpha) { At(x, y) = Lerp(At(x, y), c, alpha); }
  void Scale(int x, int y, float s) { At(x, y) = At(x, y) * s; }

  // Quantises to 8-bit sRGB and builds the mip chain.
  Texture ToTexture(const char* name) const {
    Texture t;
    t.name = name;
    t.width = t.height = size_;
    t.srgb.resize(px_.size() * 3);
    auto to_byte = [](float v) { return static_cast<uint8_t>(Clamp01(v) * 255.0f + 0.5f); };
    for (size_t i = 0; i < px_.size(); ++i) {
      t.srgb[3 * i] = to_byte(px_[i].r);
      t.srgb[3 * i + 1] = to_byte(px_[i].g);
      t.srgb[3 * i + 2] = to_byte(px_[i].b);
    }
    t.BuildMips();
    return t;
  }

 private:
  int size_, mask_;
  std::vector<Rgb> px_;
};

// A scalar value per texel of a square tile, row-major.
using Field = std::vector<float>;

// The field's value at texel coordinates (x, y), wrapping.
float Sample(const Field& f, int size, float x, float y) {
  const int m = size - 1;
  return f[static_cast<size_t>(static_cast<int>(std::floor(y)) & m) * size +
           (static_cast<int>(std::floor(x)) & m)];
}

// Lattice cell and smoothstep weight of each texel along one axis, `cells`
// lattice cells across `size` texels, wrapping.
void LatticeAxis(int size, int cells, std::vector<int>* i0, std::vector<int>* i1,
                 std::vector<float>* t) {
  for (int x = 0; x < size; ++x) {
    const float f = (x + 0.5f) * cells / size - 0.5f;
    const int c = static_cast<int>(std::floor(f));
    const float w = f - c;
    (*i0)[x] = (c + cells) % cells;
    (*i1)[x] = (c + 1 + cells) % cells;
    (*t)[x] = w * w * (3.0f - 2.0f * w);
  }
}

// Tileable fractal value noise: `octaves` layers, the first with cells_x by
// cells_y lattice cells across the tile, each next one twice as fine and
// `gain` times as strong. Standardised to mean 0, standard deviation 1.
Field Fbm(uint64_t seed, int size, int cells_x, int cells_y, int octaves,
          float gain = 0.5f) {
  Field out(static_cast<size_t>(size) * size, 0.0f);
  std::vector<int> x0(size), x1(size), y0(size), y1(size);
  std::vector<float> tx(size), ty(size), lattice;
  float amp = 1.0f;
  for (int o = 0; o < octaves; ++o, amp *= gain) {
    const int lx = std::min(cells_x << o, size), ly = std::min(cells_y << o, size);
    lattice.resize(static_cast<size_t>(lx) * ly);
    for (int j = 0; j < ly; ++j) {
      for (int i = 0; i < lx; ++i) lattice[j * lx + i] = HashUniform(seed, o, i, j);
    }
    LatticeAxis(size, lx, &x0, &x1, &tx);
    LatticeAxis(size, ly, &y0, &y1, &ty);
    ForEachTexel(size, [&](int x, int y, int i) {
      const float* r0 = &lattice[y0[y] * lx];
      const float* r1 = &lattice[y1[y] * lx];
      const float a = r0[x0[x]] + (r0[x1[x]] - r0[x0[x]]) * tx[x];
      const float b = r1[x0[x]] + (r1[x1[x]] - r1[x0[x]]) * tx[x];
      out[i] += amp * (a + (b - a) * ty[y]);
    });
  }
  double sum = 0.0, sum2 = 0.0;
  for (float v : out) sum += v, sum2 += static_cast<double>(v) * v;
  const double mean = sum / out.size();
  const double sigma = std::sqrt(std::max(1e-12, sum2 / out.size() - mean * mean));
  for (float& v : out) v = static_cast<float>((v - mean) / sigma);
  return out;
}

// Tileable cellular (Worley) noise: one jittered feature point per lattice
// cell, `cells` cells across the tile.
class CellNoise {
 public:
  // Distances (cell units) to the nearest and second-nearest points, the
  // nearest point's cell id and the offset (cell units) from it.
  struct Hit {
    float f1, f2, dx, dy;
    int id;
  };
  CellNoise(uint64_t seed, int cells) : cells_(cells), px_(cells * cells), py_(cells * cells) {
    for (int i = 0; i < cells * cells; ++i) {
      px_[i] = HashUniform(seed, i, 0);
      py_[i] = HashUniform(seed, i, 1);
    }
  }
  // Evaluates at (u, v) in cell units, 0 <= u, v < cells.
  Hit At(float u, float v) const {
    const int cu = static_cast<int>(std::floor(u)), cv = static_cast<int>(std::floor(v));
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
  int cells_;
  std::vector<float> px_, py_;
};

// Calls fn(x, y, px, py) for every texel whose centre (px, py) lies in the box
// [x0, x1] x [y0, y1] (texels; it may cross the tile edge, the canvas wraps).
template <typename Fn>
void ForBox(float x0, float y0, float x1, float y1, Fn&& fn) {
  const int ix0 = static_cast<int>(std::floor(x0)), ix1 = static_cast<int>(std::ceil(x1));
  const int iy0 = static_cast<int>(std::floor(y0)), iy1 = static_cast<int>(std::ceil(y1));
  for (int y = iy0; y <= iy1; ++y) {
    for (int x = ix0; x <= ix1; ++x) fn(x, y, x + 0.5f, y + 0.5f);
  }
}

// Calls fn(x, y, coverage, px, py) over the axis-aligned rectangle
// [x0, x1) x [y0, y1) with anti-aliased edges.
template <typename Fn>
void ForRect(float x0, float y0, float x1, float y1, Fn&& fn) {
  ForBox(x0 - 1.0f, y0 - 1.0f, x1 + 1.0f, y1 + 1.0f, [&](int x, int y, float px, float py) {
    const float cov = Clamp01(std::min(px - x0, x1 - px) + 0.5f) *
                      Clamp01(std::min(py - y0, y1 - py) + 0.5f);
    if (cov > 0.0f) fn(x, y, cov, px, py);
  });
}

// Calls fn(x, y, coverage, u, v) over an ellipse with radii (rx, ry) texels
// rotated by `angle` (radians); its edge fades over `soft` texels and (u, v)
// are ellipse coordinates, u^2 + v^2 = 1 on the rim.
template <typename Fn>
void ForEllipse(float cx, float cy, float rx, float ry, float angle, float soft, Fn&& fn) {
  const float c = std::cos(angle), s = std::sin(angle), r_min = std::min(rx, ry);
  const float q_max = 1.0f + 0.5f * soft / r_min, reach = std::max(rx, ry) * q_max;
  ForBox(cx - reach, cy - reach, cx + reach, cy + reach, [&](int x, int y, float px, float py) {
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
  const float slope = steep ? ex / (ey + 1e-9f) : ey / (ex + 1e-9f);
  const float band = reach * std::sqrt(1.0f + slope * slope);
  const float lo = std::min(a0, a1), hi = std::max(a0, a1);
  for (int m = static_cast<int>(std::floor(lo - reach)); m <= static_cast<int>(hi + reach); ++m) {
    const float centre = b0 + slope * (std::min(hi, std::max(lo, m + 0.5f)) - a0);
    for (int n = static_cast<int>(std::floor(centre - band)); n <= static_cast<int>(centre + band);
         ++n) {
      const int x = steep ? n : m, y = steep ? m : n;
      const float t = Clamp01(((x + 0.5f - ax) * ex + (y + 0.5f - ay) * ey) / len2);
      const float dx = x + 0.5f - ax - t * ex, dy = y + 0.5f - ay - t * ey;
      const float cov = Clamp01(half_width + 0.5f - std::sqrt(dx * dx + dy * dy));
      if (cov > 0.0f) fn(x, y, cov);
    }
  }
}

// Multiplies every texel by 1 +- amount of per-texel white noise.
void Grain(Canvas* canvas, uint64_t seed, float amount) {
  ForEachTexel(canvas->size(), [&](int, int, int i) {
    const float u = static_cast<float>(slam::HashToUnit(slam::Mix64(seed + i)));
    (*canvas)[i] = (*canvas)[i] * (1.0f + amount * (2.0f * u - 1.0f));
  });
}

// Scatters `count` small specks (radius r_min..r_max texels) of the given
// colours, each at a random opacity in [alpha_min, 1].
void Speckle(Canvas* canvas, Rng* rng, int count, float r_min, float r_max, Rgb dark,
             Rgb light, float alpha_min) {
  for (int i = 0; i < count; ++i) {
    const float cx = rng->Uniform(0, canvas->size()), cy = rng->Uniform(0, canvas->size());
    const float r = rng->Uniform(r_min, r_max), a = rng->Uniform(alpha_min, 1.0);
    const Rgb c = rng->Uniform() < 0.5 ? dark : light;
    ForEllipse(cx, cy, r, r * rng->Uniform(0.6, 1.0), rng->Uniform(0, kPi), 1.0f,
               [&](int x, int y, float cov, float, float) { canvas->Blend(x, y, c, a * cov); });
  }
}

// Draws one stone seen from above and lit from the upper left: a convex
// faceted rock (crushed ballast) or a rounded pebble, with a contact shadow.
void DrawStone(Canvas* canvas, Rng* rng, float cx, float cy, float radius, Rgb color) {
  const float rx = radius, ry = radius * rng->Uniform(0.6, 1.0), angle = rng->Uniform(0, kPi);
  ForEllipse(cx + 0.3f * rx, cy + 0.35f * rx, 1.1f * rx, 1.1f * ry, angle, 0.4f * rx + 1.0f,
             [&](int x, int y, float cov, float, float) { canvas->Scale(x, y, 1.0f - 0.5f * cov); });
  const int facets = rng->Uniform() < 0.7 ? static_cast<int>(rng->UniformInt(5, 8)) : 0;
  float nx[8], ny[8];
  const float phase = rng->Uniform(0, 2 * kPi);
  for (int f = 0; f < facets; ++f) {
    const float a = phase + 2 * kPi * f / facets + rng->Uniform(-0.3, 0.3);
    nx[f] = std::cos(a), ny[f] = std::sin(a);
  }
  const float tilt = rng->Uniform(0.45, 0.8), top = rng->Uniform(0.3, 0.6);
  const float c = std::cos(angle), s = std::sin(angle), d_max = 1.0f + 0.5f / ry;
  const float lx = -0.5f, ly = -0.6f, lz = 0.62f;  // unit direction to the light
  ForBox(cx - rx - 1, cy - rx - 1, cx + rx + 1, cy + rx + 1, [&](int x, int y, float px, float py) {
    const float u = (c * (px - cx) + s * (py - cy)) / rx;
    const float v = (-s * (px - cx) + c * (py - cy)) / ry;
    float d, du = u, dv = v, nz;
    if (facets > 0) {  // the facet whose plane is furthest out bounds the rock
      int best = 0;
      d = u * nx[0] + v * ny[0];
      for (int f = 1; f < facets; ++f) {
        const float proj = u * nx[f] + v * ny[f];
        if (proj > d) d = proj, best = f;
      }
      if (d >= d_max) return;
      const bool flat_top = d < top;
      du = flat_top ? 0.0f : tilt * nx[best], dv = flat_top ? 0.0f : tilt * ny[best];
      nz = flat_top ? 1.0f : std::sqrt(1 - tilt * tilt);
    } else {  // a dome
      const float q2 = u * u + v * v;
      if (q2 >= d_max * d_max) return;
      d = std::sqrt(q2), nz = std::sqrt(std::max(0.0f, 1.0f - q2));
    }
    const float cov = Clamp01(0.5f - (d - 1.0f) * ry);
    const float lambert = std::max(0.0f, (c * du - s * dv) * lx + (s * du + c * dv) * ly + nz * lz);
    const float shade = (0.3f + 0.8f * lambert) * (0.7f + 0.3f * SmoothStep(1.0f, 0.7f, d));
    canvas->Blend(x, y, color * shade, cov);
  });
}

// A crack: a random walk of short segments that now and then forks.
void DrawCrack(Canvas* canvas, Rng* rng, float x, float y, float heading, int steps,
               float half_width, Rgb color) {
  for (int i = 0; i < steps; ++i) {
    heading += rng->Normal(0.0, 0.25);
    const float len = rng->Uniform(2.5, 5.0);
    const float nx = x + len * std::cos(heading), ny = y + len * std::sin(heading);
    ForSegment(x, y, nx, ny, half_width,
               [&](int px, int py, float cov) { canvas->Blend(px, py, color, 0.85f * cov); });
    if (steps > 24 && rng->Uniform() < 0.02) {
      const float turn = (rng->Uniform() < 0.5 ? -1.0f : 1.0f) * rng->Uniform(0.5, 1.2);
      DrawCrack(canvas, rng, nx, ny, heading + turn, steps / 3, 0.7f * half_width, color);
    }
    x = nx, y = ny;
  }
}

// A lapped membrane seam: the overlapping band [x0, x1) x [y0, y1), and along
// its far edge (bottom or right) a bright sealant bead and the lap's shadow.
void DrawLap(Canvas* canvas, float x0, float y0, float x1, float y1, float k) {
  auto scale = [&](float s) {
    return [canvas, s](int x, int y, float cov, float, float) {
      canvas->Scale(x, y, 1.0f + (s - 1.0f) * cov);
    };
  };
  auto bead = [&](int x, int y, float cov, float, float) {
    canvas->Blend(x, y, kWhite, 0.35f * cov);
  };
  ForRect(x0, y0, x1, y1, scale(1.05f));
  if (x1 - x0 > y1 - y0) {
    ForRect(x0, y1 - 1.2f * k, x1, y1, bead);
    ForRect(x0, y1, x1, y1 + 1.6f * k, scale(0.6f));
  } else {
    ForRect(x1 - 1.2f * k, y0, x1, y1, bead);
    ForRect(x1, y0, x1 + 1.6f * k, y1, scale(0.6f));
  }
}

// A roof drain seen from above: a stained sump, a metal ring and a dark bowl
// under a grate of radial and ring slots.
void DrawDrain(Canvas* canvas, float cx, float cy, float r) {
  ForEllipse(cx, cy, 3 * r, 3 * r, 0, 2 * r, [&](int x, int y, float cov, float, float) {
    canvas->Scale(x, y, 1.0f - 0.3f * cov);
  });
  ForEllipse(cx, cy, 1.4f * r, 1.4f * r, 0, 1, [&](int x, int y, float cov, float, float) {
    canvas->Blend(x, y, {0.66f, 0.66f, 0.63f}, cov);
  });
  ForEllipse(cx, cy, r, r, 0, 1, [&](int x, int y, float cov, float u, float v) {
    const float q = std::sqrt(u * u + v * v);
    const float spoke = std::fmod(std::atan2(v, u) * 8 / kPi + 16.0f, 2.0f);
    const bool slot = (q > 0.62f && spoke < 0.9f) || (q > 0.3f && q < 0.45f) || q < 0.12f;
    canvas->Blend(x, y, slot ? Rgb{0.05f, 0.05f, 0.05f} : Rgb{0.42f, 0.42f, 0.4f}, cov);
  });
}

}  // namespace

Texture MakeGravelTexture(uint64_t seed, int size) {
  CheckSize(size);
  const float k = size / 1024.0f;
  Rng rng(HashCombine(seed, 0x67726176656cULL));
  Canvas canvas(size, {0.1f, 0.09f, 0.08f});
  const Field region = Fbm(rng.Fork(), size, 4, 4, 4);  // lighter / darker stone patches
  const Field coarse = Fbm(rng.Fork(), size, 8, 8, 3);  // where the big stones gather
  const Rgb kStones[] = {{0.62f, 0.61f, 0.58f}, {0.42f, 0.42f, 0.43f}, {0.7f, 0.65f, 0.55f},
                         {0.56f, 0.49f, 0.42f}, {0.64f, 0.57f, 0.54f}, {0.8f, 0.78f, 0.74f}};
  // Blocks visited in random order, each filled to the same stone area, so the
  // cover stays even where the stones are small.
  const int blocks = 16;
  const float block = static_cast<float>(size) / blocks;
  std::vector<int> order(blocks * blocks);
  for (int i = 0; i < blocks * blocks; ++i) order[i] = i;
  for (int i = blocks * blocks - 1; i > 0; --i) std::swap(order[i], order[rng.UniformInt(0, i)]);
  for (int b : order) {
    for (float area = 0.0f; area < 1.8f * block * block;) {
      const float cx = (b % blocks + rng.Uniform()) * block, cy = (b / blocks + rng.Uniform()) * block;
      const float big = std::max(0.5f, 1.0f + 0.3f * Sample(coarse, size, cx, cy)), u = rng.Uniform();
      const float radius = std::max(1.5f, k * (2.0f + 9.0f * u * u) * big);
      const float shade = rng.Uniform(0.75, 1.2) * (1.0f + 0.12f * Sample(region, size, cx, cy));
      DrawStone(&canvas, &rng, cx, cy, radius, kStones[Pick(rng.Uniform(), 6)] * shade);
      area += 0.8f * kPi * radius * radius;
    }
  }
  Grain(&canvas, rng.Fork(), 0.06f);
  return canvas.ToTexture("gravel");
}

Texture MakeRoofMembraneTexture(uint64_t seed, int size) {
  CheckSize(size);
  const float k = size / 1024.0f;
  Rng rng(HashCombine(seed, 0x6d656d6272616eULL));
  struct Look {
    Rgb base, stain;
  };
  const Look kLooks[] = {{{0.64f, 0.65f, 0.66f}, {0.40f, 0.38f, 0.34f}},   // light PVC
                         {{0.46f, 0.47f, 0.48f}, {0.27f, 0.26f, 0.24f}},   // grey TPO
                         {{0.19f, 0.19f, 0.20f}, {0.46f, 0.44f, 0.40f}},   // dusty bitumen
                         {{0.41f, 0.44f, 0.39f}, {0.24f, 0.25f, 0.21f}}};  // mineral cap sheet
  const Look look = kLooks[Pick(rng.Uniform(), 4)];
  const int rolls = 8;
  const float roll_w = static_cast<float>(size) / rolls;
  std::vector<float> roll_shade(rolls);
  for (float& s : roll_shade) s = rng.Uniform(0.93, 1.07);
  const Field mottle = Fbm(rng.Fork(), size, 8, 8, 5);
  const Field stain = Fbm(rng.Fork(), size, 5, 5, 6, 0.6f);
  Canvas canvas(size, look.base);
  ForEachTexel(size, [&](int, int y, int i) {
    // Ponding stains: sharp-edged blots with a stronger tide line at the rim.
    const float t = stain[i] - 0.8f;
    const float a = 0.3f * SmoothStep(-0.04f, 0.04f, t) + 0.35f * SmoothStep(0.07f, 0.0f, std::fabs(t));
    const Rgb c = look.base * (roll_shade[static_cast<int>(y / roll_w)] * (1 + 0.05f * mottle[i]));
    canvas[i] = Lerp(c, look.stain, std::min(0.8f, a));
  });
  const float lap = 10 * k;
  const int fasteners = static_cast<int>(std::lround(size / (36 * k)));
  for (int r = 0; r < rolls; ++r) {
    const float y = r * roll_w;
    DrawLap(&canvas, 0, y, size, y + lap, k);
    for (int f = 0; f < fasteners; ++f) {  // termination-bar fasteners along the lap
      ForEllipse(f * size / float(fasteners), y + lap / 2, 3 * k, 3 * k, 0, 1,
                 [&](int x, int yy, float cov, float u, float v) {
                   const float q = u * u + v * v;
                   canvas.Blend(x, yy, q > 0.5f ? Rgb{0.2f, 0.2f, 0.2f} : Rgb{0.78f, 0.78f, 0.76f}, cov);
                 });
    }
    for (int e = static_cast<int>(rng.UniformInt(1, 2)); e > 0; --e) {  // roll-end laps
      const float x = rng.Uniform(0, size);
      DrawLap(&canvas, x, y + lap, x + lap, y + roll_w, k);
    }
  }
  for (int p = 0; p < 14; ++p) {  // repair patches with a sealed, darker rim
    const float x0 = rng.Uniform(0, size), y0 = rng.Uniform(0, size);
    const float x1 = x0 + rng.Uniform(25, 140) * k, y1 = y0 + rng.Uniform(25, 140) * k;
    const Rgb c = look.base * rng.Uniform(0.75, 1.3);
    ForRect(x0 - 1.5f * k, y0 - 1.5f * k, x1 + 1.5f * k, y1 + 1.5f * k,
            [&](int x, int y, float cov, float, float) { canvas.Blend(x, y, look.base * 0.55f, cov); });
    ForRect(x0, y0, x1, y1, [&](int x, int y, float cov, float, float) { canvas.Blend(x, y, c, cov); });
  }
  // A row of walkway pads across the tile, textured with small bumps.
  const int pads = std::max(1, static_cast<int>(std::lround(size / (60 * k))));
  const float pitch = static_cast<float>(size) / pads, side = 0.8f * pitch, bump = 8 * k;
  const float pad_y = rng.Uniform(0, size);
  for (int p = 0; p < pads; ++p) {
    const float x0 = p * pitch, shade = rng.Uniform(0.9, 1.1);
    ForRect(x0 + 2 * k, pad_y + 2 * k, x0 + side + 2 * k, pad_y + side + 2 * k,
            [&](int x, int y, float cov, float, float) { canvas.Scale(x, y, 1 - 0.45f * cov); });
    ForRect(x0, pad_y, x0 + side, pad_y + side, [&](int x, int y, float cov, float px, float py) {
      const bool knob = std::fmod(px - x0, bump) < 0.4f * bump && std::fmod(py - pad_y, bump) < 0.4f * bump;
      canvas.Blend(x, y, Rgb{0.6f, 0.59f, 0.56f} * (shade * (knob ? 0.8f : 1.0f)), cov);
    });
  }
  DrawDrain(&canvas, rng.Uniform(0, size), rng.Uniform(0, size), 16 * k);
  // Worn yellow walkway lines (full tile height) and a hatched keep-out zone.
  const Rgb yellow{0.85f, 0.72f, 0.15f};
  const float line_x = rng.Uniform(0, size);
  for (float x0 : {line_x, line_x + 80 * k}) {
    ForRect(x0, 0, x0 + 4 * k, size, [&](int x, int y, float cov, float, float) {
      canvas.Blend(x, y, yellow, cov * Clamp01(0.8f + 0.3f * mottle[(y & (size - 1)) * size + (x & (size - 1))]));
    });
  }
  const float hx = rng.Uniform(0, size), hy = rng.Uniform(0, size), stripe = 16 * k;
  ForRect(hx, hy, hx + 160 * k, hy + 80 * k, [&](int x, int y, float cov, float px, float py) {
    const bool on = std::fmod(px - hx + py - hy, stripe) < stripe / 2;
    canvas.Blend(x, y, on ? yellow : Rgb{0.1f, 0.1f, 0.1f}, 0.9f * cov);
  });
  // Debris: pebbles blown onto the roof and dark leaf / dirt blots.
  for (int d = 0; d < static_cast<int>(700 * k * k); ++d) {
    DrawStone(&canvas, &rng, rng.Uniform(0, size), rng.Uniform(0, size), rng.Uniform(1.5, 4.0) * k,
              Rgb{0.7f, 0.67f, 0.62f} * rng.Uniform(0.7, 1.1));
  }
  Speckle(&canvas, &rng, static_cast<int>(700 * k * k), 1.2f * k, 3.5f * k, {0.1f, 0.09f, 0.07f},
          {0.38f, 0.28f, 0.18f}, 0.6f);
  Grain(&canvas, rng.Fork(), 0.05f);
  return canvas.ToTexture("roof_membrane");
}

Texture MakeConcreteTexture(uint64_t seed, int size) {
  CheckSize(size);
  const float k = size / 512.0f;
  Rng rng(HashCombine(seed, 0x636f6e63ULL));
  const Rgb base = Rgb{0.62f, 0.61f, 0.58f} * rng.Uniform(0.88, 1.08);
  const int panels = 2;  // formwork panels per side
  const float panel = static_cast<float>(size) / panels;
  float panel_shade[panels * panels];
  for (float& s : panel_shade) s = rng.Uniform(0.92, 1.08);
  const Field mottle = Fbm(rng.Fork(), size, 8, 8, 5);
  const Field streaks = Fbm(rng.Fork(), size, 48, 3, 3);  // vertical run-off
  Canvas canvas(size, base);
  ForEachTexel(size, [&](int x, int y, int i) {
    const float s = panel_shade[static_cast<int>(y / panel) * panels + static_cast<int>(x / panel)];
    canvas[i] = base * (s * (1 + 0.08f * mottle[i] + 0.05f * streaks[i]));
  });
  const int area = static_cast<int>(k * k);
  Speckle(&canvas, &rng, 5000 * area, 0.7f * k, 2.0f * k, base * 0.6f, base * 1.2f, 0.3f);
  for (int b = 0; b < 450 * area; ++b) {  // bug holes: dark air voids with a lit lower lip
    const float cx = rng.Uniform(0, size), cy = rng.Uniform(0, size), r = rng.Uniform(0.8, 3.0) * k;
    ForEllipse(cx + 0.35f * r, cy + 0.35f * r, r, r, 0, 1,
               [&](int x, int y, float cov, float, float) { canvas.Blend(x, y, kWhite, 0.4f * cov); });
    ForEllipse(cx, cy, r, 0.8f * r, rng.Uniform(0, kPi), 1,
               [&](int x, int y, float cov, float, float) { canvas.Blend(x, y, {0.16f, 0.15f, 0.14f}, 0.9f * cov); });
  }
  for (int j = 0; j < panels; ++j) {  // formwork joints: a dark groove beside a light fin
    const float p = j * panel;
    auto groove = [&](int x, int y, float cov, float, float) { canvas.Scale(x, y, 1 - 0.45f * cov); };
    auto fin = [&](int x, int y, float cov, float, float) { canvas.Blend(x, y, kWhite, 0.35f * cov); };
    ForRect(p, 0, p + 1.5f * k, size, groove);
    ForRect(p + 1.5f * k, 0, p + 2.5f * k, size, fin);
    ForRect(0, p, size, p + 1.5f * k, groove);
    ForRect(0, p + 1.5f * k, size, p + 2.5f * k, fin);
  }
  const Rgb rust{0.52f, 0.32f, 0.18f};
  for (int i = 0; i < 3 * panels; ++i) {  // tie holes: a cement plug in a dark hole
    for (int j = 0; j < 3 * panels; ++j) {
      const float cx = (i + 0.5f) * panel / 3, cy = (j + 0.5f) * panel / 3;
      if (rng.Uniform() < 0.4) {
        const float len = rng.Uniform(30, 90) * k;
        ForRect(cx - 2 * k, cy, cx + 2 * k, cy + len, [&](int x, int y, float cov, float, float py) {
          canvas.Blend(x, y, rust, 0.4f * cov * (1 - (py - cy) / len));
        });
      }
      ForEllipse(cx, cy, 6 * k, 6 * k, 0, 1,
                 [&](int x, int y, float cov, float, float) { canvas.Blend(x, y, base * 1.15f, cov); });
      ForEllipse(cx, cy, 3.5f * k, 3.5f * k, 0, 1,
                 [&](int x, int y, float cov, float, float) { canvas.Blend(x, y, {0.14f, 0.13f, 0.12f}, cov); });
    }
  }
  for (int c = static_cast<int>(rng.UniformInt(2, 4)); c > 0; --c) {
    DrawCrack(&canvas, &rng, rng.Uniform(0, size), rng.Uniform(0, size), rng.Uniform(0, 2 * kPi),
              static_cast<int>(rng.UniformInt(40, 120)), rng.Uniform(0.5, 0.9) * k,
              {0.2f, 0.19f, 0.18f});
  }
  Grain(&canvas, rng.Fork(), 0.07f);
  return canvas.ToTexture("concrete");
}

Texture MakeBrickTexture(uint64_t seed, int size) {
  CheckSize(size);
  const float k = size / 512.0f;
  Rng rng(HashCombine(seed, 0x627269636bULL));
  const int courses = 24, per_course = 8;  // stretcher bond, even course count wraps
  const float course_h = static_cast<float>(size) / courses;
  const float brick_l = static_cast<float>(size) / per_course, half_joint = 1.3f * k;
  const Rgb kBricks[3][2] = {{{0.58f, 0.26f, 0.18f}, {0.38f, 0.17f, 0.12f}},   // red
                             {{0.50f, 0.32f, 0.22f}, {0.30f, 0.19f, 0.14f}},   // brown
                             {{0.72f, 0.58f, 0.40f}, {0.48f, 0.36f, 0.25f}}};  // yellow stock
  const int style = Pick(rng.Uniform(), 3);
  const Rgb mortar = Rgb{0.66f, 0.64f, 0.6f} * rng.Uniform(0.6, 1.05);
  const uint64_t brick_seed = rng.Fork();
  const Field mottle = Fbm(rng.Fork(), size, 8, 8, 5);
  const Field soot = Fbm(rng.Fork(), size, 3, 2, 3);
  const Field runs = Fbm(rng.Fork(), size, 32, 2, 3);  // vertical soot run-off
  const Field bloom = Fbm(rng.Fork(), size, 6, 6, 4);  // efflorescence
  Canvas canvas(size, mortar);
  ForEachTexel(size, [&](int x, int y, int i) {
    const int course = static_cast<int>((y + 0.5f) / course_h);
    const float fy = y + 0.5f - course * course_h;
    const float xs = x + 0.5f + (course % 2) * brick_l / 2;
    const int col = static_cast<int>(std::floor(xs / brick_l));
    const float fx = xs - col * brick_l;
    const uint64_t id = HashCombine(brick_seed, course * per_course + col % per_course);
    auto unit = [&](int n) { return static_cast<float>(HashUniform(id, n)); };
    // Distance (texels) inside the brick's face, each edge jittered a little.
    const float d = std::min(std::min(fx - half_joint - 0.8f * unit(0), brick_l - half_joint - 0.8f * unit(1) - fx),
                             std::min(fy - half_joint - 0.6f * unit(2), course_h - half_joint - 0.6f * unit(3) - fy));
    const Rgb tone = Lerp(kBricks[style][0], kBricks[style][1], unit(4) < 0.12f ? 1.0f : unit(5) * 0.6f);
    float s = (0.8f + 0.4f * unit(6)) * (1 + 0.08f * mottle[i]) * (1 + 0.3f * (unit(7) - 0.5f) * (fx / brick_l - 0.5f));
    if (d < 1.2f) s *= fy < course_h / 2 ? 1.1f : 0.82f;  // lit top arris, shaded bottom
    const float under = fy < course_h / 2 ? 0.7f : 1.0f;  // joint shadowed by the brick above
    Rgb c = Lerp(mortar * (under * (1 + 0.1f * mottle[i])), tone * s, Clamp01(d + 0.5f));
    c = c * (1 - 0.45f * SmoothStep(0.6f, 2.2f, soot[i] + 0.7f * runs[i]));
    canvas[i] = Lerp(c, {0.86f, 0.85f, 0.8f}, 0.35f * SmoothStep(1.3f, 2.3f, bloom[i]));
  });
  for (int c = 0; c < static_cast<int>(60 * k * k); ++c) {  // chipped brick corners
    const int course = static_cast<int>(rng.UniformInt(0, courses - 1));
    const float cx = (rng.UniformInt(0, per_course - 1) - (course % 2) * 0.5f) * brick_l;
    const float cy = (course + (rng.Uniform() < 0.5 ? 0 : 1)) * course_h, r = rng.Uniform(2, 4) * k;
    ForEllipse(cx, cy, r, 0.7f * r, rng.Uniform(0, kPi), 1,
               [&](int x, int y, float cov, float, float) { canvas.Blend(x, y, mortar * 0.6f, cov); });
  }
  Speckle(&canvas, &rng, static_cast<int>(1500 * k * k), 0.6f * k, 1.3f * k, {0.15f, 0.1f, 0.08f},
          {0.75f, 0.7f, 0.62f}, 0.4f);
  Grain(&canvas, rng.Fork(), 0.07f);
  return canvas.ToTexture("brick");
}

Texture MakeFacadeTexture(uint64_t seed, int size) {
  CheckSize(size);
  const float k = size / 1024.0f;
  Rng rng(HashCombine(seed, 0x666163616465ULL));
  const int kFloors[] = {6, 8, 8, 10, 12}, kBays[] = {6, 8, 10, 12, 16};
  const int floors = kFloors[Pick(rng.Uniform(), 5)], bays = kBays[Pick(rng.Uniform(), 5)];
  const float floor_h = static_cast<float>(size) / floors, bay_w = static_cast<float>(size) / bays;
  const Rgb kWalls[] = {{0.78f, 0.74f, 0.66f}, {0.6f, 0.6f, 0.58f},  {0.55f, 0.33f, 0.26f},
                        {0.85f, 0.85f, 0.82f}, {0.45f, 0.5f, 0.55f}, {0.7f, 0.6f, 0.45f}};
  const Rgb kGlass[] = {{0.12f, 0.17f, 0.24f}, {0.14f, 0.22f, 0.2f}, {0.16f, 0.17f, 0.18f},
                        {0.22f, 0.18f, 0.14f}};
  const Rgb wall = kWalls[Pick(rng.Uniform(), 6)], glass = kGlass[Pick(rng.Uniform(), 4)];
  const Rgb frame = rng.Uniform() < 0.5 ? Rgb{0.2f, 0.2f, 0.21f} : Rgb{0.82f, 0.82f, 0.8f};
  // Window opening in floor / bay fractions: punched, ribbon or curtain wall.
  const double style = rng.Uniform();
  const float win_w = style < 0.6 ? rng.Uniform(0.45, 0.72) : style < 0.8 ? 0.96f : 0.9f;
  const float win_top = style < 0.8 ? 0.22f : 0.06f;
  const float win_h = style < 0.6 ? rng.Uniform(0.45, 0.62) : style < 0.8 ? 0.46f : 0.7f;
  const int panes = static_cast<int>(rng.UniformInt(1, 3));
  const float frame_w = 2.5f * k;
  const float reflectivity = rng.Uniform(0.25, 0.6);
  struct Pane {
    float state, amount, shade;  // what is behind it, how far drawn, reflection tilt
  };
  std::vector<Pane> pane_of(floors * bays * panes);
  for (Pane& p : pane_of) p = {float(rng.Uniform()), float(rng.Uniform()), float(rng.Uniform(0.8, 1.2))};
  const Field sky = Fbm(rng.Fork(), size, 3, 2, 4);  // clouds reflected across the glass
  const Field mottle = Fbm(rng.Fork(), size, 8, 8, 4);
  Canvas canvas(size, wall);
  ForEachTexel(size, [&](int x, int y, int i) {
    const int fl = static_cast<int>(y / floor_h), bay = static_cast<int>(x / bay_w);
    const float fx = (x + 0.5f) / bay_w - bay, fy = (y + 0.5f) / floor_h - fl;
    const float wx = (fx - (1 - win_w) / 2) / win_w, wy = (fy - win_top) / win_h;  // in window
    const float inside = std::min(std::min(wx, 1 - wx) * win_w * bay_w, std::min(wy, 1 - wy) * win_h * floor_h);
    // Wall: slab band at the floor line, a lit sill and a dirt streak below each window.
    float s = (1 + 0.06f * mottle[i]) * (fy > 0.92f ? 0.8f : 1.0f);
    const bool under_win = wx > -0.05f && wx < 1.05f && wy > 1;
    const float below = (wy - 1) * win_h * floor_h;  // texels under the window
    if (under_win) s *= below < 3 * k ? 1.18f : below < 5 * k ? 0.7f : 1 - 0.15f * Clamp01(1 - below / (40 * k));
    Rgb c = wall * s;
    if (inside > -0.5f) {
      const int pane = std::min(panes - 1, static_cast<int>(wx * panes));
      const float pane_x = (wx * panes - pane) * win_w * bay_w / panes;
      const Pane& p = pane_of[(fl * bays + bay) * panes + pane];
      const float reflect = reflectivity * p.shade * (0.6f + 0.3f * sky[i] + 0.4f * (1 - wy));
      Rgb g = Lerp(glass, Rgb{0.62f, 0.68f, 0.76f}, Clamp01(reflect));  // sky reflected
      if (p.state < 0.12f) {  // lit room
        g = Rgb{0.8f, 0.68f, 0.45f} * (0.7f + 0.3f * p.amount);
      } else if (p.state < 0.35f && wy < p.amount) {  // curtain with folds
        g = Rgb{0.72f, 0.68f, 0.6f} * (0.85f + 0.15f * std::sin(x * 1.3f / k));
      } else if (p.state < 0.5f && wy < p.amount) {  // blinds
        g = Rgb{0.62f, 0.63f, 0.62f} * ((static_cast<int>(y / (2 * k)) & 1) ? 0.75f : 1.0f);
      }
      const bool on_frame = inside < frame_w || pane_x < frame_w / 2 || pane_x > win_w * bay_w / panes - frame_w / 2;
      c = Lerp(c, on_frame ? frame : g, Clamp01(inside + 0.5f));
    }
    canvas[i] = c;
  });
  for (int fl = 0; fl < floors; ++fl) {  // AC units hung beside some windows
    for (int bay = 0; bay < bays; ++bay) {
      if (rng.Uniform() > 0.2) continue;
      const float x0 = (bay + 0.5f + win_w / 2) * bay_w - 0.1f * bay_w;
      const float y0 = (fl + win_top + win_h * 0.6f) * floor_h, w = 0.3f * bay_w, h = 0.16f * floor_h;
      ForRect(x0 + 2 * k, y0 + 3 * k, x0 + w + 2 * k, y0 + h + 3 * k,
              [&](int x, int y, float cov, float, float) { canvas.Scale(x, y, 1 - 0.4f * cov); });
      ForRect(x0, y0, x0 + w, y0 + h, [&](int x, int y, float cov, float px, float py) {
        const bool fin = std::fmod(py - y0, 3 * k) < 1.2f * k && px > x0 + 0.5f * w;
        canvas.Blend(x, y, Rgb{0.8f, 0.8f, 0.78f} * (fin ? 0.7f : 1.0f), cov);
      });
      ForEllipse(x0 + 0.27f * w, y0 + h / 2, 0.35f * h, 0.35f * h, 0, 1,
                 [&](int x, int y, float cov, float, float) { canvas.Blend(x, y, {0.25f, 0.25f, 0.25f}, cov); });
    }
  }
  const Rgb kSigns[] = {{0.75f, 0.1f, 0.1f}, {0.1f, 0.25f, 0.6f}, {0.95f, 0.95f, 0.92f}, {0.1f, 0.45f, 0.2f}};
  for (int n = static_cast<int>(rng.UniformInt(1, 3)); n > 0; --n) {  // shop and company signs
    const float x0 = static_cast<int>(rng.UniformInt(0, bays - 1)) * bay_w + 0.1f * bay_w;
    const float y0 = (static_cast<int>(rng.UniformInt(0, floors - 1)) + 0.02f) * floor_h;
    const float w = rng.UniformInt(2, 4) * bay_w - 0.2f * bay_w, h = 0.17f * floor_h;
    const Rgb back = kSigns[Pick(rng.Uniform(), 4)];
    const Rgb ink = back.r + back.g > 1.5f ? Rgb{0.1f, 0.1f, 0.12f} : Rgb{0.95f, 0.95f, 0.9f};
    ForRect(x0, y0, x0 + w, y0 + h, [&](int x, int y, float cov, float, float) { canvas.Blend(x, y, back, cov); });
    for (float lx = x0 + 0.3f * h; lx < x0 + w - 0.6f * h;) {  // letters as blocks
      const float lw = rng.Uniform(0.3, 0.8) * 0.6f * h;
      ForRect(lx, y0 + 0.2f * h, lx + lw, y0 + 0.8f * h,
              [&](int x, int y, float cov, float, float) { canvas.Blend(x, y, ink, cov); });
      lx += lw + rng.Uniform(0.15, 0.6) * h;
    }
  }
  Grain(&canvas, rng.Fork(), 0.04f);
  return canvas.ToTexture("facade");
}

Texture MakeGrassTexture(uint64_t seed, int size) {
  CheckSize(size);
  const float k = size / 1024.0f;
  Rng rng(HashCombine(seed, 0x6772617373ULL));
  const Rgb lush{0.24f, 0.37f, 0.13f}, dry{0.5f, 0.49f, 0.26f}, soil{0.44f, 0.35f, 0.25f};
  const Field dryness = Fbm(rng.Fork(), size, 6, 6, 5);
  const Field bare = Fbm(rng.Fork(), size, 4, 4, 6, 0.55f);
  const int tuft_cells = std::max(4, static_cast<int>(size / (16 * k)));
  const CellNoise tufts(rng.Fork(), tuft_cells);
  const uint64_t tuft_seed = rng.Fork();
  // Two wheel ruts wandering across the tile (wrapping in x and y).
  const float rut_y = rng.Uniform(0, size), gauge = 70 * k, rut_w = 7 * k;
  const float amp1 = rng.Uniform(10, 60) * k, amp2 = rng.Uniform(5, 20) * k;
  const float phase = rng.Uniform(0, 2 * kPi);
  std::vector<float> rut_centre(size);
  for (int x = 0; x < size; ++x) {
    const float t = 2 * kPi * (x + 0.5f) / size;
    rut_centre[x] = rut_y + amp1 * std::sin(t + phase) + amp2 * std::sin(2 * t);
  }
  auto rut_offset = [&](int x, float y) {  // texels below the first rut, wrapped
    const float off = std::fmod(y - rut_centre[x & (size - 1)] + 4.0f * size, static_cast<float>(size));
    return off > size / 2 ? off - size : off;
  };
  auto grass_at = [&](float x, float y) {
    return Lerp(lush, dry, SmoothStep(-1.0f, 1.5f, Sample(dryness, size, x, y)));
  };
  Canvas canvas(size, lush);
  ForEachTexel(size, [&](int x, int y, int i) {
    const CellNoise::Hit h = tufts.At((x + 0.5f) * tuft_cells / size, (y + 0.5f) * tuft_cells / size);
    const float jitter = static_cast<float>(HashUniform(tuft_seed, h.id)) - 0.5f;
    const Rgb grass = grass_at(x, y) * (1.15f - 0.9f * h.f1 * h.f1 + 0.3f * jitter);
    const Rgb clod = soil * ((0.95f + 0.3f * jitter) * (1.1f - 0.35f * h.f1));
    const float off = rut_offset(x, y), dist = std::min(std::fabs(off), std::fabs(off - gauge));
    const float rut = Clamp01(rut_w + 0.5f - dist) * Clamp01(0.75f + 0.5f * bare[i]);
    const float tread = (static_cast<int>((x + 0.5f * std::fabs(off)) / (3 * k)) & 1) ? 0.8f : 1.0f;
    const Rgb c = Lerp(grass, clod, SmoothStep(0.9f, 1.15f, bare[i] + 0.3f * jitter));
    canvas[i] = Lerp(c, clod * (0.75f * tread), rut);
  });
  // Blades, lighter or darker than the sward around them, except on bare soil.
  for (int b = 0; b < static_cast<int>(45000 * k * k); ++b) {
    const float x = rng.Uniform(0, size), y = rng.Uniform(0, size), a = rng.Uniform(0, 2 * kPi);
    const float len = rng.Uniform(4, 14) * k, shade = rng.Uniform() < 0.5 ? 0.45f : 1.55f;
    const float off = rut_offset(static_cast<int>(x), y);
    if (Sample(bare, size, x, y) > 1.0f || std::min(std::fabs(off), std::fabs(off - gauge)) < rut_w) continue;
    const Rgb c = grass_at(x, y) * (shade * rng.Uniform(0.85, 1.15));
    ForSegment(x, y, x + len * std::cos(a), y + len * std::sin(a), 0.45f * k,
               [&](int px, int py, float cov) { canvas.Blend(px, py, c, 0.75f * cov); });
  }
  for (int s = 0; s < static_cast<int>(400 * k * k); ++s) {
    DrawStone(&canvas, &rng, rng.Uniform(0, size), rng.Uniform(0, size), rng.Uniform(1.5, 5.0) * k,
              Rgb{0.68f, 0.66f, 0.62f} * rng.Uniform(0.8, 1.15));
  }
  Grain(&canvas, rng.Fork(), 0.06f);
  return canvas.ToTexture("grass");
}

Texture MakeGalvanisedSteelTexture(uint64_t seed, int size) {
  CheckSize(size);
  const float k = size / 256.0f;
  Rng rng(HashCombine(seed, 0x67616c76ULL));
  const int cells = 9;  // spangle crystals ~28 texels across at the default size
  const CellNoise spangle(rng.Fork(), cells);
  const uint64_t crystal_seed = rng.Fork();
  const Field patina = Fbm(rng.Fork(), size, 4, 4, 4);
  Canvas canvas(size, kWhite);
  ForEachTexel(size, [&](int x, int y, int i) {
    const CellNoise::Hit h = spangle.At((x + 0.5f) * cells / size, (y + 0.5f) * cells / size);
    const float a = 2 * kPi * HashUniform(crystal_seed, h.id, 1);
    const float v = (0.84f + 0.14f * HashUniform(crystal_seed, h.id, 0)) *
                        (1 - 0.05f * SmoothStep(0.06f, 0.0f, h.f2 - h.f1)) +
                    0.06f * (h.dx * std::cos(a) + h.dy * std::sin(a));  // crystal sheen
    canvas[i] = Rgb{v, v, 1.01f * v} * (1 + 0.03f * patina[i]);
  });
  const Rgb rust{0.6f, 0.36f, 0.2f};
  for (int r = static_cast<int>(rng.UniformInt(5, 10)); r > 0; --r) {
    const float cx = rng.Uniform(0, size), cy = rng.Uniform(0, size), rad = rng.Uniform(1.5, 4.5) * k;
    if (rng.Uniform() < 0.4) {  // rust run-off below the spot
      const float len = rng.Uniform(8, 30) * k;
      ForRect(cx - 0.4f * rad, cy, cx + 0.4f * rad, cy + len, [&](int x, int y, float cov, float, float py) {
        canvas.Blend(x, y, rust, 0.5f * cov * (1 - (py - cy) / len));
      });
    }
    ForEllipse(cx, cy, rad, rad * rng.Uniform(0.6, 1.0), rng.Uniform(0, kPi), 1.5f,
               [&](int x, int y, float cov, float, float) { canvas.Blend(x, y, rust, 0.8f * cov); });
  }
  for (int b = static_cast<int>(rng.UniformInt(4, 8)); b > 0; --b) {  // bolt heads
    const float cx = rng.Uniform(0, size), cy = rng.Uniform(0, size);
    ForEllipse(cx, cy, 3 * k, 3 * k, 0, 1,
               [&](int x, int y, float cov, float, float) { canvas.Blend(x, y, {0.3f, 0.3f, 0.31f}, cov); });
    ForEllipse(cx - k, cy - k, k, k, 0, 1,
               [&](int x, int y, float cov, float, float) { canvas.Blend(x, y, {0.9f, 0.9f, 0.9f}, cov); });
  }
  Grain(&canvas, rng.Fork(), 0.02f);
  return canvas.ToTexture("galvanised_steel");
}

Texture MakeGlazeTexture(uint64_t seed, int size) {
  CheckSize(size);
  const float k = size / 256.0f;
  Rng rng(HashCombine(seed, 0x676c617a65ULL));
  const Field mottle = Fbm(rng.Fork(), size, 3, 3, 4);
  const Field fine = Fbm(rng.Fork(), size, 24, 24, 2);
  Canvas canvas(size, kWhite);
  ForEachTexel(size, [&](int, int, int i) {
    canvas[i] = Rgb{0.97f, 0.96f, 0.94f} * (1 + 0.025f * mottle[i] + 0.01f * fine[i]);
  });
  Speckle(&canvas, &rng, static_cast<int>(rng.UniformInt(6, 12)), 0.7f * k, 1.5f * k,
          {0.78f, 0.76f, 0.72f}, {0.8f, 0.79f, 0.76f}, 0.3f);
  Grain(&canvas, rng.Fork(), 0.01f);
  return canvas.ToTexture("glaze");
}

namespace {

// Each texture kind's name and its generator at the default size.
using Maker = Texture (*)(uint64_t);
const std::vector<std::pair<std::string, Maker>>& Makers() {
  static const std::vector<std::pair<std::string, Maker>> kMakers = {
      {"gravel", [](uint64_t s) { return MakeGravelTexture(s); }},
      {"roof_membrane", [](uint64_t s) { return MakeRoofMembraneTexture(s); }},
      {"concrete", [](uint64_t s) { return MakeConcreteTexture(s); }},
      {"brick", [](uint64_t s) { return MakeBrickTexture(s); }},
      {"facade", [](uint64_t s) { return MakeFacadeTexture(s); }},
      {"grass", [](uint64_t s) { return MakeGrassTexture(s); }},
      {"galvanised_steel", [](uint64_t s) { return MakeGalvanisedSteelTexture(s); }},
      {"glaze", [](uint64_t s) { return MakeGlazeTexture(s); }}};
  return kMakers;
}

}  // namespace

Texture MakeTextureByName(const std::string& name, uint64_t seed) {
  for (const auto& [kind, make] : Makers()) {
    if (name == kind) return make(seed);
  }
  std::string valid;
  for (const std::string& n : TextureNames()) valid += (valid.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown texture \"" + name + "\"; valid names: " + valid);
}

const std::vector<std::string>& TextureNames() {
  static const std::vector<std::string> kNames = [] {
    std::vector<std::string> names;
    for (const auto& entry : Makers()) names.push_back(entry.first);
    return names;
  }();
  return kNames;
}

}  // namespace ptisim::sim
