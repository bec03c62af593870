#include "sim/render/sensor.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <mutex>
#include <string>
#include <utility>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#include <opencv2/imgproc.hpp>

#include "slam/core/check.h"
#include "slam/core/error.h"
#include "slam/core/random.h"

namespace ptisim::sim {
namespace {

// Entries of the exposed -> 8-bit LUT over [0, white_point]. 16 KB stays in
// L1; one step is < 0.2 of an 8-bit level even in the steep toe.
constexpr int kLutSize = 16384;

// Rec.601 luma in 15-bit fixed point: OpenCV's COLOR_RGB2GRAY coefficients
// and rounding, so gray matches what SLAM code computing it itself would get.
constexpr uint32_t kLumaR = 9798, kLumaG = 19235, kLumaB = 3735;
constexpr int kLumaShift = 15;

// Cap on the above-threshold light of one value entering the glare pyramid.
constexpr float kMaxGlareSource = 1e20f;

// 1 / standard deviation of the sum of four uniform 16-bit integers.

// First option out of range as "field: reason"; empty when all are fine.
std::string FirstProblem(const Sensor::Options& o) {
  auto positive = [](double v) { return std::isfinite(v) && v > 0; };
  auto in = [](double v, double lo, double hi) {
    return std::isfinite(v) && v >= lo && v <= hi;
  };
  const std::pair<bool, const char*> rules[] = {
      {positive(o.white_point), "white_point: must be > 0"},
      {positive(o.target_grey) && o.target_grey < o.white_point,
       "target_grey: must be in (0, white_point)"},
      {positive(o.metering_centre_sigma), "metering_centre_sigma: must be > 0"},
      {positive(o.metering_clip_stops), "metering_clip_stops: must be > 0"},
      {in(o.bloom_threshold, 0, HUGE_VAL), "bloom_threshold: must be >= 0"},
      {in(o.bloom_strength, 0, 1), "bloom_strength: must be in [0, 1]"},
      {positive(o.bloom_radius) && o.bloom_radius <= 1,
       "bloom_radius: must be in (0, 1]"},
      {in(o.streak_strength, 0, 1), "streak_strength: must be in [0, 1]"},
      {positive(o.streak_length) && o.streak_length <= 1,
       "streak_length: must be in (0, 1]"},
      {in(o.vignetting, 0, 1) && o.vignetting < 1, "vignetting: must be in [0, 1)"},
      {positive(o.full_well_electrons), "full_well_electrons: must be > 0"},
      {in(o.read_noise_electrons, 0, HUGE_VAL), "read_noise_electrons: must be >= 0"},
      {o.num_threads >= 0, "num_threads: must be >= 0"},
  };
  for (const auto& [ok, problem] : rules) {
    if (!ok) return problem;
  }
  return {};
}

// Runs body(row_begin, row_end) over [0, rows) on the configured threads.
// Each row's result depends on nothing but the row, so the split is free.
template <typename Body>
void ForRows(int rows, int num_threads, const Body& body) {
  if (num_threads == 1 || rows < 32) {
    body(0, rows);
    return;
  }
  auto run = [&] {
    tbb::parallel_for(
        tbb::blocked_range<int>(0, rows, 16),
        [&](const tbb::blocked_range<int>& r) { body(r.begin(), r.end()); });
  };
  if (num_threads == 0) {
    run();
  } else {
    tbb::task_arena(num_threads).execute(run);
  }
}

// Radial falloff 1 / (1 + k^2 r^2)^2: exactly cos^4 of the field angle for a
// pinhole with tan(angle) = k r. r is 1 at the corner pixel centres.
class Vignette {
 public:
  Vignette(int width, int height, double k2) {
    const double cx = 0.5 * (width - 1), cy = 0.5 * (height - 1);
    const double inv_r2 = 1.0 / std::max(cx * cx + cy * cy, 1.0);
    rx2_.resize(3 * width);  // repeated per channel so rows vectorise as RGB
    for (int x = 0; x < width; ++x) {
      const float v = static_cast<float>((x - cx) * (x - cx) * inv_r2 * k2);
      rx2_[3 * x] = rx2_[3 * x + 1] = rx2_[3 * x + 2] = v;
    }
    ry2_.resize(height);
    for (int y = 0; y < height; ++y) {
      ry2_[y] = static_cast<float>((y - cy) * (y - cy) * inv_r2 * k2);
    }
  }
  // `gain` times the transmission, for each of the 3 * width values of row y.
  void Row(int y, float gain, float* out) const {
    const float* rx2 = rx2_.data();
    const float ry2 = ry2_[y];
    const int n = static_cast<int>(rx2_.size());
    for (int i = 0; i < n; ++i) {
      const float t = 1.0f / (1.0f + rx2[i] + ry2);
      out[i] = gain * t * t;
    }
  }

