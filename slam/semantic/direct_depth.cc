#include "slam/semantic/direct_depth.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>

#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include "slam/core/check.h"

// PTI-SLAM Sec. 3.2.1, "Semi-Dense Mapping for RoIs". Readings of the text
// where it leaves a choice:
// - Depth is z along the reference optical axis ("the distance from P to image
//   plane I_r", eq. 5); the filter state is inverse z, mu = 1 / z.
// - Eq. 5 searches d_ini +- 3 sigma; since sigma is the std of the inverse-depth
//   Gaussian of eq. 7, the interval is taken in inverse depth, mu +- 3 sigma,
//   clamped at mu >= 0 (a point at infinity still projects: its vanishing point).
// - "d_ini and sigma ... automatically iteratively updated in the depth
//   filter": the prior N(1 / d_ini, sigma_0^2) is the filter's initial state,
//   fused by eq. 7 like any observation, and every later keyframe is searched
//   in the current mu +- 3 sigma. The prior's weight in a kept estimate is at
//   most (final / initial sigma)^2 = 1e-4.
// - Blocks are compared axis-aligned without warping (the paper warps
//   nothing; baselines within a batch are short). Reference blocks sit at
//   integer pixels; current blocks are sampled bilinearly at points spaced at
//   most one pixel along the epipolar segment (clipped to the image), and the
//   best sample is refined by a parabola through its two neighbours' ZNCC
//   scores. A best sample at either end of the segment is no match (see
//   SearchEpipolar).
// - Eq. 8 is evaluated in inverse *range* (the triangle of Figure 5) for a
//   one-pixel error at the current camera, an angle of 2 atan(1 / (2 f)) with
//   f the mean focal length (as REMODE does), then converted to inverse z.
// - Only successful matches update a pixel; a kept pixel needs
//   `min_observations` of them (a single match is never confirmed by a second
//   keyframe) and a final sigma below the threshold (Sec. 3.2.1, last
//   paragraph).

