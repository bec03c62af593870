#include "sim/segmenter/segmenter.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include <opencv2/imgproc.hpp>

#include "sim/segmenter/noise_field.h"
#include "slam/core/check.h"
#include "slam/core/error.h"
#include "slam/core/random.h"

namespace ptisim::sim {
namespace {

using Options = SimulatedSegmenter::Options;

// Independent random streams, one per effect, so that turning one effect up
// does not reshuffle the others.
enum class Stream : uint64_t { kMiss = 1, kEdge, kGlintHole, kVoid, kBlob, kPhase };

uint64_t StreamSeed(uint64_t seed, Stream stream, uint64_t key) {
  return slam::HashCombine(slam::HashCombine(seed, static_cast<uint64_t>(stream)), key);
}

// The visible pixels of one (instance id, class) pair in this frame.
struct InstanceStats {
  uint32_t key = 0;  // id << 8 | class
  uint16_t id = 0;
  ObjectClass object_class = ObjectClass::kSky;
  int area = 0;
  int x0 = 1 << 30, y0 = 1 << 30, x1 = -1, y1 = -1;  // inclusive bounding box
  double sum_x = 0.0, sum_y = 0.0;
  std::vector<float> depths;  // finite depths, insulators only
  double cx() const { return sum_x / area; }
  double cy() const { return sum_y / area; }
  cv::Rect Box(int pad, const cv::Size& image) const {
    return cv::Rect(x0 - pad, y0 - pad, x1 - x0 + 1 + 2 * pad, y1 - y0 + 1 + 2 * pad) &
           cv::Rect(0, 0, image.width, image.height);
  }
};

// One pass over the id layers; sorted by key so iteration is reproducible.
std::vector<InstanceStats> CollectInstances(const RenderedFrame& f) {
  std::unordered_map<uint32_t, size_t> slot;
  std::vector<InstanceStats> stats;
  const bool with_depth = !f.depth.empty();
  // Row by row in runs of one (id, class): the sums of integer coordinates are
  // exact in doubles, so a run adds what its pixels would one by one.
  for (int y = 0; y < f.instance.rows; ++y) {
    const uint16_t* id = f.instance.ptr<uint16_t>(y);
    const uint8_t* cls = f.object_class.ptr<uint8_t>(y);
    const float* depth = with_depth ? f.depth.ptr<float>(y) : nullptr;
    uint32_t last_key = ~0u;
    size_t last = 0;
    for (int x = 0; x < f.instance.cols;) {
      if (cls[x] == static_cast<uint8_t>(ObjectClass::kSky)) {
        ++x;
        continue;
      }
      int end = x + 1;  // one past the run
      while (end < f.instance.cols && id[end] == id[x] && cls[end] == cls[x]) ++end;
      const uint32_t key = static_cast<uint32_t>(id[x]) << 8 | cls[x];
      if (key != last_key) {
        auto [it, added] = slot.emplace(key, stats.size());
        if (added) {
          stats.emplace_back();
          stats.back().key = key;
          stats.back().id = id[x];
          stats.back().object_class = static_cast<ObjectClass>(cls[x]);
        }
        last_key = key;
        last = it->second;
      }
      InstanceStats& s = stats[last];
      const int length = end - x;
      s.area += length;
      s.x0 = std::min(s.x0, x), s.x1 = std::max(s.x1, end - 1);
      s.y0 = std::min(s.y0, y), s.y1 = std::max(s.y1, y);
      s.sum_x += 0.5 * (static_cast<double>(x) + (end - 1)) * length;
      s.sum_y += static_cast<double>(y) * length;
      if (depth != nullptr && s.object_class == ObjectClass::kInsulator) {
        for (int i = x; i < end; ++i) {
          if (std::isfinite(depth[i])) s.depths.push_back(depth[i]);
        }
      }
      x = end;
    }
  }
  std::sort(stats.begin(), stats.end(),
            [](const InstanceStats& a, const InstanceStats& b) { return a.key < b.key; });
  return stats;
}

// Probability that the network misses a whole string: small strings (few
// pixels) and distant ones are what a SegNet-class network drops first.
double MissProbability(const Options& o, InstanceStats* s) {
  if (o.miss_max_probability <= 0.0) return 0.0;
  const double p_area =
      1.0 / (1.0 + std::pow(s->area / o.miss_half_area_px, o.miss_area_slope));
  double p_depth = 0.0;
  if (o.miss_half_depth_m > 0.0 && !s->depths.empty()) {
    auto mid = s->depths.begin() + s->depths.size() / 2;
    std::nth_element(s->depths.begin(), mid, s->depths.end());
    p_depth = 1.0 / (1.0 + std::pow(o.miss_half_depth_m / *mid, o.miss_depth_slope));
  }
  return o.miss_max_probability * (1.0 - (1.0 - p_area) * (1.0 - p_depth));
}

// Where glints or clipping blind the network (0/255), grown by the halo
// radius; empty when the effect is off or the layers are absent.
cv::Mat BlindedMask(const Options& o, const RenderedFrame& f) {
  if (o.glint_hole_probability <= 0.0) return {};
  cv::Mat blinded = cv::Mat::zeros(f.instance.size(), CV_8UC1);
  if (!f.glint.empty()) blinded |= f.glint;
  if (!f.saturated.empty()) blinded |= f.saturated;
  if (o.glint_hole_grow_px > 0) {
    const int k = 2 * o.glint_hole_grow_px + 1;
    cv::dilate(blinded, blinded, cv::getStructuringElement(cv::MORPH_ELLIPSE, {k, k}));
  }
  return blinded;
}

// Context of one instance's pass: its region and its anchored noise frame.
struct InstanceFrame {
  cv::Rect roi;
  double cx = 0.0, cy = 0.0;  // anchor: the instance's pixel centroid
  double t = 0.0;             // time coordinate of the noise fields
};

// Ragged boundary: a pixel is kept when its signed distance to the true edge
// (positive inside, +-0.5 at the pixels next to it) plus the bias and an
// instance-anchored smooth noise stays positive. Zero bias and noise keep the
// mask exactly.
void RaggedEdges(const Options& o, const InstanceFrame& fr, uint64_t seed,
                 cv::Mat* mask) {
  cv::Mat inside, outside, inverted;
  cv::bitwise_not(*mask, inverted);
  cv::distanceTransform(*mask, inside, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  cv::distanceTransform(inverted, outside, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  const double reach = std::abs(o.edge_bias_px) + o.edge_noise_px + 0.5;
  for (int y = 0; y < mask->rows; ++y) {
    uint8_t* m = mask->ptr<uint8_t>(y);
    const float* din = inside.ptr<float>(y);
    const float* dout = outside.ptr<float>(y);
    for (int x = 0; x < mask->cols; ++x) {
      const double s = m[x] ? din[x] - 0.5 : 0.5 - dout[x];
      if (std::abs(s) > reach) continue;  // too far from the edge to change
      double shift = o.edge_bias_px;
      if (o.edge_noise_px > 0.0) {
        const double u = (fr.roi.x + x - fr.cx) / o.edge_scale_px;
        const double v = (fr.roi.y + y - fr.cy) / o.edge_scale_px;
        shift += o.edge_noise_px * (2.0 * SmoothNoise(seed, u, v, fr.t) - 1.0);
      }
      m[x] = s + shift > 0.0 ? 255 : 0;
    }
  }
}

// Voids (Section 3.2: "owing to the possible surface reflection ... there are
// occasionally voids"): predicted pixels lost where an anchored noise falls
// below the rate; inside the blinded region the rate is glint_hole_probability.
void Voids(const Options& o, const InstanceFrame& fr, const cv::Mat& blinded,
           uint64_t hole_seed, uint64_t void_seed, cv::Mat* mask) {
  for (int y = 0; y < mask->rows; ++y) {
    uint8_t* m = mask->ptr<uint8_t>(y);
    const uint8_t* b = blinded.empty() ? nullptr : blinded.ptr<uint8_t>(fr.roi.y + y);
    for (int x = 0; x < mask->cols; ++x) {
      if (!m[x]) continue;
      const double u = (fr.roi.x + x - fr.cx) / o.void_scale_px;
      const double v = (fr.roi.y + y - fr.cy) / o.void_scale_px;
      const bool blind = b && b[fr.roi.x + x];
      if ((blind && SmoothNoise(hole_seed, u, v, fr.t) < o.glint_hole_probability) ||
          (o.void_fraction > 0.0 &&
           SmoothNoise(void_seed, u, v, fr.t) < o.void_fraction)) {
        m[x] = 0;
      }
    }
  }
}

// The network's version of one insulator string, OR-ed into `out`.
void SegmentInstance(const Options& o, const RenderedFrame& f, const InstanceStats& s,
                     const cv::Mat& blinded, uint64_t seed, double t, cv::Mat* out) {
  const int pad = static_cast<int>(
      std::ceil(std::max(0.0, o.edge_bias_px) + o.edge_noise_px + o.fill_gaps_px + 2));
  InstanceFrame fr{s.Box(pad, f.instance.size()), s.cx(), s.cy(), t};
  cv::Mat mask = (f.instance(fr.roi) == s.id) &
                 (f.object_class(fr.roi) == static_cast<int>(ObjectClass::kInsulator));
  if (o.fill_gaps_px > 0) {
    const int k = 2 * o.fill_gaps_px + 1;
    cv::morphologyEx(mask, mask, cv::MORPH_CLOSE,
                     cv::getStructuringElement(cv::MORPH_ELLIPSE, {k, k}));
  }
  if (o.edge_bias_px != 0.0 || o.edge_noise_px > 0.0) {
    RaggedEdges(o, fr, StreamSeed(seed, Stream::kEdge, s.key), &mask);
  }
  if (!blinded.empty() || o.void_fraction > 0.0) {
    Voids(o, fr, blinded, StreamSeed(seed, Stream::kGlintHole, s.key),
          StreamSeed(seed, Stream::kVoid, s.key), &mask);
  }
  (*out)(fr.roi).setTo(1, mask);
}

// Smallest k with Poisson(lambda) CDF above u (inverse CDF: a slowly changing
// lambda rarely changes the count, which keeps blobs stable).
int PoissonQuantile(double lambda, double u) {
  double pmf = std::exp(-lambda), cdf = pmf;
  int k = 0;
  while (cdf <= u && k < 64) {
    ++k;
    pmf *= lambda / k;
    cdf += pmf;
  }
  return k;
}

// False-positive blobs: per instance, a Poisson number of ellipses placed at
// pixels of that instance (steel, fittings, ...), redrawn every
// false_blob_lifetime_frames with a per-instance phase. Clipped to non-sky.
void AddFalseBlobs(const Options& o, const RenderedFrame& f,
                   const std::vector<InstanceStats>& stats, uint64_t seed,
                   uint64_t frame_index, cv::Mat* out) {
  cv::Mat blobs = cv::Mat::zeros(f.instance.size(), CV_8UC1);
  bool any = false;
  for (const InstanceStats& s : stats) {
    const double per_kpx = o.false_blobs_per_kpx[static_cast<int>(s.object_class)];
    if (s.object_class == ObjectClass::kInsulator || per_kpx <= 0.0) continue;
    const double phase = slam::HashUniform(StreamSeed(seed, Stream::kPhase, s.key), 0);
    const auto epoch = static_cast<uint64_t>(std::floor(
        frame_index / static_cast<double>(o.false_blob_lifetime_frames) + phase));
    const uint64_t bs = StreamSeed(seed, Stream::kBlob, s.key);
    const int count =
        PoissonQuantile(per_kpx * s.area / 1000.0, slam::HashUniform(bs, epoch));
    const int w = s.x1 - s.x0 + 1, h = s.y1 - s.y0 + 1;
    for (int j = 0; j < count; ++j) {
      for (int attempt = 0; attempt < 8; ++attempt) {
        const int x =
            s.x0 + static_cast<int>(slam::HashUniform(bs, epoch, j, 2 * attempt) * w);
        const int y =
            s.y0 + static_cast<int>(slam::HashUniform(bs, epoch, j, 2 * attempt + 1) * h);
        if (f.instance.at<uint16_t>(y, x) != s.id ||
            f.object_class.at<uint8_t>(y, x) != static_cast<uint8_t>(s.object_class)) {
          continue;
        }
        const double r =
            o.false_blob_radius_px * (0.5 + slam::HashUniform(bs, epoch, j, 100));
        const double aspect = 0.5 + 0.5 * slam::HashUniform(bs, epoch, j, 101);
        const cv::Size axes(std::max(1, static_cast<int>(std::lround(r))),
                            std::max(1, static_cast<int>(std::lround(r * aspect))));
        cv::ellipse(blobs, {x, y}, axes, 180.0 * slam::HashUniform(bs, epoch, j, 102),
                    0.0, 360.0, cv::Scalar(255), cv::FILLED);
        any = true;
        break;
      }
    }
  }
  if (!any) return;
  blobs &= f.object_class != static_cast<int>(ObjectClass::kSky);
  out->setTo(1, blobs);
}

}  // namespace

bool SimulatedSegmenter::Options::Check() const {
  const auto unit = [](double v) { return v >= 0.0 && v <= 1.0; };
  bool ok = unit(miss_max_probability) && miss_half_area_px > 0.0 &&
            miss_area_slope > 0.0 && miss_half_depth_m >= 0.0 && miss_depth_slope > 0.0 &&
            unit(glint_hole_probability) && glint_hole_grow_px >= 0 &&
            glint_hole_grow_px <= 50 && void_fraction >= 0.0 && void_fraction < 1.0 &&
            void_scale_px > 0.0 && std::abs(edge_bias_px) <= 50.0 &&
            edge_noise_px >= 0.0 && edge_noise_px <= 50.0 && edge_scale_px > 0.0 &&
            fill_gaps_px >= 0 && fill_gaps_px <= 50 && false_blob_radius_px > 0.0 &&
            false_blob_radius_px <= 200.0 && false_blob_lifetime_frames >= 1 &&
            coherence_frames > 0.0 && latency_frames >= 0;
  for (double d : false_blobs_per_kpx) ok = ok && d >= 0.0 && d <= 100.0;
  return ok;
}

SimulatedSegmenter::SimulatedSegmenter(const Options& options) : options_(options) {
  if (!options.Check()) throw slam::InputError("segmenter options out of range");
}

cv::Mat SimulatedSegmenter::Segment(const RenderedFrame& frame, uint64_t seed,
                                    uint64_t frame_index) const {
  PTISIM_CHECK(frame.instance.type() == CV_16UC1 &&
               frame.object_class.type() == CV_8UC1 &&
               frame.instance.size() == frame.object_class.size())
      << "segmenter needs the instance and object_class layers";
  for (const cv::Mat* m : {&frame.glint, &frame.saturated}) {
    PTISIM_CHECK(m->empty() ||
                 (m->type() == CV_8UC1 && m->size() == frame.instance.size()));
  }
  PTISIM_CHECK(frame.depth.empty() || (frame.depth.type() == CV_32FC1 &&
                                       frame.depth.size() == frame.instance.size()));
  const Options& o = options_;
  cv::Mat out = cv::Mat::zeros(frame.instance.size(), CV_8UC1);
  std::vector<InstanceStats> stats = CollectInstances(frame);
  const cv::Mat blinded = BlindedMask(o, frame);
  const double t = frame_index / o.coherence_frames;
  for (InstanceStats& s : stats) {
    if (s.object_class != ObjectClass::kInsulator) continue;
    // The miss decision is a smooth noise sampled along time at an
    // instance-specific point: a string stays missed (or found) for a while.
    const uint64_t ms = StreamSeed(seed, Stream::kMiss, s.key);
    const double p = MissProbability(o, &s);
    if (p > 0.0 && SmoothNoise(ms, 1e3 * slam::HashUniform(ms, 1),
                               1e3 * slam::HashUniform(ms, 2), t) < p) {
      continue;
    }
    SegmentInstance(o, frame, s, blinded, seed, t, &out);
  }
  AddFalseBlobs(o, frame, stats, seed, frame_index, &out);
  return out;
}

}  // namespace ptisim::sim