 private:
  std::vector<float> rx2_;  // k^2 r_x^2 per value (3 per column)
  std::vector<float> ry2_;  // k^2 r_y^2 per row
};

// out[i] = sqrt(a * max(x[i], 0) + b); SSE2 because std::sqrt's errno
// handling keeps the compiler from vectorising it.
void NoiseSigma(const float* x, int n, float a, float b, float* out) {
  int i = 0;
#if defined(__SSE2__)
  const __m128 va = _mm_set1_ps(a), vb = _mm_set1_ps(b), zero = _mm_setzero_ps();
  for (; i + 4 <= n; i += 4) {
    const __m128 v = _mm_max_ps(_mm_loadu_ps(x + i), zero);
    _mm_storeu_ps(out + i, _mm_sqrt_ps(_mm_add_ps(_mm_mul_ps(va, v), vb)));
  }
#endif
  for (; i < n; ++i) out[i] = std::sqrt(a * std::max(x[i], 0.0f) + b);
}

// Largest of x[0..n) (NaN ignored), at least `floor`.
float Max(const float* x, int n, float floor) {
  int i = 0;
  float m = floor;
#if defined(__SSE2__)
  __m128 vm = _mm_set1_ps(floor);
  for (; i + 4 <= n; i += 4) vm = _mm_max_ps(_mm_loadu_ps(x + i), vm);
  alignas(16) float lanes[4];
  _mm_store_ps(lanes, vm);
  m = std::max(std::max(lanes[0], lanes[1]), std::max(lanes[2], lanes[3]));
#endif
  for (; i < n; ++i) m = x[i] > m ? x[i] : m;
  return m;
}

// Approximately standard normal from the low 42 bits: the Irwin-Hall sum of
// three 14-bit uniforms, standardised (mean and variance exact, tails stop at
// 3 sigma). Two hash mixes feed all three channels of a pixel.
inline float NormalFrom42Bits(uint64_t h) {
  constexpr uint64_t kMask = 0x3FFF;
  const float sum =
      static_cast<float>((h & kMask) + ((h >> 14) & kMask) + ((h >> 28) & kMask));
  constexpr float kMean = 1.5f * 16383.0f;
  constexpr float kInvSigma = 1.0f / 8191.99997f;  // sqrt(3 (2^28 - 1) / 12)
  return (sum - kMean) * kInvSigma;
}

// Two-sided exponential blur a^|i| along rows (horizontal) or columns,
// normalised to keep the energy: the streak kernel. `forward` is scratch.
void ExpBlur(const cv::Mat& src, float a, bool horizontal, cv::Mat* dst,
             cv::Mat* forward) {
  const float norm = (1.0f - a) / (1.0f + a);
  dst->create(src.size(), src.type());
  forward->create(src.size(), src.type());
  const int n = src.cols * 3;
  if (horizontal) {
    for (int y = 0; y < src.rows; ++y) {
      const float* s = src.ptr<float>(y);
      float* f = forward->ptr<float>(y);
      float* d = dst->ptr<float>(y);
      // Three independent recursions (R, G, B) side by side.
      float f0 = 0, f1 = 0, f2 = 0;
      for (int i = 0; i < n; i += 3) {
        f[i] = f0 = s[i] + a * f0;
        f[i + 1] = f1 = s[i + 1] + a * f1;
        f[i + 2] = f2 = s[i + 2] + a * f2;
      }
      float b0 = 0, b1 = 0, b2 = 0;
      for (int i = n - 3; i >= 0; i -= 3) {
        b0 = s[i] + a * b0;
        b1 = s[i + 1] + a * b1;
        b2 = s[i + 2] + a * b2;
        d[i] = (f[i] + b0 - s[i]) * norm;
        d[i + 1] = (f[i + 1] + b1 - s[i + 1]) * norm;
        d[i + 2] = (f[i + 2] + b2 - s[i + 2]) * norm;
      }
    }
    return;
  }
  // Columns: the recursion runs down the rows, vectorised across a row.
  for (int y = 0; y < src.rows; ++y) {
    const float* s = src.ptr<float>(y);
    float* f = forward->ptr<float>(y);
    if (y == 0) {
      std::copy(s, s + n, f);
      continue;
    }
    const float* prev = forward->ptr<float>(y - 1);
    for (int i = 0; i < n; ++i) f[i] = s[i] + a * prev[i];
  }
  std::vector<float> backward(n, 0.0f);  // backward recursion of the row below
  for (int y = src.rows - 1; y >= 0; --y) {
    const float* s = src.ptr<float>(y);
    const float* f = forward->ptr<float>(y);
    float* d = dst->ptr<float>(y);
    float* b = backward.data();
    for (int i = 0; i < n; ++i) {
      b[i] = s[i] + a * b[i];
      d[i] = (f[i] + b[i] - s[i]) * norm;
    }
  }
}

// Scratch rows of one thread, reused for every row it applies
// (scratch_pool.h: a leaf loop's thread_local).
struct RowBuffers {
  void Resize(int width) {
    for (std::vector<float>* v : {&gain, &exposed, &sigma, &normal})
      v->resize(static_cast<size_t>(3 * width));
    index.resize(static_cast<size_t>(3 * width));
    glare.resize(static_cast<size_t>(3 * ((width + 1) / 2)));
  }
  std::vector<float> gain;     // exposure gain x vignetting per value
  std::vector<float> exposed;  // RGB exposed values of the row
  std::vector<float> sigma;    // noise SD per value
  std::vector<float> normal;   // standard normal draw per value
  std::vector<int32_t> index;  // LUT index per value
  std::vector<float> glare;    // glare row at half resolution, interpolated vertically
};

// Everything one row of Apply needs, shared by all rows.
struct RowContext {
  const cv::Mat* radiance;
  const cv::Mat* glare;       // half resolution, may be empty
  const uint8_t* glare_rows;  // per glare row: 1 when not all zero
  const Vignette* vignette;
  const uint8_t* lut;
  float lut_scale, white, gain;
  float noise_a, noise_b;  // exposed-unit variance = a * signal + b
  uint64_t frame_key;
  RenderedFrame* out;
};

// Adds the half-resolution glare to a full-resolution row by bilinear
// interpolation: full pixel x sits at x / 2 - 0.25 in the half image.
void AddGlareRow(const cv::Mat& glare, const uint8_t* glare_rows, int y, int width,
                 float* half_row, float* exposed) {
  const int half_w = glare.cols, half_h = glare.rows;
  const float v = 0.5f * y - 0.25f;
  const int lo = static_cast<int>(std::floor(v));
  const float wy = v - lo;
  const int row0 = std::clamp(lo, 0, half_h - 1),
            row1 = std::clamp(lo + 1, 0, half_h - 1);
  if (!glare_rows[row0] && !glare_rows[row1]) return;
  const float* g0 = glare.ptr<float>(row0);
  const float* g1 = glare.ptr<float>(row1);
  for (int i = 0; i < 3 * half_w; ++i) half_row[i] = g0[i] + wy * (g1[i] - g0[i]);
  for (int k = 0; k < half_w; ++k) {
    const float* left = half_row + 3 * std::max(k - 1, 0);
    const float* mid = half_row + 3 * k;
    const float* right = half_row + 3 * std::min(k + 1, half_w - 1);
    float* even = exposed + 6 * k;
    for (int c = 0; c < 3; ++c) even[c] += 0.25f * left[c] + 0.75f * mid[c];
    if (2 * k + 1 < width) {
      for (int c = 0; c < 3; ++c) even[3 + c] += 0.75f * mid[c] + 0.25f * right[c];
    }
  }
}

// One output row, in vectorisable stages. Templated so the glare and noise
// branches leave the loops. All state is in locals: the uint8_t stores may
// alias anything, which would otherwise force reloads in the inner loops.
template <bool kGlare, bool kNoise>
void ApplyRow(const RowContext& ctx, int y, RowBuffers* buf) {
  const int width = ctx.radiance->cols;
  const int n = 3 * width;
  const float* src = ctx.radiance->ptr<float>(y);
  float* gain = buf->gain.data();
  float* exposed = buf->exposed.data();
  ctx.vignette->Row(y, ctx.gain, gain);
  for (int i = 0; i < n; ++i) exposed[i] = src[i] * gain[i];
  if constexpr (kGlare) {
    AddGlareRow(*ctx.glare, ctx.glare_rows, y, width, buf->glare.data(), exposed);
  }
  if constexpr (kNoise) {
    float* sigma = buf->sigma.data();
    float* normal = buf->normal.data();
    NoiseSigma(exposed, n, ctx.noise_a, ctx.noise_b, sigma);
    // Counter-based: 128 bits per pixel from (seed, frame_index, pixel_index)
    // by two mixes, 42 of them per channel.
    const uint64_t frame_key = ctx.frame_key;
    const uint64_t first_pixel = static_cast<uint64_t>(y) * width;
    for (int x = 0; x < width; ++x) {
      const uint64_t a = slam::Mix64(frame_key ^ (first_pixel + x));
      const uint64_t b = slam::Mix64(a);
      normal[3 * x] = NormalFrom42Bits(a);
      normal[3 * x + 1] = NormalFrom42Bits(b);
      normal[3 * x + 2] = NormalFrom42Bits((a >> 42) | (b << 22));
    }
    for (int i = 0; i < n; ++i) exposed[i] += sigma[i] * normal[i];
  }
  // Clip to [0, white] (NaN -> 0) and round to the nearest LUT entry; after
  // the clip the index is at most kLutSize - 1.
  const float white = ctx.white, scale = ctx.lut_scale;
  int32_t* index = buf->index.data();
  for (int i = 0; i < n; ++i) {
    float e = exposed[i] > 0.0f ? exposed[i] : 0.0f;
    e = e < white ? e : white;
    index[i] = static_cast<int32_t>(e * scale + 0.5f);
  }
  const uint8_t* lut = ctx.lut;
  uint8_t* rgb = ctx.out->rgb.ptr<uint8_t>(y);
  uint8_t* gray = ctx.out->gray.ptr<uint8_t>(y);
  uint8_t* sat = ctx.out->saturated.ptr<uint8_t>(y);
  for (int i = 0; i < n; ++i) rgb[i] = lut[index[i]];
  for (int x = 0; x < width; ++x) {
    const uint32_t r = rgb[3 * x], g = rgb[3 * x + 1], b = rgb[3 * x + 2];
    gray[x] = static_cast<uint8_t>(
        (r * kLumaR + g * kLumaG + b * kLumaB + (1u << (kLumaShift - 1))) >> kLumaShift);
    sat[x] = (r == 255 || g == 255 || b == 255) ? 255 : 0;
  }
}

}  // namespace

// Glare buffers kept between frames: allocating ~4 MB per frame costs more in
// page faults than the glare itself.
struct Sensor::Scratch {
  cv::Mat bright, glare, up, horizontal, vertical, forward;
  std::vector<cv::Mat> levels, sums;
  std::vector<uint8_t> glare_rows;  // 1 where a half-resolution glare row is not all 0
};

bool Sensor::Options::Check() const { return FirstProblem(*this).empty(); }

Sensor::Sensor(const Options& options)
    : options_(options), scratch_pool_(std::make_shared<ScratchPool<Scratch>>()) {
  const std::string problem = FirstProblem(options_);
  if (!problem.empty()) {
    slam::InputLocation where;
    where.field = "sensor." + problem.substr(0, problem.find(':'));
    throw slam::InputError(where, "bad sensor option " + problem);
  }
  // 1 / (1 + k^2)^2 = 1 - vignetting at the corners.
  vignetting_k2_ = 1.0 / std::sqrt(1.0 - options_.vignetting) - 1.0;
  lut_.resize(kLutSize + 1);  // one spare entry guards the rounding at white
  for (int i = 0; i < kLutSize; ++i) {
    const double exposed = options_.white_point * i / (kLutSize - 1);
    lut_[i] = static_cast<uint8_t>(std::lround(Encode(exposed)));
  }
  lut_[kLutSize] = lut_[kLutSize - 1];
  lut_scale_ = static_cast<float>((kLutSize - 1) / options_.white_point);
}

double Sensor::ToneCurve(double exposed) const {
  // ACES filmic fit (Narkowicz 2015): toe and shoulder in one rational curve.
  auto aces = [](double x) {
    return x * (2.51 * x + 0.03) / (x * (2.43 * x + 0.59) + 0.14);
  };
  const double x = std::clamp(exposed, 0.0, options_.white_point);
  return std::min(1.0, aces(x) / aces(options_.white_point));
}

double Sensor::SrgbEncode(double linear) {
  const double v = std::clamp(linear, 0.0, 1.0);
  return v <= 0.0031308 ? 12.92 * v : 1.055 * std::pow(v, 1.0 / 2.4) - 0.055;
}

double Sensor::Encode(double exposed) const {
  return 255.0 * SrgbEncode(ToneCurve(exposed));
}

double Sensor::MeteredGain(const cv::Mat& radiance) const {
  PTISIM_CHECK(radiance.type() == CV_32FC3 && !radiance.empty())
      << "radiance must be a non-empty CV_32FC3";
  const int w = radiance.cols, h = radiance.rows;
  // A ~160x120 sample grid is plenty for a mean and keeps this ~0.2 ms.
  const int step = std::max(1, std::min(w, h) / 120);
  const double cx = 0.5 * (w - 1), cy = 0.5 * (h - 1);
  const double sigma = options_.metering_centre_sigma * std::max(std::hypot(cx, cy), 1.0);
  const double inv_2s2 = 1.0 / (2.0 * sigma * sigma);
  std::vector<double> wx;
  for (int x = step / 2; x < w; x += step) {
    wx.push_back(std::exp(-(x - cx) * (x - cx) * inv_2s2));
  }

  std::vector<std::pair<double, double>> samples;  // (log2 luminance, weight)
  samples.reserve(wx.size() * (h / step + 1));
  for (int y = step / 2; y < h; y += step) {
    const double wy = std::exp(-(y - cy) * (y - cy) * inv_2s2);
    const float* p = radiance.ptr<float>(y);
    for (size_t i = 0; i < wx.size(); ++i) {
      const float* px = p + 3 * (step / 2 + i * step);
      // Rec.709 relative luminance of linear RGB.
      const double lum = 0.2126 * px[0] + 0.7152 * px[1] + 0.0722 * px[2];
      if (lum > 0.0 && std::isfinite(lum)) {
        samples.emplace_back(std::log2(lum), wx[i] * wy);
      }
    }
  }
  if (samples.empty()) return 1.0;
  auto weighted_mean = [&](double lo, double hi) {
    double sum = 0.0, weight = 0.0;
    for (const auto& [l, wgt] : samples) {
      sum += wgt * std::clamp(l, lo, hi);
      weight += wgt;
    }
    return sum / weight;
  };
  // Two passes: clipping to the first mean +- clip_stops keeps the sun or a
  // glint (or a black hole) from dragging the exposure.
  const double mean0 = weighted_mean(-HUGE_VAL, HUGE_VAL);
  const double mean = weighted_mean(mean0 - options_.metering_clip_stops,
                                    mean0 + options_.metering_clip_stops);
  return options_.target_grey / std::exp2(mean);
}

bool Sensor::BrightPass(const cv::Mat& radiance, float gain, Scratch* scratch) const {
  const int w = radiance.cols, h = radiance.rows;
  const int hw = (w + 1) / 2, hh = (h + 1) / 2;
  const Vignette vignette(w, h, vignetting_k2_);
  const float threshold = static_cast<float>(options_.bloom_threshold);
  Scratch& ws = *scratch;
  // Bright pass at half resolution: 2x2 mean of the light above threshold.
  // Vignetting only darkens, so a row whose brightest value is under the
  // threshold at full gain is skipped after one max scan: the usual case.
  ws.bright.create(hh, hw, CV_32FC3);
  std::vector<uint8_t> row_has_light(hh, 0);
  ForRows(hh, options_.num_threads, [&](int j0, int j1) {
    std::vector<float> row_gain(3 * w),
        above[2] = {std::vector<float>(3 * w + 3), std::vector<float>(3 * w + 3)};
    for (int j = j0; j < j1; ++j) {
      float* dst = ws.bright.ptr<float>(j);
      bool lit[2] = {false, false};
      for (int r = 0; r < 2; ++r) {
        const int y = std::min(2 * j + r, h - 1);
        const float* src = radiance.ptr<float>(y);
        lit[r] = Max(src, 3 * w, 0.0f) * gain > threshold;
        float* a = above[r].data();
        if (!lit[r]) {
          std::fill(a, a + 3 * w + 3, 0.0f);
          continue;
        }
        vignette.Row(y, gain, row_gain.data());
        for (int i = 0; i < 3 * w; ++i) {
          // NaN -> 0 and +inf -> a finite cap, so one bad pixel cannot poison
          // the whole pyramid.
          const float above_threshold = src[i] * row_gain[i] - threshold;
          a[i] =
              above_threshold > 0.0f ? std::min(above_threshold, kMaxGlareSource) : 0.0f;
        }
        // An odd width repeats the last column, as the clamped 2x2 mean needs.
        for (int c = 0; c < 3; ++c) a[3 * w + c] = a[3 * (w - 1) + c];
      }
      if (!lit[0] && !lit[1]) {
        std::fill(dst, dst + 3 * hw, 0.0f);
        continue;
      }
      const float* a0 = above[0].data();
      const float* a1 = above[1].data();
      for (int i = 0; i < hw; ++i) {
        for (int c = 0; c < 3; ++c) {
          const int k = 6 * i + c;
          dst[3 * i + c] = 0.25f * (a0[k] + a0[k + 3] + a1[k] + a1[k + 3]);
        }
      }
      row_has_light[j] = Max(dst, 3 * hw, 0.0f) > 0.0f;
    }
  });
  return std::find(row_has_light.begin(), row_has_light.end(), 1) != row_has_light.end();
}

void Sensor::Bloom(int w, Scratch* scratch) const {
  Scratch& ws = *scratch;
  // Multi-scale Gaussian pyramid: equal energy in each octave gives the
  // heavy-tailed (~1/r^2) glare PSF of a real lens, for the cost of a few
  // small pyrDown/pyrUp. The coarsest level's sigma is ~bloom_radius.
  const double radius_px = options_.bloom_radius * w;
  const int wanted = std::max(1, static_cast<int>(std::ceil(std::log2(radius_px))));
  ws.levels.resize(wanted);
  ws.sums.resize(wanted);
  ws.levels[0] = ws.bright;
  int num_levels = 1;
  while (num_levels < wanted && ws.levels[num_levels - 1].cols >= 4 &&
         ws.levels[num_levels - 1].rows >= 4) {
    cv::pyrDown(ws.levels[num_levels - 1], ws.levels[num_levels]);
    ++num_levels;
  }
  // sums[k] = levels[k] + up(sums[k + 1]); each level is its own buffer, so
  // nothing is reallocated from one frame to the next.
  const cv::Mat* acc = &ws.levels[num_levels - 1];
  for (int k = num_levels - 2; k >= 0; --k) {
    cv::pyrUp(*acc, ws.up, ws.levels[k].size());
    cv::add(ws.up, ws.levels[k], ws.sums[k]);
    acc = &ws.sums[k];
  }
  // Each level carries the whole bright energy once, hence / num_levels.
  acc->convertTo(ws.glare, CV_32F, options_.bloom_strength / num_levels);
}

cv::Mat Sensor::Glare(const cv::Mat& radiance, double exposure_gain,
                      Scratch* scratch) const {
  const bool bloom = options_.bloom_strength > 0.0;
  const bool streak = options_.streak_strength > 0.0;
  if (!bloom && !streak) return {};
  Scratch& ws = *scratch;
  if (!BrightPass(radiance, static_cast<float>(exposure_gain), scratch)) {
    return {};  // the common case: nothing bright enough, no glare work at all
  }
  const int hw = ws.bright.cols, hh = ws.bright.rows;
  ws.glare.create(hh, hw, CV_32FC3);
  ws.glare.setTo(0.0);
  if (bloom) Bloom(radiance.cols, scratch);
  if (streak) {
    const float a = static_cast<float>(std::exp(-1.0 / (options_.streak_length * hw)));
    ExpBlur(ws.bright, a, true, &ws.horizontal, &ws.forward);
    ExpBlur(ws.bright, a, false, &ws.vertical, &ws.forward);
    const double half = 0.5 * options_.streak_strength;
    cv::scaleAdd(ws.horizontal, half, ws.glare, ws.glare);
    cv::scaleAdd(ws.vertical, half, ws.glare, ws.glare);
  }
  // Rows the glare never reaches (it is >= 0 everywhere) are skipped in Apply.
  ws.glare_rows.resize(hh);
  for (int j = 0; j < hh; ++j) {
    ws.glare_rows[j] = Max(ws.glare.ptr<float>(j), 3 * hw, 0.0f) > 0.0f;
  }
  return ws.glare;
}

void Sensor::Apply(const cv::Mat& radiance, double exposure_gain, uint64_t seed,
                   uint64_t frame_index, RenderedFrame* out) const {
  PTISIM_CHECK(out != nullptr);
  PTISIM_CHECK(radiance.type() == CV_32FC3 && !radiance.empty())
      << "radiance must be a non-empty CV_32FC3";
  PTISIM_CHECK(std::isfinite(exposure_gain) && exposure_gain >= 0.0) << exposure_gain;
  const int w = radiance.cols, h = radiance.rows;
  out->rgb.create(h, w, CV_8UC3);
  out->gray.create(h, w, CV_8UC1);
  out->saturated.create(h, w, CV_8UC1);
  out->exposure_gain = exposure_gain;

  // Held for the whole call: concurrent or nested calls never share it.
  const ScratchPool<Scratch>::Lease scratch = scratch_pool_->Acquire();
  const cv::Mat glare = Glare(radiance, exposure_gain, scratch.get());
  const Vignette vignette(w, h, vignetting_k2_);

  RowContext ctx;
  ctx.radiance = &radiance;
  ctx.glare = &glare;
  ctx.glare_rows = scratch->glare_rows.data();
  ctx.vignette = &vignette;
  ctx.lut = lut_.data();
  ctx.lut_scale = lut_scale_;
  ctx.white = static_cast<float>(options_.white_point);
  ctx.gain = static_cast<float>(exposure_gain);
  // Electrons = exposed * full_well / white_point; shot variance = electrons
  // (Poisson as Gaussian), plus read noise, converted back to exposed units.
  const double units_per_electron = options_.white_point / options_.full_well_electrons;
  ctx.noise_a = static_cast<float>(units_per_electron);
  ctx.noise_b =
      static_cast<float>(std::pow(options_.read_noise_electrons * units_per_electron, 2));
  ctx.frame_key = slam::HashCombine(seed, frame_index);
  ctx.out = out;

  auto* row_fn =
      !glare.empty()
          ? (options_.noise ? &ApplyRow<true, true> : &ApplyRow<true, false>)
          : (options_.noise ? &ApplyRow<false, true> : &ApplyRow<false, false>);
  ForRows(h, options_.num_threads, [&](int y0, int y1) {
    thread_local RowBuffers buffers;
    buffers.Resize(w);
    for (int y = y0; y < y1; ++y) row_fn(ctx, y, &buffers);
  });
}

}  // namespace ptisim::sim
