#include "sim/scene/texture_paint.h"

#include <utility>

namespace ptisim::sim::paint {

using slam::HashUniform;
using slam::Rng;

// The canvas holds the texture's own bytes: floats would quadruple the memory
// touched, and first-touch page faults cost more than the drawing.
Canvas::Canvas(int size, Rgb fill)
    : size_(size), mask_(size - 1), srgb_(static_cast<size_t>(size) * size * 3) {
  for (size_t i = 0; i < srgb_.size() / 3; ++i) Set(i, fill);
}

// E.g. so that no joint or slab line runs along the tile's edge.
void Canvas::Roll(int dx, int dy) {
  const size_t row = static_cast<size_t>(size_) * 3;
  std::rotate(srgb_.begin(), srgb_.end() - (dy & mask_) * row, srgb_.end());
  for (auto it = srgb_.begin(); it != srgb_.end(); it += row) {
    std::rotate(it, it + row - (dx & mask_) * 3, it + row);
  }
}

Texture Canvas::ToTexture(const char* name) {
  Texture t;
  t.name = name;
  t.width = t.height = size_;
  t.srgb = std::move(srgb_);
  t.BuildMips();
  return t;
}

namespace {

// Lattice cell and smoothstep weight of each sample along one axis, `cells`
// lattice cells across `n` samples, wrapping.
void LatticeAxis(int n, int cells, std::vector<int>* i0, std::vector<int>* i1,
                 std::vector<float>* t) {
  for (int x = 0; x < n; ++x) {
    const float f = (x + 0.5f) * cells / n - 0.5f;
    const int c = static_cast<int>(std::floor(f));
    const float w = f - c;
    (*i0)[x] = (c + cells) % cells;
    (*i1)[x] = (c + 1 + cells) % cells;
    (*t)[x] = w * w * (3.0f - 2.0f * w);
  }
}

}  // namespace

// Tileable fractal value noise over a size x size tile: `octaves` layers, the
// first with cells_x by cells_y lattice cells across the tile, each next one
// twice as fine and `gain` times as strong. Standardised to mean 0, standard
// deviation 1; stored with at least 4 samples across the finest cell.
Field Fbm(uint64_t seed, int size, int cells_x, int cells_y, int octaves, float gain) {
  int n = 16;
  while (n < size && n < 4 * (std::max(cells_x, cells_y) << (octaves - 1))) n *= 2;
  Field out(size, n);
  std::vector<int> x0(n), x1(n), y0(n), y1(n);
  std::vector<float> tx(n), ty(n), lattice, rows;
  float amp = 1.0f;
  for (int o = 0; o < octaves; ++o, amp *= gain) {
    const int lx = std::min(cells_x << o, n), ly = std::min(cells_y << o, n);
    LatticeAxis(n, lx, &x0, &x1, &tx);
    LatticeAxis(n, ly, &y0, &y1, &ty);
    // Separable: each lattice row interpolated along x once, then rows blended.
    lattice.resize(lx);
    rows.resize(static_cast<size_t>(ly) * n);
    for (int j = 0; j < ly; ++j) {
      for (int i = 0; i < lx; ++i) lattice[i] = HashUniform(seed, o, i, j);
      float* row = &rows[static_cast<size_t>(j) * n];
      for (int x = 0; x < n; ++x) {
        row[x] = lattice[x0[x]] + (lattice[x1[x]] - lattice[x0[x]]) * tx[x];
      }
    }
    for (int y = 0; y < n; ++y) {
      const float* a = &rows[static_cast<size_t>(y0[y]) * n];
      const float* b = &rows[static_cast<size_t>(y1[y]) * n];
      float* dst = out.row(y);
      for (int x = 0; x < n; ++x) dst[x] += amp * (a[x] + (b[x] - a[x]) * ty[y]);
    }
  }
  std::vector<float>& v = out.values();
  double sum = 0.0, sum2 = 0.0;
  for (float f : v) sum += f, sum2 += static_cast<double>(f) * f;
  const double mean = sum / v.size();
  const double sigma = std::sqrt(std::max(1e-12, sum2 / v.size() - mean * mean));
  for (float& f : v) f = static_cast<float>((f - mean) / sigma);
  return out;
}

CellNoise::CellNoise(uint64_t seed, int cells)
    : cells_(cells), px_(cells * cells), py_(cells * cells), value_(2 * cells * cells) {
  for (int i = 0; i < cells * cells; ++i) {
    px_[i] = HashUniform(seed, i, 0);
    py_[i] = HashUniform(seed, i, 1);
    value_[2 * i] = HashUniform(seed, i, 2);
    value_[2 * i + 1] = HashUniform(seed, i, 3);
  }
}

void FillRect(Canvas* canvas, float x0, float y0, float x1, float y1, Rgb c,
              float alpha) {
  ForRect(x0, y0, x1, y1, [&](int x, int y, float cov, float, float) {
    canvas->Blend(x, y, c, alpha * cov);
  });
}

void ScaleRect(Canvas* canvas, float x0, float y0, float x1, float y1, float s) {
  ForRect(x0, y0, x1, y1, [&](int x, int y, float cov, float, float) {
    canvas->Scale(x, y, 1.0f + (s - 1.0f) * cov);
  });
}

void FillDisc(Canvas* canvas, float cx, float cy, float r, Rgb c, float alpha,
              float soft) {
  ForEllipse(cx, cy, r, r, 0.0f, soft, [&](int x, int y, float cov, float, float) {
    canvas->Blend(x, y, c, alpha * cov);
  });
}

void DrawRunoff(Canvas* canvas, float cx, float y0, float half_width, float len, Rgb c,
                float alpha) {
  ForRect(cx - half_width, y0, cx + half_width, y0 + len,
          [&](int x, int y, float cov, float, float py) {
            canvas->Blend(x, y, c, alpha * cov * (1 - (py - y0) / len));
          });
}

void Grain(Canvas* canvas, uint64_t seed, float amount) {
  const size_t texels = static_cast<size_t>(canvas->size()) * canvas->size();
  for (size_t i = 0; i < texels; i += 4) {  // one hash gives 16 bits for each of 4 texels
    const uint64_t h = slam::Mix64(seed + i);
    for (size_t j = 0; j < 4; ++j) {
      const float u = ((h >> (16 * j)) & 0xffff) * (2.0f / 65536.0f) - 1.0f;
      canvas->Set(i + j, canvas->Get(i + j) * (1.0f + amount * u));
    }
  }
}

void Speckle(Canvas* canvas, Rng* rng, int count, float r_min, float r_max, Rgb dark,
             Rgb light, float alpha_min) {
  for (int i = 0; i < count; ++i) {
    const float cx = rng->Uniform(0, canvas->size()),
                cy = rng->Uniform(0, canvas->size());
    const float r = rng->Uniform(r_min, r_max), a = rng->Uniform(alpha_min, 1.0);
    const Rgb c = rng->Uniform() < 0.5 ? dark : light;
    ForEllipse(
        cx, cy, r, r * rng->Uniform(0.6, 1.0), rng->Uniform(0, kPiF), 1.0f,
        [&](int x, int y, float cov, float, float) { canvas->Blend(x, y, c, a * cov); });
  }
}

// Draws one stone seen from above and lit from the upper left: a convex
// faceted rock (crushed ballast) or a rounded pebble, with a contact shadow.
void DrawStone(Canvas* canvas, Rng* rng, float cx, float cy, float radius, Rgb color) {
  const float rx = radius, ry = radius * rng->Uniform(0.6, 1.0),
              angle = rng->Uniform(0, kPiF);
  if (radius > 2.5f) {
    ForEllipse(cx + 0.3f * rx, cy + 0.35f * rx, 1.1f * rx, 1.1f * ry, angle,
               0.4f * rx + 1, [&](int x, int y, float cov, float, float) {
                 canvas->Scale(x, y, 1 - 0.5f * cov);
               });
  }
  const int facets = rng->Uniform() < 0.7 ? static_cast<int>(rng->UniformInt(5, 8)) : 0;
  float nx[8], ny[8];  // outward facet normals in ellipse coordinates
  const float phase = rng->Uniform(0, 2 * kPiF);
  for (int f = 0; f < facets; ++f) {
    const float a = phase + 2 * kPiF * f / facets + rng->Uniform(-0.3, 0.3);
    nx[f] = std::cos(a), ny[f] = std::sin(a);
  }
  const float tilt = rng->Uniform(0.45, 0.8), top = rng->Uniform(0.3, 0.6);
  const float c = std::cos(angle), s = std::sin(angle), d_max = 1.0f + 0.5f / ry;
  // Light from the upper left, (-0.5, -0.6, 0.62) in texture space, turned
  // into the stone's ellipse frame.
  const float lu = -0.5f * c - 0.6f * s, lv = 0.5f * s - 0.6f * c, lz = 0.62f;
  auto lit = [&](float nu, float nv, float nz) {
    return 0.4f + 0.75f * std::max(0.0f, nu * lu + nv * lv + nz * lz);
  };
  float facet_lit[8];
  const float side_z = std::sqrt(1 - tilt * tilt), top_lit = lit(0, 0, 1);
  for (int f = 0; f < facets; ++f) facet_lit[f] = lit(tilt * nx[f], tilt * ny[f], side_z);
  ForBox(cx - rx - 1, cy - rx - 1, cx + rx + 1, cy + rx + 1,
         [&](int x, int y, float px, float py) {
           const float u = (c * (px - cx) + s * (py - cy)) / rx;
           const float v = (-s * (px - cx) + c * (py - cy)) / ry;
           float d, shade;    // d: rim distance, 1 on the rim
           if (facets > 0) {  // the facet plane furthest out bounds the rock
             int best = 0;
             d = u * nx[0] + v * ny[0];
             for (int f = 1; f < facets; ++f) {
               const float proj = u * nx[f] + v * ny[f];
               if (proj > d) d = proj, best = f;
             }
             if (d >= d_max) return;
             shade = d < top ? top_lit : facet_lit[best];
           } else {  // a dome
             const float q2 = u * u + v * v;
             if (q2 >= d_max * d_max) return;
             d = std::sqrt(q2);
             shade = lit(u, v, std::sqrt(std::max(0.0f, 1.0f - q2)));
           }
           shade *= 0.7f + 0.3f * SmoothStep(1.0f, 0.7f, d);  // darker towards the rim
           canvas->Blend(x, y, color * shade, Clamp01(0.5f - (d - 1.0f) * ry));
         });
}

void DrawCrack(Canvas* canvas, Rng* rng, float x, float y, float heading, int steps,
               float half_width, Rgb color) {
  for (int i = 0; i < steps; ++i) {
    heading += rng->Normal(0.0, 0.25);
    const float len = rng->Uniform(2.5, 5.0);
    const float nx = x + len * std::cos(heading), ny = y + len * std::sin(heading);
    ForSegment(x, y, nx, ny, half_width, [&](int px, int py, float cov) {
      canvas->Blend(px, py, color, 0.85f * cov);
    });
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
  ScaleRect(canvas, x0, y0, x1, y1, 1.05f);
  if (x1 - x0 > y1 - y0) {
    FillRect(canvas, x0, y1 - 1.2f * k, x1, y1, kWhite, 0.35f);
    ScaleRect(canvas, x0, y1, x1, y1 + 1.6f * k, 0.6f);
  } else {
    FillRect(canvas, x1 - 1.2f * k, y0, x1, y1, kWhite, 0.35f);
    ScaleRect(canvas, x1, y0, x1 + 1.6f * k, y1, 0.6f);
  }
}

// A roof drain seen from above: a stained sump, a metal ring and a dark bowl
// under a grate of radial and ring slots.
void DrawDrain(Canvas* canvas, float cx, float cy, float r) {
  ForEllipse(cx, cy, 3 * r, 3 * r, 0, 2 * r, [&](int x, int y, float cov, float, float) {
    canvas->Scale(x, y, 1.0f - 0.3f * cov);
  });
  FillDisc(canvas, cx, cy, 1.4f * r, {0.66f, 0.66f, 0.63f});
  ForEllipse(cx, cy, r, r, 0, 1, [&](int x, int y, float cov, float u, float v) {
    const float q = std::sqrt(u * u + v * v);
    const float spoke = std::fmod(std::atan2(v, u) * 8 / kPiF + 16.0f, 2.0f);
    const bool slot = (q > 0.62f && spoke < 0.9f) || (q > 0.3f && q < 0.45f) || q < 0.12f;
    canvas->Blend(x, y, slot ? Rgb{0.05f, 0.05f, 0.05f} : Rgb{0.42f, 0.42f, 0.4f}, cov);
  });
}

}  // namespace ptisim::sim::paint
