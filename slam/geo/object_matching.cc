#include "slam/geo/object_matching.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <set>
#include <sstream>
#include <tuple>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include "slam/core/check.h"
#include "slam/core/random.h"

namespace ptisim::slam {

bool ObjectMatchingOptions::Check() const {
  return inlier_m > 0.0 && min_pairs >= 3 && ambiguity_margin >= 0.0 &&
         min_scale >= 0.0 && max_scale >= 0.0 &&
         (max_scale == 0.0 || max_scale >= min_scale) && max_slam_triples >= 1 &&
         min_inlier_fraction >= 0.0 && min_inlier_fraction <= 1.0;
}

bool ObjectMatch::ok() const { return pairs.size() >= 3 && !ambiguous && reason.empty(); }

Sim3d FitSim3(const std::vector<Eigen::Vector3d>& from,
              const std::vector<Eigen::Vector3d>& to) {
  PTISIM_CHECK(from.size() == to.size() && from.size() >= 3);
  Eigen::Matrix3Xd src(3, from.size()), dst(3, to.size());
  for (size_t i = 0; i < from.size(); ++i) {
    src.col(i) = from[i];
    dst.col(i) = to[i];
  }
  // Eigen::umeyama flips the last singular direction when det(U V^T) < 0,
  // so the rotation is always proper (Umeyama 1991, eq. 39-43).
  const Eigen::Matrix4d m = Eigen::umeyama(src, dst, /*with_scaling=*/true);
  const Eigen::Matrix3d sr = m.topLeftCorner<3, 3>();
  const double scale = std::cbrt(sr.determinant());
  if (!(scale > 0.0))
    return Sim3d(0.0, Eigen::Quaterniond::Identity(), m.col(3).head<3>());
  return Sim3d(scale, Eigen::Quaterniond(sr / scale), m.topRightCorner<3, 1>());
}

double SecondaryExtent(const std::vector<Eigen::Vector3d>& points) {
  PTISIM_CHECK(!points.empty());
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : points) mean += p;
  mean /= static_cast<double>(points.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const Eigen::Vector3d& p : points) cov += (p - mean) * (p - mean).transpose();
  cov /= static_cast<double>(points.size());
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov, Eigen::EigenvaluesOnly);
  return std::sqrt(std::max(0.0, eig.eigenvalues()(1)));  // ascending: (1) is the middle
}

namespace {

using Pairs = std::vector<std::pair<int, int>>;

class Matcher {
 public:
  Matcher(const std::vector<Eigen::Vector3d>& slam,
          const std::vector<Eigen::Vector3d>& enu, const ObjectMatchingOptions& options)
      : slam_(slam), enu_(enu), options_(options), enu_dist_(enu.size(), enu.size()) {
    for (size_t a = 0; a < enu.size(); ++a)
      for (size_t b = 0; b < enu.size(); ++b) enu_dist_(a, b) = (enu[a] - enu[b]).norm();
  }

  std::vector<ObjectHypothesis> Run();

 private:
  void TrySlamTriple(int i, int j, int k);
  void TryHypothesis(const std::array<int, 3>& s, const std::array<int, 3>& e);
  bool Known(const std::array<int, 3>& s, const std::array<int, 3>& e) const;
  Pairs Assign(const Sim3d& enu_from_slam, double gate_m) const;
  Sim3d Fit(const Pairs& pairs) const;
  bool ScaleAllowed(double scale) const;

