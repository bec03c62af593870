#include "slam/geo/survey_association.h"

#include <algorithm>
#include <map>
#include <string>

#include "slam/core/check.h"

namespace ptisim::slam {

SurveyAssociation::SurveyAssociation(const Survey& survey, const std::string& class_name,
                                     const ObjectMatchingOptions& options,
                                     const GnssPriorOptions& gnss_options)
    : options_(options), gnss_options_(gnss_options) {
  PTISIM_CHECK(options_.Check() && gnss_options_.Check());
  for (size_t i = 0; i < survey.objects.size(); ++i) {
    if (!class_name.empty() && survey.objects[i].class_name != class_name) continue;
    survey_enu_.push_back(survey.objects[i].enu_m);
    survey_index_.push_back(static_cast<int>(i));
  }
}

bool SurveyAssociation::Update(const std::vector<int>& ids,
                               const std::vector<Eigen::Vector3d>& slam_world,
                               const CurrentId& current_id, const GnssEvidence* gnss) {
  PTISIM_CHECK(ids.size() == slam_world.size());
  if (slam_world.size() < static_cast<size_t>(options_.min_pairs)) return false;
  ObjectMatch match = MatchObjects(slam_world, survey_enu_, options_);
  const bool use_gnss = gnss != nullptr && gnss_options_.enabled;
  if (use_gnss)
    ResolveWithGnss(&match, *gnss, survey_enu_, options_.inlier_m, gnss_options_);
  if (!match.ok() && match_.ok()) {
    if (!use_gnss || match_.chosen_by.empty()) return false;
    const std::string disagreement =
        HeldChoiceDisagreement(ids, slam_world, current_id, *gnss);
    if (disagreement.empty()) return false;
    // What the fixes chose, they no longer back: the map has moved away
    // from them since.
    ++withdrawals_;
    last_withdrawal_ = disagreement;
    match_ = ObjectMatch();
    match_.reason = "withdrawn, as the GNSS fixes no longer back it: " + disagreement;
    pairs_.clear();
    return true;
  }
  std::vector<std::pair<int, int>> pairs;
  for (const auto& [slam_index, survey_index] : match.pairs)
    pairs.push_back({ids[slam_index], survey_index_[survey_index]});
  // An old pair is kept when the surveyed object still pairs with the same
  // object (as now, after merges), or with a copy of it (within copy_m(),
  // which MatchObjects does not count as a different layout either).
  std::map<int, Eigen::Vector3d> enu_of_id;
  for (size_t k = 0; k < ids.size(); ++k)
    enu_of_id[ids[k]] = match.enu_from_slam * slam_world[k];
  const auto same_or_copy = [&](int a, int b) {
    if (a == b) return true;
    const auto pa = enu_of_id.find(a), pb = enu_of_id.find(b);
    return pa != enu_of_id.end() && pb != enu_of_id.end() &&
           (pa->second - pb->second).norm() <= options_.copy_m();
  };
  bool keeps_every_pair = true;
  for (const auto& [id, survey_index] : pairs_) {
    const int now = current_id(id);
    bool kept = false;
    for (const auto& [new_id, new_survey_index] : pairs)
      kept = kept || (new_survey_index == survey_index && same_or_copy(now, new_id));
    keeps_every_pair = keeps_every_pair && kept;
  }
  const bool changed = match.ok() && match_.ok() && !keeps_every_pair;
  match_ = std::move(match);
  pairs_ = std::move(pairs);
  return changed;
}

std::string SurveyAssociation::HeldChoiceDisagreement(
    const std::vector<int>& ids, const std::vector<Eigen::Vector3d>& slam_world,
    const CurrentId& current_id, const GnssEvidence& gnss) const {
  std::vector<Eigen::Vector3d> from, to;
  for (const auto& [id, survey_index] : pairs_) {
    const auto k = std::find(ids.begin(), ids.end(), current_id(id));
    const auto s = std::find(survey_index_.begin(), survey_index_.end(), survey_index);
    if (k == ids.end() || s == survey_index_.end()) continue;  // culled, or a copy
    from.push_back(slam_world[k - ids.begin()]);
    to.push_back(survey_enu_[s - survey_index_.begin()]);
  }
  // Too few of the pairs left to refit: the positions will decide.
  if (from.size() < static_cast<size_t>(options_.min_pairs)) return "";
  const TrackFit fit = FitTrack(FitSim3(from, to), gnss, gnss_options_);
  return fit.rms_m < 0.0 ? "" : Disagreement(fit, gnss_options_);
}

std::map<int, int> SurveyAssociation::SurveyOfObject(const CurrentId& current_id) const {
  std::map<int, int> survey_of_object;
  if (!match_.ok()) return survey_of_object;
  std::map<int, int> pairs_of_id;  // objects merged since may carry two pairs
  for (const auto& [id, survey_index] : pairs_) {
    const int now = current_id(id);
    if (now == 0) continue;  // culled
    survey_of_object[now] = survey_index;
    ++pairs_of_id[now];
  }
  // Two paired objects merged into one: which surveyed object it is is for
  // the next good association to say.
  for (const auto& [id, count] : pairs_of_id)
    if (count > 1) survey_of_object.erase(id);
  return survey_of_object;
}

}  // namespace ptisim::slam
