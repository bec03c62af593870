#include "slam/eval/trajectory_alignment.h"

#include <cmath>

#include <Eigen/Geometry>
#include <Eigen/SVD>

#include "slam/core/check.h"
#include "slam/core/error.h"

namespace ptisim::slam {
namespace {

// Below this ratio of the second to the first singular value of the centred
// estimate points, they are treated as collinear: a rotation about their
// common line would then fit equally well.
constexpr double kMinSpreadRatio = 1e-9;

bool SpansAPlane(const Eigen::Matrix3Xd& points) {
  const Eigen::Matrix3Xd centred = points.colwise() - points.rowwise().mean();
  const Eigen::Vector3d sv = Eigen::JacobiSVD<Eigen::Matrix3Xd>(centred).singularValues();
  return sv(0) > 0.0 && sv(1) > kMinSpreadRatio * sv(0);
}

Eigen::Matrix3Xd ToMatrix(const std::vector<Eigen::Vector3d>& points) {
  Eigen::Matrix3Xd m(3, points.size());
  for (size_t i = 0; i < points.size(); ++i)
    m.col(static_cast<Eigen::Index>(i)) = points[i];
  return m;
}

}  // namespace

const char* AlignmentName(Alignment alignment) {
  switch (alignment) {
    case Alignment::kNone:
      return "none";
    case Alignment::kSe3:
      return "se3";
    case Alignment::kSim3:
      return "sim3";
  }
  return "?";
}

namespace {
constexpr Alignment kAlignments[] = {Alignment::kNone, Alignment::kSe3, Alignment::kSim3};
}  // namespace

std::vector<std::string> AlignmentNames() {
  std::vector<std::string> names;
  for (Alignment a : kAlignments) names.push_back(AlignmentName(a));
  return names;
}

Alignment ParseAlignment(const std::string& text, const std::string& field) {
  for (Alignment a : kAlignments) {
    if (text == AlignmentName(a)) return a;
  }
  throw InputError(field + ": unknown alignment '" + text + "'; expected one of " +
                   JoinChoices(AlignmentNames()));
}

std::optional<Sim3d> AlignPositions(const std::vector<Eigen::Vector3d>& estimate,
                                    const std::vector<Eigen::Vector3d>& truth,
                                    Alignment alignment) {
  PTISIM_CHECK(estimate.size() == truth.size())
      << estimate.size() << " estimate vs " << truth.size() << " truth points";
  if (alignment == Alignment::kNone) return Sim3d();
  if (estimate.size() < static_cast<size_t>(kMinAlignmentPoints)) return std::nullopt;
  const Eigen::Matrix3Xd src = ToMatrix(estimate);
  if (!SpansAPlane(src)) return std::nullopt;
  // Umeyama 1991, "Least-squares estimation of transformation parameters
  // between two point patterns": closed form via the SVD of the
  // cross-covariance; Eigen's implementation handles the reflection case.
  const Eigen::Matrix4d m =
      Eigen::umeyama(src, ToMatrix(truth), alignment == Alignment::kSim3);
  const Eigen::Matrix3d s_r = m.topLeftCorner<3, 3>();
  const double scale = std::cbrt(s_r.determinant());
  if (!(scale > 0.0)) return std::nullopt;
  return Sim3d(scale, Eigen::Quaterniond(s_r / scale), m.topRightCorner<3, 1>());
}

}  // namespace ptisim::slam