  const std::vector<Eigen::Vector3d>& slam_;
  const std::vector<Eigen::Vector3d>& enu_;
  const ObjectMatchingOptions& options_;
  Eigen::MatrixXd enu_dist_;  // distances between surveyed objects, m
  std::vector<ObjectHypothesis> answers_;
  std::set<Pairs> seen_;    // the assignments of answers_
  std::vector<int> large_;  // answers_ with more than 3 pairs
};

double Dist(const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return (a - b).norm(); }

// Height of the triangle over its longest side.
double TriangleHeight(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                      const Eigen::Vector3d& c) {
  const double longest = std::max({Dist(a, b), Dist(b, c), Dist(a, c)});
  if (longest <= 0.0) return 0.0;
  return (b - a).cross(c - a).norm() / longest;
}

bool Matcher::ScaleAllowed(double scale) const {
  if (!(scale > 0.0)) return false;
  if (options_.min_scale > 0.0 && scale < options_.min_scale) return false;
  if (options_.max_scale > 0.0 && scale > options_.max_scale) return false;
  return true;
}

Sim3d Matcher::Fit(const Pairs& pairs) const {
  std::vector<Eigen::Vector3d> from, to;
  for (const auto& [s, e] : pairs) {
    from.push_back(slam_[s]);
    to.push_back(enu_[e]);
  }
  return FitSim3(from, to);
}

// Greedy unique assignment: candidate pairs within `gate_m` after the
// transform, closest first, each object used once.
Pairs Matcher::Assign(const Sim3d& enu_from_slam, double gate_m) const {
  std::vector<std::tuple<double, int, int>> candidates;
  for (int s = 0; s < static_cast<int>(slam_.size()); ++s) {
    const Eigen::Vector3d p = enu_from_slam * slam_[s];
    for (int e = 0; e < static_cast<int>(enu_.size()); ++e) {
      const double d = Dist(p, enu_[e]);
      if (d <= gate_m) candidates.emplace_back(d, s, e);
    }
  }
  std::sort(candidates.begin(), candidates.end());
  std::vector<bool> slam_used(slam_.size(), false), enu_used(enu_.size(), false);
  Pairs pairs;
  for (const auto& [d, s, e] : candidates) {
    if (slam_used[s] || enu_used[e]) continue;
    slam_used[s] = enu_used[e] = true;
    pairs.emplace_back(s, e);
  }
  std::sort(pairs.begin(), pairs.end());
  return pairs;
}

// A hypothesis whose three pairs all belong to an answer found already would
// only find that answer again. (Three-pair answers are their own triangle,
// met once, so only larger ones are searched.)
bool Matcher::Known(const std::array<int, 3>& s, const std::array<int, 3>& e) const {
  for (int index : large_) {
    const Pairs& pairs = answers_[index].pairs;
    int found = 0;
    for (int t = 0; t < 3; ++t)
      found += std::binary_search(pairs.begin(), pairs.end(), std::make_pair(s[t], e[t]));
    if (found == 3) return true;
  }
  return false;
}

// Verify: refit on all pairs within the gate until the assignment is stable.
// The first gate is doubled because a triangle's fit carries its own noise.
void Matcher::TryHypothesis(const std::array<int, 3>& s, const std::array<int, 3>& e) {
  if (Known(s, e)) return;
  Pairs triple = {{s[0], e[0]}, {s[1], e[1]}, {s[2], e[2]}};
  Sim3d t = Fit(triple);
  if (!ScaleAllowed(t.scale)) return;
  double sq = 0.0;
  for (const auto& [a, b] : triple) sq += (t * slam_[a] - enu_[b]).squaredNorm();
  // The true transform leaves every inlier within inlier_m, so the least-
  // squares one has RMS <= inlier_m on the triangle.
  if (std::sqrt(sq / 3.0) > options_.inlier_m) return;
  Pairs pairs = Assign(t, 2.0 * options_.inlier_m);
  for (int iteration = 0; iteration < 10; ++iteration) {
    if (pairs.size() < 3) return;
    t = Fit(pairs);
    Pairs next = Assign(t, options_.inlier_m);
    if (next == pairs) break;
    pairs = std::move(next);
  }
  if (pairs.size() < 3) return;
  t = Fit(pairs);
  if (!ScaleAllowed(t.scale)) return;
  if (!seen_.insert(pairs).second) return;
  ObjectHypothesis answer;
  sq = 0.0;
  for (const auto& [a, b] : pairs) sq += (t * slam_[a] - enu_[b]).squaredNorm();
  answer.rms_m = std::sqrt(sq / static_cast<double>(pairs.size()));
  answer.score = static_cast<double>(pairs.size()) - answer.rms_m / options_.inlier_m;
  answer.pairs = std::move(pairs);
  answer.enu_from_slam = t;
  if (answer.pairs.size() > 3) large_.push_back(static_cast<int>(answers_.size()));
  answers_.push_back(std::move(answer));
}

// SLAM triangle (i, j, k) with (i, j) its longest side, against every ordered
// survey triangle (a, b, c). Every inlier lies within tau of its surveyed
// object after the true Sim(3), so each side satisfies |s d - D| <= 2 tau:
// the true scale s lies in [(D - 2 tau) / d, (D + 2 tau) / d] for all three
// sides (and within the optional bounds). An empty intersection rejects the
// triangle without a fit; this test is free of the unknown scale.
void Matcher::TrySlamTriple(int i, int j, int k) {
  const double tau2 = 2.0 * options_.inlier_m;
  const double d_ij = Dist(slam_[i], slam_[j]);
  const double d_ik = Dist(slam_[i], slam_[k]);
  const double d_jk = Dist(slam_[j], slam_[k]);
  if (d_ij <= 0.0 || TriangleHeight(slam_[i], slam_[j], slam_[k]) < 1e-3 * d_ij) return;
  const double bound_lo = options_.min_scale;
  const double bound_hi = options_.max_scale > 0.0 ? options_.max_scale : HUGE_VAL;
  const int m = static_cast<int>(enu_.size());
  for (int a = 0; a < m; ++a) {
    for (int b = 0; b < m; ++b) {
      if (b == a) continue;
      const double lo_ab = std::max(bound_lo, (enu_dist_(a, b) - tau2) / d_ij);
      const double hi_ab = std::min(bound_hi, (enu_dist_(a, b) + tau2) / d_ij);
      if (lo_ab > hi_ab) continue;
      for (int c = 0; c < m; ++c) {
        if (c == a || c == b) continue;
        const double lo = std::max(
            {lo_ab, (enu_dist_(a, c) - tau2) / d_ik, (enu_dist_(b, c) - tau2) / d_jk});
        const double hi = std::min(
            {hi_ab, (enu_dist_(a, c) + tau2) / d_ik, (enu_dist_(b, c) + tau2) / d_jk});
        if (lo > hi) continue;
        // A surveyed triangle thinner than the noise leaves the rotation about
        // its long side undetermined.
        if (TriangleHeight(enu_[a], enu_[b], enu_[c]) < options_.inlier_m) continue;
        TryHypothesis({i, j, k}, {a, b, c});
      }
    }
  }
}

std::vector<ObjectHypothesis> Matcher::Run() {
  const int n = static_cast<int>(slam_.size());
  std::vector<std::array<int, 3>> triples;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      for (int k = j + 1; k < n; ++k) triples.push_back({i, j, k});
  if (static_cast<int>(triples.size()) > options_.max_slam_triples) {
    // A seeded sample (Fisher-Yates prefix): deterministic, RANSAC-like.
    Rng rng(0x6e0a55u);
    for (int t = 0; t < options_.max_slam_triples; ++t)
      std::swap(triples[t],
                triples[rng.UniformInt(t, static_cast<int>(triples.size()) - 1)]);
    triples.resize(options_.max_slam_triples);
  }
  for (std::array<int, 3> t : triples) {
    // Put the longest side first: (t[0], t[1]).
    const double d01 = Dist(slam_[t[0]], slam_[t[1]]);
    const double d02 = Dist(slam_[t[0]], slam_[t[2]]);
    const double d12 = Dist(slam_[t[1]], slam_[t[2]]);
    if (d02 >= d01 && d02 >= d12)
      std::swap(t[1], t[2]);
    else if (d12 >= d01 && d12 >= d02)
      std::swap(t[0], t[2]);
    TrySlamTriple(t[0], t[1], t[2]);
  }
  std::sort(answers_.begin(), answers_.end(),
            [](const ObjectHypothesis& x, const ObjectHypothesis& y) {
              if (x.score != y.score) return x.score > y.score;
              return x.pairs < y.pairs;
            });
  return std::move(answers_);
}

// Whether assignment `y` contradicts `x` (fitted as `enu_from_slam`): it pairs
// a SLAM object with another surveyed object, or a surveyed object with
// another SLAM object that is more than `copy_m` (ENU metres) away from x's.
// Two SLAM objects that close are copies of one object the object map has
// not merged yet; either one fits the same layout, so choosing between them
// is no ambiguity of the layout.
bool Conflicts(const Pairs& x, const Pairs& y, const Sim3d& enu_from_slam,
               const std::vector<Eigen::Vector3d>& slam, double copy_m) {
  for (const auto& [s1, e1] : x) {
    for (const auto& [s2, e2] : y) {
      if (s1 == s2 && e1 != e2) return true;
      if (s1 != s2 && e1 == e2 &&
          Dist(enu_from_slam * slam[s1], enu_from_slam * slam[s2]) > copy_m)
        return true;
    }
  }
  return false;
}

std::string PairsText(const Pairs& pairs) {
  std::ostringstream out;
  for (size_t p = 0; p < pairs.size(); ++p)
    out << (p ? " " : "") << pairs[p].first << "->" << pairs[p].second;
  return out.str();
}

}  // namespace