namespace ptisim::slam {
namespace {

// Lower bound of a candidate's depth in the current camera relative to its
// depth in the reference camera (dimensionless: keeps the search in front).
constexpr double kMinCurrentDepthRatio = 1e-3;
// A current block with variance below this (grey levels^2 x pixels) is flat.
constexpr double kFlatBlockVariance = 1e-3;
// Offset subtracted when converting images to float (better conditioned sums).
constexpr double kGreyOffset = 128.0;

// A selected reference pixel and its inverse-depth filter state.
struct PixelState {
  Eigen::Vector2i pixel;
  Eigen::Vector3d ray;  // (x, y, 1) on the normalised plane: point = ray / mu
  double mu = 0.0;
  double variance = 0.0;
  int observations = 0;
  int misses = 0;          // searches without a match
  double max_sigma = 0.0;  // final threshold at this pixel's prior depth
};

// Selected pixels and their reference blocks, zero-mean and unit-norm,
// block_px^2 floats per pixel, in the same order.
struct Selection {
  std::vector<PixelState> pixels;
  std::vector<float> blocks;
};

// Sec. 3.2.1: "only the pixels that exceed the gradient threshold of 50 are
// selected". Also requires the whole block inside the image and not flat.
Selection SelectPixels(const Camera& camera, const cv::Mat& gray, const cv::Mat& mask,
                       const cv::Mat& prior_depth, const DirectDepthOptions& options) {
  cv::Mat gx, gy;
  cv::Sobel(gray, gx, CV_32F, 1, 0, 3);
  cv::Sobel(gray, gy, CV_32F, 0, 1, 3);
  const int r = options.block_px / 2;
  const int n = options.block_px * options.block_px;
  const double threshold2 = options.gradient_threshold * options.gradient_threshold;
  Selection selection;
  std::vector<double> values(n);
  for (int y = r; y < gray.rows - r; ++y) {
    const uint8_t* mask_row = mask.ptr<uint8_t>(y);
    const float* gx_row = gx.ptr<float>(y);
    const float* gy_row = gy.ptr<float>(y);
    for (int x = r; x < gray.cols - r; ++x) {
      if (mask_row[x] == 0) continue;
      const double g2 = double(gx_row[x]) * gx_row[x] + double(gy_row[x]) * gy_row[x];
      if (!(g2 > threshold2)) continue;
      double sum = 0.0;
      for (int i = 0; i < options.block_px; ++i) {
        const uint8_t* row = gray.ptr<uint8_t>(y - r + i) + (x - r);
        for (int j = 0; j < options.block_px; ++j) {
          values[i * options.block_px + j] = row[j];
          sum += row[j];
        }
      }
      const double mean = sum / n;
      double norm2 = 0.0;
      for (double& v : values) {
        v -= mean;
        norm2 += v * v;
      }
      if (norm2 < kFlatBlockVariance) continue;
      const double inv_norm = 1.0 / std::sqrt(norm2);
      for (const double v : values) selection.blocks.push_back(float(v * inv_norm));
      PixelState state;
      state.pixel = {x, y};
      state.ray = camera.CamFromImg(Eigen::Vector2d(x, y));
      // The paper's constants, relative to d_ini, re-applied at this prior.
      const double d_ini = prior_depth.at<float>(y, x);
      PTISIM_CHECK(std::isfinite(d_ini) && d_ini > 0.0);
      const double sigma0 = options.initial_sigma_x_depth / d_ini;
      state.mu = 1.0 / d_ini;
      state.variance = sigma0 * sigma0;
      state.max_sigma = options.final_sigma_x_depth / d_ini;
      selection.pixels.push_back(state);
    }
  }
  return selection;
}

// One later keyframe, prepared for searching.
struct View {
  cv::Mat image;                   // CV_32F, grey - kGreyOffset
  Eigen::Matrix3d r_cur_ref;       // cur_from_ref rotation
  Eigen::Vector3d t_cur_ref;       // cur_from_ref translation
  Eigen::Vector3d cur_centre_ref;  // current camera centre in the reference frame
};

// Eq. 4 between a unit-norm zero-mean reference block and the block of `image`
// centred at (u, v), sampled bilinearly (all taps share one set of weights).
// The caller guarantees the block and its +1 bilinear neighbours are inside.
double BlockZncc(const cv::Mat& image, double u, double v, const float* reference,
                 int block_px) {
  const int r = block_px / 2;
  const int x0 = int(std::floor(u)), y0 = int(std::floor(v));
  PTISIM_CHECK(x0 >= r && y0 >= r && x0 + r + 1 < image.cols && y0 + r + 1 < image.rows);
  const float ax = float(u - x0), ay = float(v - y0);
  const float w00 = (1 - ax) * (1 - ay), w01 = ax * (1 - ay);
  const float w10 = (1 - ax) * ay, w11 = ax * ay;
  const size_t stride = image.step1();
  const float* top_left = image.ptr<float>(y0 - r) + (x0 - r);
  // Float sums suffice: block_px^2 terms of magnitude <= 128 (grey - 128).
  float sum = 0.0f, sum2 = 0.0f, cross = 0.0f;
  for (int i = 0; i < block_px; ++i) {
    const float* p0 = top_left + i * stride;
    const float* p1 = p0 + stride;
    const float* a = reference + i * block_px;
    for (int j = 0; j < block_px; ++j) {
      const float b = w00 * p0[j] + w01 * p0[j + 1] + w10 * p1[j] + w11 * p1[j + 1];
      sum += b;
      sum2 += b * b;
      cross += a[j] * b;
    }
  }
  const double variance = double(sum2) - double(sum) * sum / (block_px * block_px);
  if (variance < kFlatBlockVariance) return std::numeric_limits<double>::quiet_NaN();
  return cross / std::sqrt(variance);
}

// Clips the segment p0 + s (p1 - p0), s in [s_lo, s_hi], to a rectangle
// (Liang-Barsky). Returns false when nothing is left.
bool ClipSegment(const Eigen::Vector2d& p0, const Eigen::Vector2d& p1,
                 const Eigen::Vector2d& lo, const Eigen::Vector2d& hi, double* s_lo,
                 double* s_hi) {
  const Eigen::Vector2d d = p1 - p0;
  for (int k = 0; k < 2; ++k) {
    const double bounds[2][2] = {{-d[k], p0[k] - lo[k]}, {d[k], hi[k] - p0[k]}};
    for (const auto& pq : bounds) {
      if (pq[0] == 0.0) {
        if (pq[1] < 0.0) return false;
        continue;
      }
      const double s = pq[1] / pq[0];
      if (pq[0] < 0.0) {
        *s_lo = std::max(*s_lo, s);
      } else {
        *s_hi = std::min(*s_hi, s);
      }
    }
  }
  return *s_lo <= *s_hi;
}

enum class SearchResult { kNotSearched, kNoMatch, kMatch };

// Eq. 5-6 and 4: searches the epipolar segment of inverse depths [rho_lo,
// rho_hi] of `state` in `view` and returns the matched inverse depth in
// `*rho`. `scores` is scratch space.
SearchResult SearchEpipolar(const Camera& camera, const View& view,
                            const PixelState& state, const float* block, double rho_lo,
                            double rho_hi, const DirectDepthOptions& options,
                            std::vector<double>* scores, double* rho) {
  // A reference point ray / rho maps to the current camera as (a + rho b) / rho.
  const Eigen::Vector3d a = view.r_cur_ref * state.ray;
  const Eigen::Vector3d& b = view.t_cur_ref;
  // Keep the current depth a_z + rho b_z positive over the interval.
  const double z_min = kMinCurrentDepthRatio;  // a_z + rho b_z = z_cur / z_ref
  if (b.z() > 0.0) {
    rho_lo = std::max(rho_lo, (z_min - a.z()) / b.z());
  } else if (b.z() < 0.0) {
    rho_hi = std::min(rho_hi, (z_min - a.z()) / b.z());
  } else if (a.z() < z_min) {
    return SearchResult::kNotSearched;
  }
  if (!(rho_lo <= rho_hi)) return SearchResult::kNotSearched;
  const auto project = [&](double r) {
    const Eigen::Vector3d h = a + r * b;
    return Eigen::Vector2d(camera.fx * h.x() / h.z() + camera.cx,
                           camera.fy * h.y() / h.z() + camera.cy);
  };
  const Eigen::Vector2d p_lo = project(rho_lo), p_hi = project(rho_hi);
  // Block centres whose bilinear taps stay inside the image.
  const double r = options.block_px / 2;
  // A margin keeps rounding in start + i * step from reaching outside.
  constexpr double kMargin = 1e-6;
  const Eigen::Vector2d box_lo(r + kMargin, r + kMargin);
  const Eigen::Vector2d box_hi(camera.width - 1 - r - kMargin,
                               camera.height - 1 - r - kMargin);
  double s_lo = 0.0, s_hi = 1.0;
  if (!ClipSegment(p_lo, p_hi, box_lo, box_hi, &s_lo, &s_hi)) {
    return SearchResult::kNotSearched;
  }
  const Eigen::Vector2d start = p_lo + s_lo * (p_hi - p_lo);
  const Eigen::Vector2d step_all = (s_hi - s_lo) * (p_hi - p_lo);
  // Step along the segment at most one pixel at a time (Sec. 3.2.1).
  const int steps = std::max(2, int(std::ceil(step_all.norm())));
  const Eigen::Vector2d step = step_all / steps;
  scores->resize(steps + 1);
  int best = -1;
  double best_score = -std::numeric_limits<double>::infinity();
  for (int i = 0; i <= steps; ++i) {
    const Eigen::Vector2d q = start + i * step;
    const double score = BlockZncc(view.image, q.x(), q.y(), block, options.block_px);
    (*scores)[i] = score;
    if (score > best_score) {  // NaN never wins
      best_score = score;
      best = i;
    }
  }
  if (best < 0 || !(best_score > options.zncc_threshold)) return SearchResult::kNoMatch;
  // The best block must be a peak inside the segment: a maximum at an end
  // means the match lies beyond it (outside the image or the +-3 sigma domain),
  // and on smooth texture the end block still scores high a pixel or two off.
  if (best == 0 || best == steps) return SearchResult::kNoMatch;
  // Subpixel: vertex of the parabola through the best score and its neighbours.
  double offset = 0.0;
  const double sm = (*scores)[best - 1], sp = (*scores)[best + 1];
  const double curvature = sm - 2.0 * best_score + sp;
  if (std::isfinite(sm) && std::isfinite(sp) && curvature < 0.0) {
    offset = std::clamp(0.5 * (sm - sp) / curvature, -0.5, 0.5);
  }
  const Eigen::Vector2d q = start + (best + offset) * step;
  // Triangulate: m (a_z + rho b_z) = a_xy + rho b_xy, least squares in rho.
  const double mx = (q.x() - camera.cx) / camera.fx, my = (q.y() - camera.cy) / camera.fy;
  const double cx = mx * b.z() - b.x(), cy = my * b.z() - b.y();
  const double dx = a.x() - mx * a.z(), dy = a.y() - my * a.z();
  const double denominator = cx * cx + cy * cy;
  if (!(denominator > 0.0)) return SearchResult::kNoMatch;
  *rho = (cx * dx + cy * dy) / denominator;
  return *rho > 0.0 ? SearchResult::kMatch : SearchResult::kNoMatch;
}

}  // namespace

bool DirectDepthOptions::Check() const {
  return std::isfinite(initial_sigma_x_depth) && initial_sigma_x_depth > 0.0 &&
         std::isfinite(final_sigma_x_depth) && final_sigma_x_depth > 0.0 &&
         std::isfinite(gradient_threshold) && gradient_threshold >= 0.0 &&
         block_px >= 3 && block_px % 2 == 1 && std::isfinite(zncc_threshold) &&
         zncc_threshold > -1.0 && zncc_threshold < 1.0 && std::isfinite(search_sigmas) &&
         search_sigmas > 0.0 && min_observations >= 1 && give_up_after_misses >= 0;
}

double Zncc(const cv::Mat& a, const Eigen::Vector2i& centre_a, const cv::Mat& b,
            const Eigen::Vector2i& centre_b, int block_px) {
  PTISIM_CHECK(a.type() == CV_8UC1 && b.type() == CV_8UC1);
  PTISIM_CHECK(block_px >= 1 && block_px % 2 == 1);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const int r = block_px / 2;
  const auto inside = [r](const cv::Mat& m, const Eigen::Vector2i& c) {
    return c.x() >= r && c.y() >= r && c.x() + r < m.cols && c.y() + r < m.rows;
  };
  if (!inside(a, centre_a) || !inside(b, centre_b)) return nan;
  const int n = block_px * block_px;
  double sum_a = 0.0, sum_b = 0.0;
  for (int i = -r; i <= r; ++i) {
    for (int j = -r; j <= r; ++j) {
      sum_a += a.at<uint8_t>(centre_a.y() + i, centre_a.x() + j);
      sum_b += b.at<uint8_t>(centre_b.y() + i, centre_b.x() + j);
    }
  }
  const double mean_a = sum_a / n, mean_b = sum_b / n;
  double cross = 0.0, var_a = 0.0, var_b = 0.0;
  for (int i = -r; i <= r; ++i) {
    for (int j = -r; j <= r; ++j) {
      const double da = a.at<uint8_t>(centre_a.y() + i, centre_a.x() + j) - mean_a;
      const double db = b.at<uint8_t>(centre_b.y() + i, centre_b.x() + j) - mean_b;
      cross += da * db;
      var_a += da * da;
      var_b += db * db;
    }
  }
  if (var_a < kFlatBlockVariance || var_b < kFlatBlockVariance) return nan;
  return cross / std::sqrt(var_a * var_b);
}

InverseDepthGaussian FuseInverseDepth(const InverseDepthGaussian& estimate,
                                      const InverseDepthGaussian& observation) {
  // Eq. 7: the product of the two Gaussians.
  const double total = estimate.variance + observation.variance;
  PTISIM_CHECK(total > 0.0);
  InverseDepthGaussian fused;
  fused.mean =
      (observation.variance * estimate.mean + estimate.variance * observation.mean) /
      total;
  fused.variance = estimate.variance * observation.variance / total;
  return fused;
}

double DisparityInverseRangeSigma(const Eigen::Vector3d& ray_ref, double range,
                                  const Eigen::Vector3d& cur_centre_ref,
                                  double pixel_angle_rad) {
  // Eq. 8 on the triangle O_r, O_c, P of Figure 5: alpha at O_r, beta at O_c;
  // a match one pixel off turns beta into beta' = beta + pixel angle, and the
  // sine rule gives the erroneous range |t| sin(beta') / sin(gamma').
  const double t_norm = cur_centre_ref.norm();
  PTISIM_CHECK(t_norm > 0.0 && range > 0.0);
  const Eigen::Vector3d a = ray_ref * range - cur_centre_ref;
  const double alpha =
      std::acos(std::clamp(ray_ref.dot(cur_centre_ref) / t_norm, -1.0, 1.0));
  const double beta =
      std::acos(std::clamp(-a.dot(cur_centre_ref) / (a.norm() * t_norm), -1.0, 1.0));
  const double beta_plus = beta + pixel_angle_rad;
  const double gamma_plus = M_PI - alpha - beta_plus;
  const double inverse_range_plus = std::sin(gamma_plus) / (t_norm * std::sin(beta_plus));
  return std::abs(1.0 / range - inverse_range_plus);
}

std::vector<DepthPixel> EstimateDepths(const Camera& camera, const DepthView& reference,
                                       const std::vector<DepthView>& later,
                                       const cv::Mat& mask, double scene_depth,
                                       const DirectDepthOptions& options,
                                       DirectDepthStats* stats) {
  PTISIM_CHECK(std::isfinite(scene_depth) && scene_depth > 0.0);
  const cv::Mat prior(mask.size(), CV_32F, cv::Scalar(scene_depth));
  return EstimateDepths(camera, reference, later, mask, prior, options, stats);
}

namespace {

// One later view's epipolar search for every selected pixel, fused into
// its inverse-depth estimate (eq. 8); counts into `stats`.
void SearchView(const Camera& camera, const View& view, const DirectDepthOptions& options,
                double pixel_angle, Selection* selection, DirectDepthStats* stats) {
  const int block_size = options.block_px * options.block_px;
  // Pixels are independent: searched in parallel stripes, each pixel's
  // result the same on any thread count (deterministic).
  std::atomic<int> searched{0}, matches{0};
  const int count = static_cast<int>(selection->pixels.size());
  cv::parallel_for_(
      cv::Range(0, count),
      [&](const cv::Range& range) {
        std::vector<double> scores;
        scores.reserve(2 * (camera.width + camera.height));
        int stripe_searched = 0, stripe_matches = 0;
        for (int i = range.start; i < range.end; ++i) {
          PixelState& state = selection->pixels[i];
          if (options.give_up_after_misses > 0 && state.observations == 0 &&
              state.misses >= options.give_up_after_misses) {
            continue;
          }
          const double sigma = std::sqrt(state.variance);
          const double rho_lo = std::max(0.0, state.mu - options.search_sigmas * sigma);
          const double rho_hi = state.mu + options.search_sigmas * sigma;
          double rho = 0.0;
          const SearchResult result = SearchEpipolar(
              camera, view, state, selection->blocks.data() + i * block_size, rho_lo,
              rho_hi, options, &scores, &rho);
          if (result == SearchResult::kNotSearched) continue;
          ++stripe_searched;
          if (result != SearchResult::kMatch) {
            ++state.misses;
            continue;
          }
          ++stripe_matches;
          // Eq. 8 in inverse range, then to inverse z: 1/z = |ray| / range.
          const double ray_norm = state.ray.norm();
          const double sigma_obs =
              ray_norm * DisparityInverseRangeSigma(state.ray / ray_norm, ray_norm / rho,
                                                    view.cur_centre_ref, pixel_angle);
          const InverseDepthGaussian fused =
              FuseInverseDepth({state.mu, state.variance}, {rho, sigma_obs * sigma_obs});
          state.mu = fused.mean;
          state.variance = fused.variance;
          ++state.observations;
        }
        searched += stripe_searched;
        matches += stripe_matches;
      },
      16);
  stats->searched += searched;
  stats->matches += matches;
}

// The estimates to keep, as points in the reference camera.
std::vector<DepthPixel> Trusted(const Selection& selection,
                                const DirectDepthOptions& options) {
  // Sec. 3.2.1, last paragraph: drop untrustworthy estimates.
  std::vector<DepthPixel> out;
  for (const PixelState& state : selection.pixels) {
    const double sigma = std::sqrt(state.variance);
    if (state.observations < options.min_observations || !(sigma <= state.max_sigma) ||
        !(state.mu > 0.0)) {
      continue;
    }
    DepthPixel pixel;
    pixel.pixel = state.pixel;
    pixel.inverse_depth = state.mu;
    pixel.sigma = sigma;
    pixel.observations = state.observations;
    pixel.point_ref = state.ray / state.mu;
    out.push_back(pixel);
  }
  return out;
}

}  // namespace

std::vector<DepthPixel> EstimateDepths(const Camera& camera, const DepthView& reference,
                                       const std::vector<DepthView>& later,
                                       const cv::Mat& mask, const cv::Mat& prior_depth,
                                       const DirectDepthOptions& options,
                                       DirectDepthStats* stats) {
  PTISIM_CHECK(options.Check());
  PTISIM_CHECK(camera.Check() && !camera.HasDistortion());
  const cv::Size size(camera.width, camera.height);
  PTISIM_CHECK(prior_depth.type() == CV_32FC1 && prior_depth.size() == size);
  PTISIM_CHECK(reference.gray.type() == CV_8UC1 && reference.gray.size() == size);
  PTISIM_CHECK(mask.type() == CV_8UC1 && mask.size() == size);
  for (const DepthView& view : later) {
    PTISIM_CHECK(view.gray.type() == CV_8UC1 && view.gray.size() == size);
  }
  DirectDepthStats local_stats;
  DirectDepthStats& s = stats != nullptr ? *stats : local_stats;
  s = DirectDepthStats();

  Selection selection = SelectPixels(camera, reference.gray, mask, prior_depth, options);
  const double depth_scale =
      selection.pixels.empty() ? 1.0 : 1.0 / selection.pixels[0].mu;
  s.selected = int(selection.pixels.size());

  const double pixel_angle = 2.0 * std::atan(1.0 / (camera.fx + camera.fy));
  const Rigid3d world_from_ref = reference.cam_from_world.Inverse();
  View view;
  for (const DepthView& later_view : later) {
    const Rigid3d cur_from_ref = later_view.cam_from_world * world_from_ref;
    view.r_cur_ref = cur_from_ref.RotationMatrix();
    view.t_cur_ref = cur_from_ref.translation;
    view.cur_centre_ref = cur_from_ref.Inverse().translation;
    // No baseline, no depth (a pure rotation carries no parallax).
    if (!(view.cur_centre_ref.norm() > 1e-9 * depth_scale)) continue;
    later_view.gray.convertTo(view.image, CV_32F, 1.0, -kGreyOffset);
    SearchView(camera, view, options, pixel_angle, &selection, &s);
  }

  std::vector<DepthPixel> out = Trusted(selection, options);
  s.kept = int(out.size());
  return out;
}

}  // namespace ptisim::slam
