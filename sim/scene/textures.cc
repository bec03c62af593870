#include "sim/scene/textures.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "sim/scene/texture_paint.h"
#include "slam/core/check.h"
#include "slam/core/random.h"

namespace ptisim::sim {
namespace {

using paint::Canvas;
using paint::CellNoise;
using paint::Clamp01;
using paint::DrawCrack;
using paint::DrawDrain;
using paint::DrawLap;
using paint::DrawRunoff;
using paint::DrawStone;
using paint::Fbm;
using paint::Field;
using paint::FillDisc;
using paint::FillRect;
using paint::ForEachTexel;
using paint::ForEllipse;
using paint::ForRect;
using paint::ForSegment;
using paint::Grain;
using paint::kWhite;
using paint::Lerp;
using paint::Rgb;
using paint::ScaleRect;
using paint::SmoothStep;
using paint::Speckle;
using slam::HashCombine;
using slam::Rng;

// Picks one of `n` entries from a uniform draw in [0, 1).
int Pick(double u, int n) { return std::min(n - 1, static_cast<int>(u * n)); }

void CheckSize(int size) {
  PTISIM_CHECK(size >= 64 && (size & (size - 1)) == 0) << "texture size " << size;
}

// Membrane sheets: one roll every `roll_w` texels down the tile, each lapped
// over the one above with a row of fasteners, and cut by 1-2 roll-end laps.
void DrawRoofSheets(Canvas* canvas, Rng* rng, int rolls, float k) {
  const int size = canvas->size(),
            fasteners = static_cast<int>(std::lround(size / (36 * k)));
  const float roll_w = static_cast<float>(size) / rolls, lap = 10 * k;
  for (int r = 0; r < rolls; ++r) {
    const float y = r * roll_w;
    DrawLap(canvas, 0, y, size, y + lap, k);
    for (int f = 0; f < fasteners; ++f) {
      const float fx = f * static_cast<float>(size) / fasteners;
      FillDisc(canvas, fx, y + lap / 2, 3 * k, {0.2f, 0.2f, 0.2f});
      FillDisc(canvas, fx, y + lap / 2, 2 * k, {0.78f, 0.78f, 0.76f});
    }
    for (int e = static_cast<int>(rng->UniformInt(1, 2)); e > 0; --e) {
      const float x = rng->Uniform(0, size);
      DrawLap(canvas, x, y + lap, x + lap, y + roll_w, k);
    }
  }
}

// A row of square walkway pads across the tile at height y, with knobbly tops
// and drop shadows.
void DrawWalkwayPads(Canvas* canvas, Rng* rng, float y, float k) {
  const int size = canvas->size(), pads = std::max(1, static_cast<int>(size / (60 * k)));
  const float pitch = static_cast<float>(size) / pads, side = 0.8f * pitch, knob = 8 * k;
  for (int p = 0; p < pads; ++p) {
    const float x0 = p * pitch, shade = rng->Uniform(0.9, 1.1);
    ScaleRect(canvas, x0 + 2 * k, y + 2 * k, x0 + side + 2 * k, y + side + 2 * k, 0.55f);
    ForRect(
        x0, y, x0 + side, y + side, [&](int x, int yy, float cov, float px, float py) {
          const bool on_knob = std::fmod(px - x0, knob) < 0.4f * knob &&
                               std::fmod(py - y, knob) < 0.4f * knob;
          canvas->Blend(x, yy,
                        Rgb{0.6f, 0.59f, 0.56f} * (shade * (on_knob ? 0.8f : 1.0f)), cov);
        });
  }
}

// A pipe run across the whole tile at height y: dark rubber support blocks
// every ~70 texels under a round pipe, each casting a shadow.
void DrawPipeRun(Canvas* canvas, float y, float k) {
  const int size = canvas->size(),
            blocks = std::max(1, static_cast<int>(size / (70 * k)));
  const float pitch = static_cast<float>(size) / blocks, r = 4 * k;
  for (int b = 0; b < blocks; ++b) {
    const float x = b * pitch;
    ScaleRect(canvas, x + 2 * k, y - 8 * k, x + 14 * k, y + 12 * k, 0.6f);
    FillRect(canvas, x, y - 10 * k, x + 12 * k, y + 10 * k, {0.14f, 0.14f, 0.15f});
  }
  ScaleRect(canvas, 0, y + r, size, y + r + 4 * k, 0.6f);
  ForRect(0, y - r, size, y + r, [&](int x, int yy, float cov, float, float py) {
    const float t = (py - y) / r;  // -1 top .. 1 bottom of the pipe
    canvas->Blend(x, yy, Rgb{0.72f, 0.72f, 0.7f} * (1.05f - 0.45f * t * std::fabs(t)),
                  cov);
  });
}

// Painted markings: two worn yellow walkway lines down the whole tile and a
// hatched yellow / black keep-out zone.
void DrawRoofMarkings(Canvas* canvas, Rng* rng, const Field& wear, float k) {
  const int size = canvas->size();
  const Rgb yellow{0.85f, 0.72f, 0.15f};
  const float line_x = rng->Uniform(0, size);
  for (float x0 : {line_x, line_x + 80 * k}) {
    ForRect(x0, 0, x0 + 4 * k, size, [&](int x, int y, float cov, float px, float py) {
      canvas->Blend(x, y, yellow, cov * Clamp01(0.8f + 0.3f * wear.At(px, py)));
    });
  }
  const float hx = rng->Uniform(0, size), hy = rng->Uniform(0, size), stripe = 16 * k;
  ForRect(hx, hy, hx + 160 * k, hy + 80 * k,
          [&](int x, int y, float cov, float px, float py) {
            const bool on = std::fmod(px - hx + py - hy, stripe) < stripe / 2;
            canvas->Blend(x, y, on ? yellow : Rgb{0.1f, 0.1f, 0.1f}, 0.9f * cov);
          });
}

// Where a facade's windows are: floors and bays per tile, and the window
// opening as fractions of a bay (width) and a floor (top, height).
struct FacadeLayout {
  int floors, bays, panes;
  float floor_h, bay_w;  // texels
  float win_w, win_top, win_h;
};

// Punched windows (60 %), ribbon windows (20 %) or a curtain wall (20 %).
FacadeLayout RandomFacadeLayout(Rng* rng, int size) {
  const int kFloors[] = {6, 8, 8, 10, 12}, kBays[] = {6, 8, 10, 12, 16};
  FacadeLayout f;
  f.floors = kFloors[Pick(rng->Uniform(), 5)];
  f.bays = kBays[Pick(rng->Uniform(), 5)];
  f.panes = static_cast<int>(rng->UniformInt(1, 3));
  f.floor_h = static_cast<float>(size) / f.floors;
  f.bay_w = static_cast<float>(size) / f.bays;
  const double style = rng->Uniform();
  f.win_w = style < 0.6 ? rng->Uniform(0.45, 0.72) : style < 0.8 ? 0.96f : 0.9f;
  f.win_top = style < 0.8 ? 0.22f : 0.06f;
  f.win_h = style < 0.6 ? rng->Uniform(0.45, 0.62) : style < 0.8 ? 0.46f : 0.7f;
  return f;
}

// One window pane: what is behind it, how far a curtain or blind is drawn and
// how strongly its (slightly tilted) glass reflects the sky.
struct Pane {
  float state, drawn, tilt;
};

// The colour of a pane at height wy (0 top .. 1 bottom of the window).
Rgb PaneColor(const Pane& p, Rgb glass, float reflect, float wy, int x, int y, float k) {
  if (p.state < 0.12f) return Rgb{0.8f, 0.68f, 0.45f} * (0.7f + 0.3f * p.drawn);  // lit
  if (p.state < 0.35f && wy < p.drawn) {  // a curtain with folds
    return Rgb{0.72f, 0.68f, 0.6f} * (0.85f + 0.15f * std::sin(x * 1.3f / k));
  }
  if (p.state < 0.5f && wy < p.drawn) {  // blinds
    return Rgb{0.62f, 0.63f, 0.62f} *
           ((static_cast<int>(y / (2 * k)) & 1) ? 0.75f : 1.0f);
  }
  return Lerp(glass, Rgb{0.62f, 0.68f, 0.76f}, Clamp01(reflect * p.tilt));
}

// Outdoor AC units under some windows where the wall leaves room, else beside
// them in the pier; none when neither fits.
void DrawAcUnits(Canvas* canvas, Rng* rng, const FacadeLayout& f, float k) {
  const float w = 0.28f * f.bay_w, h = 0.16f * f.floor_h;
  const bool below = 0.92f - f.win_top - f.win_h > 0.2f;
  if (!below && (1 - f.win_w) * f.bay_w < w + 6 * k) return;
  for (int fl = 0; fl < f.floors; ++fl) {
    for (int bay = 0; bay < f.bays; ++bay) {
      if (rng->Uniform() > 0.2) continue;
      const float x0 = below ? (bay + 0.5f + rng->Uniform(-0.4, 0.1) * f.win_w) * f.bay_w
                             : (bay + 0.5f + f.win_w / 2) * f.bay_w + 3 * k;
      const float y0 = (fl + f.win_top + f.win_h + (below ? 0.03f : -0.18f)) * f.floor_h;
      ScaleRect(canvas, x0 + 2 * k, y0 + 3 * k, x0 + w + 2 * k, y0 + h + 3 * k, 0.6f);
      ForRect(x0, y0, x0 + w, y0 + h, [&](int x, int y, float cov, float px, float py) {
        const bool fin = std::fmod(py - y0, 3 * k) < 1.2f * k && px > x0 + 0.5f * w;
        canvas->Blend(x, y, Rgb{0.8f, 0.8f, 0.78f} * (fin ? 0.7f : 1.0f), cov);
      });
      FillDisc(canvas, x0 + 0.27f * w, y0 + h / 2, 0.35f * h, {0.25f, 0.25f, 0.25f});
    }
  }
}

// 1-3 shop or company signs over 2-4 bays, with block letters.
void DrawSigns(Canvas* canvas, Rng* rng, const FacadeLayout& f) {
  const Rgb kBoards[] = {{0.75f, 0.1f, 0.1f},
                         {0.1f, 0.25f, 0.6f},
                         {0.95f, 0.95f, 0.92f},
                         {0.1f, 0.45f, 0.2f}};
  for (int n = static_cast<int>(rng->UniformInt(1, 3)); n > 0; --n) {
    const float x0 = (rng->UniformInt(0, f.bays - 1) + 0.1f) * f.bay_w;
    const float y0 = (rng->UniformInt(0, f.floors - 1) + 0.02f) * f.floor_h;
    const float w = (rng->UniformInt(2, 4) - 0.2f) * f.bay_w, h = 0.17f * f.floor_h;
    const Rgb board = kBoards[Pick(rng->Uniform(), 4)];
    const Rgb ink =
        Lerp(board, board.r + board.g > 1.5f ? Rgb{0.1f, 0.1f, 0.12f} : kWhite, 0.6f);
    FillRect(canvas, x0, y0, x0 + w, y0 + h, board);
    for (float lx = x0 + 0.3f * h; lx < x0 + w - 0.6f * h;) {
      const float lw = rng->Uniform(0.18, 0.48) * h;
      FillRect(canvas, lx, y0 + 0.2f * h, lx + lw, y0 + 0.8f * h, ink);
      lx += lw + rng->Uniform(0.15, 0.6) * h;
    }
  }
}

}  // namespace

Texture MakeGravelTexture(uint64_t seed, int size) {
  CheckSize(size);
  const float k = size / 1024.0f;
  Rng rng(HashCombine(seed, 0x67726176656cULL));
  Canvas canvas(size, {0.13f, 0.12f, 0.1f});
  const Field region = Fbm(rng.Fork(), size, 4, 4, 4);  // lighter / darker stone patches
  const Field coarse = Fbm(rng.Fork(), size, 8, 8, 3);  // where the big stones gather
  const Rgb kStones[] = {{0.62f, 0.61f, 0.58f}, {0.42f, 0.42f, 0.43f},
                         {0.7f, 0.65f, 0.55f},  {0.56f, 0.49f, 0.42f},
                         {0.64f, 0.57f, 0.54f}, {0.8f, 0.78f, 0.74f}};
  // Blocks visited in random order, each filled to the same stone area, so the
  // cover stays even where the stones are small.
  const int blocks = 16;
  const float block = static_cast<float>(size) / blocks;
  std::vector<int> order(blocks * blocks);
  for (int i = 0; i < blocks * blocks; ++i) order[i] = i;
  for (int i = blocks * blocks - 1; i > 0; --i) {
    std::swap(order[i], order[rng.UniformInt(0, i)]);
  }
  for (int b : order) {
    for (float area = 0.0f; area < 1.5f * block * block;) {
      const float cx = (b % blocks + rng.Uniform()) * block;
      const float cy = (b / blocks + rng.Uniform()) * block, u = rng.Uniform();
      const float big = std::max(0.6f, 1.0f + 0.15f * coarse.At(cx, cy));
      const float radius = std::max(1.5f, k * (2.0f + 9.0f * u * u) * big);
      const float shade = rng.Uniform(0.75, 1.2) * (1.0f + 0.07f * region.At(cx, cy));
      DrawStone(&canvas, &rng, cx, cy, radius, kStones[Pick(rng.Uniform(), 6)] * shade);
      area += 0.8f * kPiF * radius * radius;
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
  const Look kLooks[] = {{{0.64f, 0.65f, 0.66f}, {0.40f, 0.38f, 0.34f}},  // light PVC
                         {{0.46f, 0.47f, 0.48f}, {0.27f, 0.26f, 0.24f}},  // grey TPO
                         {{0.19f, 0.19f, 0.20f}, {0.46f, 0.44f, 0.40f}},  // dusty bitumen
                         {{0.41f, 0.44f, 0.39f}, {0.24f, 0.25f, 0.21f}}};  // mineral cap
  const Look look = kLooks[Pick(rng.Uniform(), 4)];
  const int rolls = 8;
  std::vector<float> roll_shade(rolls);  // each roll from a slightly different batch
  for (float& s : roll_shade) s = rng.Uniform(0.93, 1.07);
  const Field mottle = Fbm(rng.Fork(), size, 8, 8, 4);
  const Field stain = Fbm(rng.Fork(), size, 5, 5, 5, 0.6f);
  Canvas canvas(size, look.base);
  ForEachTexel(size, [&](int x, int y, int i) {
    // Ponding stains: sharp-edged blots with a stronger tide line at the rim.
    const float t = stain(x, y) - 0.8f;
    const float a = 0.3f * SmoothStep(-0.04f, 0.04f, t) +
                    0.35f * SmoothStep(0.07f, 0.0f, std::fabs(t));
    const Rgb c = look.base * (roll_shade[y * rolls / size] * (1 + 0.05f * mottle(x, y)));
    canvas.Set(i, Lerp(c, look.stain, std::min(0.8f, a)));
  });
  DrawRoofSheets(&canvas, &rng, rolls, k);
  for (int p = 0; p < 20; ++p) {  // repair patches with a sealed, darker rim
    const float x0 = rng.Uniform(0, size), y0 = rng.Uniform(0, size), rim = 1.5f * k;
    const float x1 = x0 + rng.Uniform(25, 140) * k, y1 = y0 + rng.Uniform(25, 140) * k;
    FillRect(&canvas, x0 - rim, y0 - rim, x1 + rim, y1 + rim, look.base * 0.5f);
    FillRect(&canvas, x0, y0, x1, y1, look.base * rng.Uniform(0.65, 1.4));
  }
  DrawWalkwayPads(&canvas, &rng, rng.Uniform(0, size), k);
  DrawPipeRun(&canvas, rng.Uniform(0, size), k);
  DrawDrain(&canvas, rng.Uniform(0, size), rng.Uniform(0, size), 16 * k);
  DrawRoofMarkings(&canvas, &rng, mottle, k);
  // Debris: pebbles blown onto the roof, dark leaf and dirt blots.
  for (int d = 0; d < static_cast<int>(700 * k * k); ++d) {
    DrawStone(&canvas, &rng, rng.Uniform(0, size), rng.Uniform(0, size),
              rng.Uniform(1.5, 4.0) * k, Rgb{0.7f, 0.67f, 0.62f} * rng.Uniform(0.7, 1.1));
  }
  Speckle(&canvas, &rng, static_cast<int>(700 * k * k), 1.2f * k, 3.5f * k,
          {0.1f, 0.09f, 0.07f}, {0.38f, 0.28f, 0.18f}, 0.6f);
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
  float panel_shade[panels * panels];  // each panel poured / cured a little differently
  for (float& s : panel_shade) s = rng.Uniform(0.92, 1.08);
  const Field mottle = Fbm(rng.Fork(), size, 8, 8, 5);
  const Field streaks = Fbm(rng.Fork(), size, 48, 3, 3);  // vertical run-off
  Canvas canvas(size, base);
  ForEachTexel(size, [&](int x, int y, int i) {
    const float s = panel_shade[(y * panels / size) * panels + x * panels / size];
    canvas.Set(i, base * (s * (1 + 0.08f * mottle(x, y) + 0.05f * streaks(x, y))));
  });
  Speckle(&canvas, &rng, static_cast<int>(5000 * k * k), 0.7f * k, 2.0f * k, base * 0.6f,
          base * 1.2f, 0.3f);
  for (int b = 0; b < static_cast<int>(450 * k * k);
       ++b) {  // bug holes: air voids with a lit lower lip
    const float cx = rng.Uniform(0, size), cy = rng.Uniform(0, size);
    const float r = rng.Uniform(0.8, 3.0) * k;
    FillDisc(&canvas, cx + 0.35f * r, cy + 0.35f * r, r, kWhite, 0.4f);
    FillDisc(&canvas, cx, cy, r, {0.16f, 0.15f, 0.14f}, 0.9f);
  }
  for (int j = 0; j < panels; ++j) {  // formwork joints: a dark groove, a light fin
    const float p = j * panel, groove = 1.5f * k, fin = 2.5f * k;
    ScaleRect(&canvas, p, 0, p + groove, size, 0.55f);
    FillRect(&canvas, p + groove, 0, p + fin, size, kWhite, 0.35f);
    ScaleRect(&canvas, 0, p, size, p + groove, 0.55f);
    FillRect(&canvas, 0, p + groove, size, p + fin, kWhite, 0.35f);
  }
  for (int i = 0; i < 3 * panels; ++i) {  // tie holes: a cement plug in a dark hole
    for (int j = 0; j < 3 * panels; ++j) {
      const float cx = (i + 0.5f) * panel / 3, cy = (j + 0.5f) * panel / 3;
      if (rng.Uniform() < 0.4) {
        DrawRunoff(&canvas, cx, cy, 2 * k, rng.Uniform(30, 90) * k, {0.52f, 0.32f, 0.18f},
                   0.4f);
      }
      FillDisc(&canvas, cx, cy, 6 * k, base * 1.15f);
      FillDisc(&canvas, cx, cy, 3.5f * k, {0.14f, 0.13f, 0.12f});
    }
  }
  for (int c = static_cast<int>(rng.UniformInt(2, 4)); c > 0; --c) {
    DrawCrack(&canvas, &rng, rng.Uniform(0, size), rng.Uniform(0, size),
              rng.Uniform(0, 2 * kPiF), static_cast<int>(rng.UniformInt(40, 120)),
              rng.Uniform(0.5, 0.9) * k, {0.2f, 0.19f, 0.18f});
  }
  const int quarter = static_cast<int>(panel / 4);
  canvas.Roll(quarter, quarter);  // no joint along the tile edge
  Grain(&canvas, rng.Fork(), 0.07f);
  return canvas.ToTexture("concrete");
}

Texture MakeBrickTexture(uint64_t seed, int size) {
  CheckSize(size);
  const float k = size / 512.0f;
  Rng rng(HashCombine(seed, 0x627269636bULL));
  const int courses = 24, per_course = 8;  // stretcher bond; an even course count wraps
  const float course_h = static_cast<float>(size) / courses;
  const float brick_l = static_cast<float>(size) / per_course, half_joint = 1.3f * k;
  const Rgb kBricks[3][2] = {
      {{0.58f, 0.26f, 0.18f}, {0.38f, 0.17f, 0.12f}},   // red
      {{0.50f, 0.32f, 0.22f}, {0.30f, 0.19f, 0.14f}},   // brown
      {{0.72f, 0.58f, 0.40f}, {0.48f, 0.36f, 0.25f}}};  // yellow stock
  const int style = Pick(rng.Uniform(), 3);
  const Rgb mortar = Rgb{0.66f, 0.64f, 0.6f} * rng.Uniform(0.6, 1.05);
  std::vector<float> brick_rand(courses * per_course * 8);  // 8 uniforms per brick
  for (float& u : brick_rand) u = rng.Uniform();
  const Field mottle = Fbm(rng.Fork(), size, 8, 8, 5);
  const Field soot = Fbm(rng.Fork(), size, 3, 2, 3);
  const Field runs = Fbm(rng.Fork(), size, 24, 2, 3);  // vertical soot run-off
  const Field bloom = Fbm(rng.Fork(), size, 6, 6, 4);  // efflorescence
  Canvas canvas(size, mortar);
  ForEachTexel(size, [&](int x, int y, int i) {
    const int course = static_cast<int>((y + 0.5f) / course_h);
    const float fy = y + 0.5f - course * course_h;
    const float xs = x + 0.5f + (course % 2) * brick_l / 2;
    const int col = static_cast<int>(xs / brick_l);
    const float fx = xs - col * brick_l;
    const float* u = &brick_rand[(course * per_course + col % per_course) * 8];
    // Distance (texels) inside the brick's face, each edge jittered a little.
    const float d = std::min(
        std::min(fx - half_joint - 0.8f * u[0], brick_l - half_joint - 0.8f * u[1] - fx),
        std::min(fy - half_joint - 0.6f * u[2],
                 course_h - half_joint - 0.6f * u[3] - fy));
    const Rgb tone =
        Lerp(kBricks[style][0], kBricks[style][1], u[4] < 0.12f ? 1.0f : 0.6f * u[5]);
    float s = (0.8f + 0.4f * u[6]) * (1 + 0.08f * mottle(x, y)) *
              (1 + 0.3f * (u[7] - 0.5f) * (fx / brick_l - 0.5f));  // one end darker
    const bool upper = fy < course_h / 2;
    if (d < 1.2f) s *= upper ? 1.1f : 0.82f;  // lit top arris, shaded bottom one
    const Rgb joint = mortar * ((upper ? 0.7f : 1.0f) * (1 + 0.1f * mottle(x, y)));
    const Rgb c = Lerp(joint, tone * s, Clamp01(d + 0.5f)) *
                  (1 - 0.45f * SmoothStep(0.6f, 2.2f, soot(x, y) + 0.5f * runs(x, y)));
    canvas.Set(
        i, Lerp(c, {0.86f, 0.85f, 0.8f}, 0.35f * SmoothStep(1.3f, 2.3f, bloom(x, y))));
  });
  for (int c = 0; c < static_cast<int>(60 * k * k); ++c) {  // chipped brick corners
    const int course = static_cast<int>(rng.UniformInt(0, courses - 1));
    const float cx = (rng.UniformInt(0, per_course - 1) - (course % 2) * 0.5f) * brick_l;
    const float cy = (course + (rng.Uniform() < 0.5 ? 0 : 1)) * course_h;
    const float r = rng.Uniform(2, 4) * k;
    ForEllipse(cx, cy, r, 0.7f * r, rng.Uniform(0, kPiF), 1,
               [&](int x, int y, float cov, float, float) {
                 canvas.Blend(x, y, mortar * 0.6f, cov);
               });
  }
  Speckle(&canvas, &rng, static_cast<int>(1500 * k * k), 0.6f * k, 1.3f * k,
          {0.15f, 0.1f, 0.08f}, {0.75f, 0.7f, 0.62f}, 0.4f);
  canvas.Roll(0, static_cast<int>(course_h / 2));  // no bed joint along the tile edge
  Grain(&canvas, rng.Fork(), 0.07f);
  return canvas.ToTexture("brick");
}

Texture MakeFacadeTexture(uint64_t seed, int size) {
  CheckSize(size);
  const float k = size / 1024.0f;
  Rng rng(HashCombine(seed, 0x666163616465ULL));
  const FacadeLayout f = RandomFacadeLayout(&rng, size);
  const Rgb kWalls[] = {{0.78f, 0.74f, 0.66f}, {0.6f, 0.6f, 0.58f},
                        {0.55f, 0.33f, 0.26f}, {0.85f, 0.85f, 0.82f},
                        {0.45f, 0.5f, 0.55f},  {0.7f, 0.6f, 0.45f}};
  const Rgb kGlass[] = {{0.12f, 0.17f, 0.24f},
                        {0.14f, 0.22f, 0.2f},
                        {0.16f, 0.17f, 0.18f},
                        {0.22f, 0.18f, 0.14f}};
  const Rgb wall = kWalls[Pick(rng.Uniform(), 6)], glass = kGlass[Pick(rng.Uniform(), 4)];
  // Light frames and stone sills on dark walls keep every window contrasty.
  const bool dark_wall = 0.3f * wall.r + 0.59f * wall.g + 0.11f * wall.b < 0.5f;
  const Rgb frame = !dark_wall && rng.Uniform() < 0.3 ? Rgb{0.2f, 0.2f, 0.21f}
                                                      : Rgb{0.82f, 0.82f, 0.8f};
  const Rgb sill = dark_wall ? Rgb{0.84f, 0.82f, 0.77f} : wall * 1.18f;
  const float reflectivity = rng.Uniform(0.25, 0.6), frame_w = 2.5f * k;
  const float win_w = f.win_w * f.bay_w, win_h = f.win_h * f.floor_h;  // texels
  const float pane_w = win_w / f.panes;
  std::vector<Pane> panes(f.floors * f.bays * f.panes);
  for (Pane& p : panes) {
    p = {float(rng.Uniform()), float(rng.Uniform()), float(rng.Uniform(0.8, 1.2))};
  }
  const Field mottle = Fbm(rng.Fork(), size, 8, 8, 4);
  Canvas canvas(size, wall);
  ForEachTexel(size, [&](int x, int y, int i) {
    const int fl = static_cast<int>(y / f.floor_h), bay = static_cast<int>(x / f.bay_w);
    const float fy = (y + 0.5f) / f.floor_h - fl;
    const float wx = ((x + 0.5f) / f.bay_w - bay - (1 - f.win_w) / 2) / f.win_w;
    const float wy = (fy - f.win_top) / f.win_h;  // (0, 0)..(1, 1) over the window
    const float inside =
        std::min(std::min(wx, 1 - wx) * win_w, std::min(wy, 1 - wy) * win_h);
    // Wall: a slab band at the floor line; under each window a sill, its
    // shadow and a dirt streak fading downwards.
    float s = (1 + 0.06f * mottle(x, y)) * (fy > 0.92f ? 0.8f : 1.0f);
    const float below = (wy - 1) * win_h;
    const bool under = wx > -0.05f && wx < 1.05f && below > 0;
    if (under) s *= below < 5 * k ? 0.7f : 1 - 0.15f * Clamp01(1 - below / (40 * k));
    Rgb c = under && below < 3 * k ? sill : wall * s;
    if (inside > -0.5f) {
      const int pane = std::min(f.panes - 1, static_cast<int>(wx * f.panes));
      const float pane_x = wx * win_w - pane * pane_w;
      const float reflect = reflectivity * (0.6f + 0.4f * (1 - wy));
      const Pane& p = panes[(fl * f.bays + bay) * f.panes + pane];
      const bool on_frame =
          inside < frame_w || pane_x < frame_w / 2 || pane_x > pane_w - frame_w / 2;
      c = Lerp(c, on_frame ? frame : PaneColor(p, glass, reflect, wy, x, y, k),
               Clamp01(inside + 0.5f));
    }
    canvas.Set(i, c);
  });
  DrawAcUnits(&canvas, &rng, f, k);
  DrawSigns(&canvas, &rng, f);
  canvas.Roll(0, static_cast<int>(f.floor_h / 2));  // no slab line along the tile edge
  Grain(&canvas, rng.Fork(), 0.04f);
  return canvas.ToTexture("facade");
}

Texture MakeGrassTexture(uint64_t seed, int size) {
  CheckSize(size);
  const float k = size / 1024.0f;
  Rng rng(HashCombine(seed, 0x6772617373ULL));
  const Rgb lush{0.24f, 0.37f, 0.13f}, dry{0.47f, 0.47f, 0.27f},
      soil{0.44f, 0.35f, 0.25f};
  const Field dryness = Fbm(rng.Fork(), size, 6, 6, 5);
  const Field bare = Fbm(rng.Fork(), size, 4, 4, 5, 0.55f);
  const CellNoise tufts(rng.Fork(), std::max(4, static_cast<int>(size / (16 * k))));
  // Two wheel ruts wandering across the tile (wrapping in x and y).
  const float rut_y = rng.Uniform(0, size), gauge = 70 * k, rut_w = 7 * k;
  const float amp1 = rng.Uniform(10, 60) * k, amp2 = rng.Uniform(5, 20) * k;
  const float phase = rng.Uniform(0, 2 * kPiF);
  std::vector<float> rut_centre(size);
  for (int x = 0; x < size; ++x) {
    const float t = 2 * kPiF * (x + 0.5f) / size;
    rut_centre[x] = rut_y + amp1 * std::sin(t + phase) + amp2 * std::sin(2 * t);
  }
  auto rut_offset = [&](int x, float y) {  // texels below the first rut, wrapped
    float off = y - rut_centre[x & (size - 1)];
    while (off > size / 2) off -= size;
    while (off < -size / 2) off += size;
    return off;
  };
  auto in_rut = [&](float off) {
    return std::min(std::fabs(off), std::fabs(off - gauge));
  };
  auto sward = [&](float dry_value) {
    return Lerp(lush, dry, SmoothStep(-1.0f, 1.5f, dry_value));
  };
  Canvas canvas(size, lush);
  ForEachTexel(size, [&](int x, int y, int i) {  // tufts lit on top, dark between
    const CellNoise::Hit h = tufts.At(x, y, size);
    const float jitter = tufts.Value(h.id, 0) - 0.5f, d = dryness(x, y), b = bare(x, y);
    const Rgb grass = sward(d) * (1.15f - 0.9f * h.f1 * h.f1 + 0.3f * jitter);
    const Rgb clod =
        soil * ((1.0f + 0.08f * jitter + 0.06f * d) * (1.08f - 0.25f * h.f1));
    const float off = rut_offset(x, y);
    const float rut = Clamp01(rut_w + 0.5f - in_rut(off)) * Clamp01(0.75f + 0.5f * b);
    const float tread =
        (static_cast<int>((x + 0.5f * std::fabs(off)) / (3 * k)) & 1) ? 0.8f : 1;
    const Rgb c = Lerp(grass, clod, SmoothStep(0.9f, 1.15f, b + 0.3f * jitter));
    canvas.Set(i, Lerp(c, clod * (0.75f * tread), rut));
  });
  // Blades, lighter or darker than the sward around them, except on bare soil.
  for (int b = 0; b < static_cast<int>(45000 * k * k); ++b) {
    const float x = rng.Uniform(0, size), y = rng.Uniform(0, size),
                a = rng.Uniform(0, 2 * kPiF);
    const float len = rng.Uniform(4, 14) * k, shade = rng.Uniform() < 0.5 ? 0.45f : 1.55f;
    if (bare.At(x, y) > 1.0f || in_rut(rut_offset(static_cast<int>(x), y)) < rut_w) {
      continue;
    }
    const Rgb c = sward(dryness.At(x, y)) * (shade * rng.Uniform(0.85, 1.15));
    ForSegment(x, y, x + len * std::cos(a), y + len * std::sin(a), 0.45f * k,
               [&](int px, int py, float cov) { canvas.Blend(px, py, c, 0.75f * cov); });
  }
  for (int s = 0; s < static_cast<int>(400 * k * k); ++s) {
    DrawStone(&canvas, &rng, rng.Uniform(0, size), rng.Uniform(0, size),
              rng.Uniform(1.5, 5.0) * k,
              Rgb{0.68f, 0.66f, 0.62f} * rng.Uniform(0.8, 1.15));
  }
  Grain(&canvas, rng.Fork(), 0.06f);
  return canvas.ToTexture("grass");
}

Texture MakeGalvanisedSteelTexture(uint64_t seed, int size) {
  CheckSize(size);
  const float k = size / 256.0f;
  Rng rng(HashCombine(seed, 0x67616c76ULL));
  const CellNoise spangle(rng.Fork(), 9);  // crystals ~28 texels across at 256
  const Field patina = Fbm(rng.Fork(), size, 4, 4, 4);
  Canvas canvas(size, kWhite);
  ForEachTexel(size, [&](int x, int y, int i) {
    const CellNoise::Hit h = spangle.At(x, y, size);
    const float a = 2 * kPiF * spangle.Value(h.id, 1);
    const float v = (0.84f + 0.14f * spangle.Value(h.id, 0)) *
                        (1 - 0.05f * SmoothStep(0.06f, 0.0f, h.f2 - h.f1)) +
                    0.06f * (h.dx * std::cos(a) + h.dy * std::sin(a));  // crystal sheen
    canvas.Set(i, Rgb{v, v, 1.01f * v} * (1 + 0.03f * patina(x, y)));
  });
  const Rgb rust{0.6f, 0.36f, 0.2f};
  for (int r = static_cast<int>(rng.UniformInt(5, 10)); r > 0; --r) {
    const float cx = rng.Uniform(0, size), cy = rng.Uniform(0, size);
    const float rad = rng.Uniform(1.5, 4.5) * k;
    if (rng.Uniform() < 0.4) {
      DrawRunoff(&canvas, cx, cy, 0.4f * rad, rng.Uniform(8, 30) * k, rust, 0.5f);
    }
    FillDisc(&canvas, cx, cy, rad, rust, 0.8f, 1.5f);
  }
  for (int b = static_cast<int>(rng.UniformInt(4, 8)); b > 0; --b) {  // bolt heads
    const float cx = rng.Uniform(0, size), cy = rng.Uniform(0, size);
    FillDisc(&canvas, cx, cy, 3 * k, {0.3f, 0.3f, 0.31f});
    FillDisc(&canvas, cx - k, cy - k, k, {0.9f, 0.9f, 0.9f});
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
  ForEachTexel(size, [&](int x, int y, int i) {
    canvas.Set(
        i, Rgb{0.97f, 0.96f, 0.94f} * (1 + 0.025f * mottle(x, y) + 0.01f * fine(x, y)));
  });
  Speckle(&canvas, &rng, static_cast<int>(rng.UniformInt(6, 12)), 0.7f * k, 1.5f * k,
          {0.78f, 0.76f, 0.72f}, {0.8f, 0.79f, 0.76f}, 0.3f);  // iron specks in the glaze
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