ObjectMatch MatchObjects(const std::vector<Eigen::Vector3d>& slam_world,
                         const std::vector<Eigen::Vector3d>& survey_enu,
                         const ObjectMatchingOptions& options) {
  PTISIM_CHECK(options.Check());
  ObjectMatch result;
  const size_t need = static_cast<size_t>(options.min_pairs);
  if (slam_world.size() < need || survey_enu.size() < need) {
    result.reason = "need at least " + std::to_string(need) +
                    " objects on each side, got " + std::to_string(slam_world.size()) +
                    " SLAM and " + std::to_string(survey_enu.size()) + " surveyed";
    return result;
  }
  const std::vector<ObjectHypothesis> answers =
      Matcher(slam_world, survey_enu, options).Run();
  if (answers.empty() || answers[0].pairs.size() < need) {
    result.reason = "no Sim(3) explains " + std::to_string(need) + " pairs within " +
                    std::to_string(options.inlier_m) + " m";
    return result;
  }
  const ObjectHypothesis& best = answers[0];
  static_cast<ObjectHypothesis&>(result) = best;
  const size_t could = std::min(slam_world.size(), survey_enu.size());
  const auto enough_pairs = [&](const ObjectHypothesis& h) {
    return h.pairs.size() >= need &&
           static_cast<double>(h.pairs.size()) >=
               options.min_inlier_fraction * static_cast<double>(could);
  };
  if (!enough_pairs(best)) {
    result.reason = "the best answer explains only " + std::to_string(best.pairs.size()) +
                    " of " + std::to_string(could) + " objects";
    return result;
  }
  std::vector<Eigen::Vector3d> inliers;
  for (const auto& [s, e] : best.pairs) inliers.push_back(survey_enu[e]);
  if (SecondaryExtent(inliers) < options.inlier_m) {
    result.ambiguous = true;
    result.reason =
        "the matched objects are nearly collinear: rotation about their line "
        "is undetermined";
    return result;
  }
  // Answers are sorted: the first conflicting one is the closest.
  for (size_t a = 1; a < answers.size(); ++a) {
    const ObjectHypothesis& other = answers[a];
    if (best.score - other.score >= options.ambiguity_margin) break;
    if (other.pairs.size() < need ||
        !Conflicts(best.pairs, other.pairs, best.enu_from_slam, slam_world,
                   options.copy_m()))
      continue;
    if (!result.ambiguous) {
      std::ostringstream why;
      why << "ambiguous: assignment [" << PairsText(other.pairs) << "] (score "
          << other.score << ", rms " << other.rms_m << " m) fits about as well as ["
          << PairsText(best.pairs) << "] (score " << best.score << ", rms " << best.rms_m
          << " m)";
      result.ambiguous = true;
      result.reason = why.str();
    }
    if (enough_pairs(other)) result.rivals.push_back(other);
  }
  return result;
}

}  // namespace ptisim::slam
