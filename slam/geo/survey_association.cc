#include "slam/geo/survey_association.h"

#include <algorithm>

#include "slam/core/check.h"

namespace ptisim::slam {

SurveyAssociation::SurveyAssociation(const Survey& survey,
                                     const ObjectMatchingOptions& options)
    : options_(options) {
  PTISIM_CHECK(options_.Check());
  for (const SurveyedObject& o : survey.objects) survey_enu_.push_back(o.enu_m);
}

bool SurveyAssociation::Update(const std::vector<int>& ids,
                               const std::vector<Eigen::Vector3d>& slam_world,
                               const CurrentId& current_id) {
  PTISIM_CHECK(ids.size() == slam_world.size());
  if (slam_world.size() < static_cast<size_t>(options_.min_pairs)) return false;
  ObjectMatch match = MatchObjects(slam_world, survey_enu_, options_);
  if (!match.ok() && match_.ok()) return false;
  std::vector<std::pair<int, int>> pairs;
  for (const auto& [slam_index, survey_index] : match.pairs)
    pairs.push_back({ids[slam_index], survey_index});
  bool keeps_every_pair = true;
  for (const auto& [id, survey_index] : pairs_) {
    const std::pair<int, int> now{current_id(id), survey_index};
    keeps_every_pair =
        keeps_every_pair && std::find(pairs.begin(), pairs.end(), now) != pairs.end();
  }
  const bool changed = match.ok() && match_.ok() && !keeps_every_pair;
  match_ = std::move(match);
  pairs_ = std::move(pairs);
  return changed;
}

std::map<int, int> SurveyAssociation::SurveyOfObject(const CurrentId& current_id) const {
  std::map<int, int> survey_of_object;
  if (!match_.ok()) return survey_of_object;
  for (const auto& [id, survey_index] : pairs_) {
    if (const int now = current_id(id); now != 0) survey_of_object[now] = survey_index;
  }
  return survey_of_object;
}

}  // namespace ptisim::slam
