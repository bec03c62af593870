#include "tools/ptisim/semantic_results.h"

#include <algorithm>
#include <cstdio>
#include <map>

#include "slam/core/geodetic.h"
#include "slam/core/text_file.h"
#include "slam/eval/observation_factors.h"
#include "slam/eval/paper_reference.h"
#include "slam/eval/report.h"
#include "slam/eval/trajectory_error.h"
#include "tools/ptisim/common.h"

namespace ptisim::tools {
namespace {

// An estimate farther than this from every true insulator is a ghost, m.
constexpr double kGhostRadiusM = 0.3;

nlohmann::json Stats(const std::vector<double>& values, const std::string& unit) {
  if (values.empty()) return nlohmann::json{{"count", 0}};
  return slam::ToJson(slam::Summarize(values), unit);
}

std::string ObjectsCsv(const slam::SemanticSnapshot& s,
                       const std::optional<slam::Survey>& survey) {
  std::string text =
      "id,class,weight,observations,x,y,z,east_m,north_m,up_m,survey_instance\n";
  char line[256];
  for (const slam::ObjectSnapshot& o : s.objects) {
    const Eigen::Vector3d& p = o.object.centroid_world;
    std::snprintf(line, sizeof(line), "%d,%s,%.0f,%zu,%.6f,%.6f,%.6f", o.object.id,
                  s.object_class.c_str(), o.object.weight, o.object.observations.size(),
                  p.x(), p.y(), p.z());
    text += line;
    if (s.enu_from_slam) {
      const Eigen::Vector3d enu = *s.enu_from_slam * p;
      std::snprintf(line, sizeof(line), ",%.4f,%.4f,%.4f", enu.x(), enu.y(), enu.z());
      text += line;
    } else {
      text += ",,,";
    }
    const bool surveyed = survey && o.survey_index >= 0;
    text += "," +
            (surveyed ? std::to_string(survey->objects[o.survey_index].instance)
                      : std::string()) +
            "\n";
  }
  return text;
}

std::string BatchesCsv(const slam::SemanticSnapshot& s) {
  std::string text =
      "batch,reference_keyframe,t_s,keyframes,roi,roi_cells,touches_border,depth_points,"
      "weight,object_id,x,y,z,depth_ms,positioning_ms,total_ms,selected_px,searches,"
      "matches,kept_px,roi_u_px,roi_v_px\n";
  char line[416];
  for (const slam::BatchRecord& b : s.batches) {
    for (size_t i = 0; i < b.objects.size(); ++i) {
      const slam::BatchObjectRecord& r = b.objects[i];
      const Eigen::Vector3d p = b.world_from_reference * r.centroid_ref;
      std::snprintf(
          line, sizeof(line),
          "%llu,%llu,%.6f,%d,%zu,%d,%d,%d,%d,%d,%.6f,%.6f,%.6f,%.2f,%.2f,%.2f,%d,%d,%d,"
          "%d,%.1f,%.1f\n",
          static_cast<unsigned long long>(b.batch),
          static_cast<unsigned long long>(b.reference), slam::NsToSeconds(b.t_ns),
          b.keyframes, i, r.roi_cells, r.touches_border ? 1 : 0, r.depth_points, r.weight,
          r.object_id, p.x(), p.y(), p.z(), b.depth_ms, b.positioning_ms, b.total_ms,
          b.depth_stats.selected, b.depth_stats.searched, b.depth_stats.matches,
          b.depth_stats.kept, r.roi_centre_px.x(), r.roi_centre_px.y());
      text += line;
    }
  }
  return text;
}

std::string CloudsPly(const slam::SemanticSnapshot& s) {
  size_t count = 0;
  for (const slam::ObjectSnapshot& o : s.objects) count += o.cloud_world.size();
  std::string text = "ply\nformat ascii 1.0\nelement vertex " + std::to_string(count) +
                     "\nproperty float x\nproperty float y\nproperty float z\n"
                     "property int object\nend_header\n";
  char line[128];
  for (const slam::ObjectSnapshot& o : s.objects) {
    for (const Eigen::Vector3d& p : o.cloud_world) {
      std::snprintf(line, sizeof(line), "%.5f %.5f %.5f %d\n", p.x(), p.y(), p.z(),
                    o.object.id);
      text += line;
    }
  }
  return text;
}

// The frames' online ENU poses (Algorithm 1 lines 8 and 15).
std::vector<slam::StampedPose> GeoPoses(const slam::System& system) {
  std::vector<slam::StampedPose> enu;
  for (const slam::FrameRecord& f : system.frames()) {
    if (f.has_geo) enu.push_back({f.t_ns, f.enu_from_cam_online});
  }
  return enu;
}

// The ENU poses in TUM format, and as WGS84.
void WriteGeoTrajectory(const std::vector<slam::StampedPose>& enu,
                        const std::optional<slam::Survey>& survey,
                        const std::string& dir) {
  slam::WriteTumTrajectory(dir + "/geo_trajectory.txt", enu);
  if (!survey) return;
  const slam::EnuFrame frame(survey->origin);
  std::string text = "t_s,latitude_deg,longitude_deg,altitude_m\n";
  char line[128];
  for (const slam::StampedPose& p : enu) {
    const slam::Wgs84 w = frame.ToWgs84(p.world_from_cam.translation);
    std::snprintf(line, sizeof(line), "%.6f,%.9f,%.9f,%.4f\n", slam::NsToSeconds(p.t_ns),
                  w.latitude_deg, w.longitude_deg, w.altitude_m);
    text += line;
  }
  slam::WriteTextFile(dir + "/geo_wgs84.csv", text);
}

// The true camera centre at `t_ns` (within 1 ms: a TUM file rounds), if any.
std::optional<Eigen::Vector3d> TrueCentreAt(
    const std::map<slam::TimestampNs, Eigen::Vector3d>& truth_at,
    slam::TimestampNs t_ns) {
  constexpr slam::TimestampNs kToleranceNs = 1'000'000;
  auto it = truth_at.lower_bound(t_ns - kToleranceNs);
  if (it == truth_at.end() || it->first > t_ns + kToleranceNs) return std::nullopt;
  return it->second;
}

// The Table 6 columns, their names in report.json and the printed table.
struct FactorColumn {
  const char* key;
  const char* label;
  double slam::ObservationFactors::*field;
  double slam::paper::ObservationRow::*paper;
};
constexpr FactorColumn kFactorColumns[] = {
    {"depth_error_m", "depth err m", &slam::ObservationFactors::depth_error_m,
     &slam::paper::ObservationRow::depth_error_m},
    {"location_error_m", "APE m", &slam::ObservationFactors::location_error_m,
     &slam::paper::ObservationRow::location_error_m},
    {"slam_location_error_m", "SLAM loc m",
     &slam::ObservationFactors::slam_location_error_m,
     &slam::paper::ObservationRow::slam_location_error_m},
    {"slam_orientation_error_deg", "SLAM ori deg",
     &slam::ObservationFactors::slam_orientation_error_deg,
     &slam::paper::ObservationRow::slam_orientation_error_deg},
    {"distance_m", "distance m", &slam::ObservationFactors::distance_m,
     &slam::paper::ObservationRow::distance_m},
    {"centre_offset_px", "offset px", &slam::ObservationFactors::centre_offset_px,
     &slam::paper::ObservationRow::centre_offset_px},
    {"keyframe_movement_m", "KF move m", &slam::ObservationFactors::keyframe_movement_m,
     &slam::paper::ObservationRow::keyframe_movement_m},
};

// Table 6 from every scored batch observation: the rows, and the correlation
// of the depth error and of the APE with each other column.
// `t_s` and `object` say which batch and object each row is.
nlohmann::json FactorTable(const std::vector<slam::ObservationFactors>& rows,
                           const std::vector<double>& t_s,
                           const std::vector<int>& object) {
  nlohmann::json table;
  nlohmann::json list = nlohmann::json::array();
  for (size_t i = 0; i < rows.size(); ++i) {
    nlohmann::json row{{"t_s", t_s[i]}, {"object", object[i]}};
    for (const FactorColumn& c : kFactorColumns) row[c.key] = rows[i].*c.field;
    list.push_back(row);
  }
  table["rows"] = list;
  for (const char* error : {"depth_error_m", "location_error_m"}) {
    std::vector<double> e;
    for (const nlohmann::json& row : list) e.push_back(row[error].get<double>());
    nlohmann::json& r = table["correlation"][error];
    for (const FactorColumn& c : kFactorColumns) {
      if (std::string(c.key) == error) continue;
      std::vector<double> factor;
      for (const slam::ObservationFactors& f : rows) factor.push_back(f.*c.field);
      const std::optional<double> rho = slam::Correlation(e, factor);
      r[c.key] = rho ? nlohmann::json(*rho) : nlohmann::json();
    }
  }
  return table;
}

// Each mapped object against its nearest true insulator (Table 4):
// objects.per_object and the error summary. Returns object id -> the true
// instance it was scored as (0: a ghost).
std::map<int, int> ScoreMappedObjects(const slam::SemanticSnapshot& s,
                                      const SemanticTruth& truth,
                                      const slam::Sim3d& align, nlohmann::json* objects) {
  std::vector<std::pair<int, Eigen::Vector3d>> estimated;
  for (const slam::ObjectSnapshot& o : s.objects)
    estimated.push_back({o.object.id, align * o.object.centroid_world});
  const slam::ObjectEvaluation e =
      slam::EvaluateObjects(estimated, truth.insulators, kGhostRadiusM);
  int mapped_visible = 0;
  std::map<int, int> truth_of_object;
  nlohmann::json rows = nlohmann::json::array();
  std::map<int, const slam::MappedObject*> object_of_id;
  for (const slam::ObjectSnapshot& o : s.objects) object_of_id[o.object.id] = &o.object;
  for (const slam::ObjectErrorRow& r : e.rows) {
    truth_of_object[r.object_id] = r.truth_instance;
    const slam::MappedObject* object = object_of_id.at(r.object_id);
    rows.push_back({{"id", r.object_id},
                    {"truth_instance", r.truth_instance},
                    {"truth_name", r.truth_name},
                    {"error_m", r.error_m},
                    {"duplicate", r.duplicate},
                    {"visible_batches", object->visible},
                    {"found_batches", object->found}});
    if (r.truth_instance != 0 && !r.duplicate && truth.visible.count(r.truth_instance))
      ++mapped_visible;
  }
  (*objects)["per_object"] = rows;
  (*objects)["mapped_visible"] = mapped_visible;
  (*objects)["duplicates"] = e.duplicates;
  (*objects)["ghosts"] = e.ghosts;
  if (e.error.count > 0) {
    // The error's own count (true insulators scored, the closest estimate of
    // each) goes to "scored": it replaced `count`, the mapped objects, before.
    nlohmann::json error = slam::ToJson(e.error, "m");
    error["scored"] = error["count"];
    error.erase("count");
    objects->update(error);
  }
  return truth_of_object;
}

// Per batch: each fused batch observation against its object's truth; the
// unfiltered centroid beside the filtered one (Table 3), and what the error
// goes with (Table 6).
void ScoreBatchObservations(const slam::SemanticSnapshot& s, const SemanticTruth& truth,
                            const slam::Sim3d& align,
                            const std::map<int, int>& truth_of_object,
                            const Eigen::Vector2d& image_centre_px,
                            nlohmann::json* objects) {
  std::map<int, Eigen::Vector3d> truth_position;
  for (const slam::TruthObject& t : truth.insulators)
    truth_position[t.instance] = t.position;
  std::map<slam::TimestampNs, Eigen::Vector3d> truth_centre;
  for (const slam::StampedPose& p : truth.poses)
    truth_centre[p.t_ns] = p.world_from_cam.translation;
  std::vector<double> filtered, unfiltered;
  std::vector<slam::ObservationFactors> factors;
  std::vector<double> factor_t_s;
  std::vector<int> factor_object;
  int64_t points_before = 0, points_after = 0;
  for (const slam::BatchRecord& b : s.batches) {
    for (const slam::BatchObjectRecord& r : b.objects) {
      const auto t = truth_of_object.find(r.object_id);
      if (r.object_id == 0 || t == truth_of_object.end() || t->second == 0) continue;
      const Eigen::Vector3d& p_true = truth_position[t->second];
      const Eigen::Vector3d p_est = align * (b.world_from_reference * r.centroid_ref);
      filtered.push_back((p_est - p_true).norm());
      slam::ObservationGeometry g;
      g.object_est = p_est;
      g.camera_est = align * b.world_from_reference.translation;
      g.object_true = p_true;
      g.object_px = r.roi_centre_px;
      g.image_centre_px = image_centre_px;
      bool complete = !b.keyframe_t_ns.empty();
      for (const slam::TimestampNs k : b.keyframe_t_ns) {
        const std::optional<Eigen::Vector3d> c = TrueCentreAt(truth_centre, k);
        complete = complete && c.has_value();
        if (c) g.batch_cameras_true.push_back(*c);
      }
      if (complete) {
        g.camera_true = g.batch_cameras_true.front();
        factors.push_back(slam::MeasureObservation(g));
        factor_t_s.push_back(slam::NsToSeconds(b.t_ns - truth.poses.front().t_ns));
        factor_object.push_back(r.object_id);
      }
      unfiltered.push_back(
          (align * (b.world_from_reference * r.raw_centroid_ref) - p_true).norm());
      points_before += r.depth_points;
      points_after += r.weight;
    }
  }
  (*objects)["per_batch"] = Stats(filtered, "m");
  (*objects)["filter"] = {{"unfiltered", Stats(unfiltered, "m")},
                          {"filtered", Stats(filtered, "m")},
                          {"points_before", points_before},
                          {"points_after", points_after}};
  (*objects)["factors"] = FactorTable(factors, factor_t_s, factor_object);
}

// Automatic association: right when every associated object names its true
// instance.
void ScoreAssociation(const slam::SemanticSnapshot& s,
                      const std::optional<slam::Survey>& survey,
                      const std::map<int, int>& truth_of_object, nlohmann::json* geo) {
  bool correct = s.match.ok() && survey.has_value();
  int right = 0, pairs = 0;
  for (const slam::ObjectSnapshot& o : s.objects) {
    if (!survey || o.survey_index < 0) continue;
    ++pairs;
    const auto t = truth_of_object.find(o.object.id);
    const bool ok = (t == truth_of_object.end() ? 0 : t->second) ==
                    survey->objects[o.survey_index].instance;
    right += ok ? 1 : 0;
    correct = correct && ok;
  }
  correct = correct && pairs >= 3;
  (*geo)["association_correct"] = correct;
  (*geo)["association_right_pairs"] = right;
}

// Object errors (Tables 3, 4 and 6) and the association check.
void EvaluateObjectMap(const slam::SemanticSnapshot& s,
                       const std::optional<slam::Survey>& survey,
                       const SemanticTruth& truth, const Eigen::Vector2d& image_centre_px,
                       nlohmann::json* report) {
  nlohmann::json& objects = (*report)["objects"];
  objects["truth_visible"] = static_cast<int>(truth.visible.size());
  if (!truth.truth_from_slam) return;
  const slam::Sim3d& align = *truth.truth_from_slam;
  const std::map<int, int> truth_of_object =
      ScoreMappedObjects(s, truth, align, &objects);
  ScoreBatchObservations(s, truth, align, truth_of_object, image_centre_px, &objects);
  ScoreAssociation(s, survey, truth_of_object, &(*report)["geo"]);
}

// Objects, geo and semantic timings into `report`; evaluation with a truth.
void AddSemanticReport(const slam::System& system, const slam::SemanticSnapshot& s,
                       const std::vector<slam::StampedPose>& enu,
                       const std::optional<slam::Survey>& survey,
                       const SemanticTruth* truth, nlohmann::json* report) {
  std::vector<double> batch_ms, depth_ms, positioning_ms, batch_points;
  for (const slam::BatchRecord& b : s.batches) {
    batch_ms.push_back(b.total_ms);
    depth_ms.push_back(b.depth_ms);
    positioning_ms.push_back(b.positioning_ms);
    int points = 0;
    for (const slam::BatchObjectRecord& r : b.objects) points += r.weight;
    batch_points.push_back(points);
  }
  nlohmann::json& timing = (*report)["timing"];
  timing["semantic_batch_ms"] = Stats(batch_ms, "ms");
  timing["depth_ms"] = Stats(depth_ms, "ms");
  timing["positioning_ms"] = Stats(positioning_ms, "ms");
  timing["segmentation_ms"] = Stats(s.segmentation_ms, "ms");
  // ToJson names the fields by unit; report.json promises plain "median".
  for (const char* key :
       {"semantic_batch_ms", "depth_ms", "positioning_ms", "segmentation_ms"}) {
    if (timing[key].contains("median_ms"))
      timing[key]["median"] = timing[key]["median_ms"];
  }
  // The time a batch has before the next one arrives (Section 4.5.1's
  // budget): the median gap between the batches' reference keyframes.
  std::vector<double> batch_gaps_s;
  for (size_t i = 1; i < s.batches.size(); ++i)
    batch_gaps_s.push_back(slam::NsToSeconds(s.batches[i].t_ns - s.batches[i - 1].t_ns));
  nlohmann::json& objects = (*report)["objects"];
  if (!batch_gaps_s.empty())
    objects["batch_period_s"] = slam::Summarize(batch_gaps_s).median;
  objects["count"] = static_cast<int>(s.objects.size());
  objects["pending_candidates"] = s.pending_candidates;
  objects["culled"] = s.culled;
  objects["batches"] = static_cast<int>(s.batches.size());
  objects["keyframes_skipped"] = s.keyframes_skipped;
  objects["points_per_batch"] = Stats(batch_points, "points");
  nlohmann::json& geo = (*report)["geo"];
  geo["association_pairs"] = static_cast<int>(s.match.pairs.size());
  geo["association_ambiguous"] = s.match.ambiguous;
  geo["association_changes"] = s.association_changes;
  if (!s.match.reason.empty()) geo["association_reason"] = s.match.reason;
  geo["association_rivals"] = static_cast<int>(s.match.rivals.size());
  if (!s.match.chosen_by.empty()) geo["association_chosen_by"] = s.match.chosen_by;
  if (s.association_withdrawals > 0) {
    geo["association_withdrawals"] = s.association_withdrawals;
    geo["association_last_withdrawal"] = s.last_withdrawal;
  }
  geo["refined"] = s.geo_refined;
  geo["frames"] = static_cast<int>(enu.size());
  geo["semantic_keyframes_dropped"] = system.Stats().semantic_dropped;
  if (truth == nullptr) return;

  const slam::Camera& camera = system.camera();
  EvaluateObjectMap(s, survey, *truth, {camera.cx, camera.cy}, report);
  // Geo-positioning error (Table 9): the online ENU positions against the
  // truth at the same instants, no alignment.
  std::map<slam::TimestampNs, Eigen::Vector3d> truth_at;
  for (const slam::StampedPose& p : truth->poses)
    truth_at[p.t_ns] = p.world_from_cam.translation;
  std::vector<double> errors;
  for (const slam::StampedPose& p : enu) {
    const auto it = truth_at.find(p.t_ns);
    if (it != truth_at.end())
      errors.push_back((p.world_from_cam.translation - it->second).norm());
  }
  if (!errors.empty()) geo.update(slam::ToJson(slam::Summarize(errors), "m"));
  if (!enu.empty()) geo["first_t_s"] = slam::NsToSeconds(enu.front().t_ns);
  // After the flight: the final SLAM-to-ENU transform applied to the final
  // (loop-closed) trajectory, every tracked frame. The online figure above
  // pays for every early, few-object fit; this one shows the final map's.
  if (s.enu_from_slam) {
    std::vector<double> final_errors;
    for (const slam::StampedPose& p : system.FrameTrajectory()) {
      const auto it = truth_at.find(p.t_ns);
      if (it == truth_at.end()) continue;
      const Eigen::Vector3d centre = p.world_from_cam.translation;
      final_errors.push_back((*s.enu_from_slam * centre - it->second).norm());
    }
    if (!final_errors.empty())
      geo["final"] = slam::ToJson(slam::Summarize(final_errors), "m");
  }
}

// Table 6 beside the paper's: five of our observations, those at 0, 25, 50,
// 75 and 100 % of the depth-error ranking (the paper numbers its five by
// depth error), then how each error correlates with each factor.
std::string FormatFactorTable(const nlohmann::json& factors) {
  std::vector<nlohmann::json> rows = factors["rows"].get<std::vector<nlohmann::json>>();
  std::sort(rows.begin(), rows.end(),
            [](const nlohmann::json& a, const nlohmann::json& b) {
              return a["depth_error_m"].get<double>() < b["depth_error_m"].get<double>();
            });
  std::string text = "Table 6 (single-batch observations, " +
                     std::to_string(rows.size()) +
                     " scored; ours at depth-error ranks 0/25/50/75/100 %)\n";
  text += "       ";
  for (const FactorColumn& c : kFactorColumns) {
    char cell[32];
    std::snprintf(cell, sizeof(cell), " %12s", c.label);
    text += cell;
  }
  text += "\n";
  for (int q = 0; q <= 4; ++q) {
    const nlohmann::json& row = rows[(rows.size() - 1) * q / 4];
    text += "  ours ";
    for (const FactorColumn& c : kFactorColumns)
      text += Fmt(" %12.4f", row[c.key].get<double>());
    text += "\n";
  }
  for (const slam::paper::ObservationRow& p : slam::paper::kTable6) {
    text += "  paper";
    for (const FactorColumn& c : kFactorColumns) text += Fmt(" %12.4f", p.*c.paper);
    text += "\n";
  }
  for (const char* error : {"depth_error_m", "location_error_m"}) {
    text += std::string("  correlation of the ") +
            (std::string(error) == "depth_error_m" ? "depth error" : "APE") + " with:";
    const nlohmann::json& r = factors["correlation"][error];
    for (const FactorColumn& c : kFactorColumns) {
      if (!r.contains(c.key)) continue;
      text +=
          std::string(" ") + c.label + " " +
          (r[c.key].is_null() ? std::string("-") : Fmt("%+.2f", r[c.key].get<double>())) +
          ";";
    }
    text.back() = '\n';
  }
  return text;
}

}  // namespace

InsulatorVisibility::InsulatorVisibility(const std::vector<slam::TruthObject>& insulators,
                                         const slam::GridRoiOptions& roi)
    : slot_(1 << 16, -1), roi_(roi) {
  for (const slam::TruthObject& t : insulators) {
    if (t.instance <= 0 || t.instance >= (1 << 16)) continue;
    slot_[t.instance] = static_cast<int>(ids_.size());
    ids_.push_back(t.instance);
  }
  frames_.assign(ids_.size(), 0);
}

void InsulatorVisibility::Add(const cv::Mat& instance) {
  const int cell = roi_.CellPx(instance.cols);
  const size_t columns = static_cast<size_t>((instance.cols + cell - 1) / cell);
  const size_t grid = columns * static_cast<size_t>((instance.rows + cell - 1) / cell);
  // Per insulator: its box, which grid cells its pixels fall in, how many.
  std::vector<cv::Rect> box(ids_.size());
  std::vector<uint8_t> in_cell(ids_.size() * grid, 0);
  std::vector<int> cells(ids_.size(), 0);
  for (int y = 0; y < instance.rows; ++y) {
    const uint16_t* row = instance.ptr<uint16_t>(y);
    for (int x = 0; x < instance.cols; ++x) {
      const int slot = slot_[row[x]];
      if (slot < 0) continue;
      box[slot] |= cv::Rect(x, y, 1, 1);
      uint8_t& mark = in_cell[static_cast<size_t>(slot) * grid +
                              static_cast<size_t>(y / cell) * columns +
                              static_cast<size_t>(x / cell)];
      cells[slot] += mark == 0;
      mark = 1;
    }
  }
  for (size_t i = 0; i < ids_.size(); ++i) {
    const cv::Rect& b = box[i];
    const bool inside =
        b.x > 0 && b.y > 0 && b.br().x < instance.cols && b.br().y < instance.rows;
    if (cells[i] >= roi_.min_cells && inside) ++frames_[i];
  }
}

std::set<int> InsulatorVisibility::Visible(int min_frames) const {
  std::set<int> visible;
  for (size_t i = 0; i < ids_.size(); ++i)
    if (frames_[i] >= min_frames) visible.insert(ids_[i]);
  return visible;
}

nlohmann::json SemanticReport(const slam::System& system,
                              const std::optional<slam::Survey>& survey,
                              const SemanticTruth* truth) {
  nlohmann::json report;
  if (!system.semantic_enabled()) return report;
  AddSemanticReport(system, system.Semantic(), GeoPoses(system), survey, truth, &report);
  return report;
}

void WriteSemanticResults(const slam::System& system, const std::string& dir,
                          const std::optional<slam::Survey>& survey,
                          const SemanticTruth* truth, nlohmann::json* report) {
  if (!system.semantic_enabled()) return;
  const slam::SemanticSnapshot s = system.Semantic();
  slam::WriteTextFile(dir + "/objects.csv", ObjectsCsv(s, survey));
  slam::WriteTextFile(dir + "/batches.csv", BatchesCsv(s));
  slam::WriteTextFile(dir + "/objects.ply", CloudsPly(s));
  const std::vector<slam::StampedPose> enu = GeoPoses(system);
  WriteGeoTrajectory(enu, survey, dir);
  AddSemanticReport(system, s, enu, survey, truth, report);
}

namespace {

// The object lines: counts, Tables 4 and 3, and Table 6's factors.
std::string FormatObjectTables(const nlohmann::json& report) {
  const nlohmann::json& o = report["objects"];
  std::string text;
  text += "objects: " + std::to_string(o.value("count", 0)) + " mapped";
  if (o.contains("truth_visible")) {
    text += ", " + std::to_string(o.value("mapped_visible", 0)) + " of " +
            std::to_string(o.value("truth_visible", 0)) + " visible insulators, " +
            std::to_string(o.value("duplicates", 0)) + " duplicates, " +
            std::to_string(o.value("ghosts", 0)) + " ghosts";
  }
  text += "; " + std::to_string(o.value("batches", 0)) + " batches\n";
  const auto row = [](const char* label, const nlohmann::json& j,
                      const std::string& unit) {
    if (!j.contains("rmse_" + unit)) return std::string();
    return std::string(label) + Fmt(" %8.4f", j["rmse_" + unit].get<double>()) +
           Fmt(" %8.4f", j["mean_" + unit].get<double>()) +
           Fmt(" %8.4f", j["median_" + unit].get<double>()) +
           Fmt(" %8.4f", j["max_" + unit].get<double>()) +
           Fmt(" %8.4f", j["min_" + unit].get<double>()) +
           Fmt(" %8.4f", j["sd_" + unit].get<double>()) + "\n";
  };
  if (o.contains("rmse_m")) {
    text +=
        "Table 4 (fused object error, m)     RMSE     mean   median      max      min    "
        "   SD\n";
    text += row("  ours, fused objects          ", o, "m");
    text += row("  ours, single batches         ", o["per_batch"], "m");
    text += "  paper (21 KFs, 12 batches)   " +
            Fmt(" %8.4f", slam::paper::kTable4.rmse_m) +
            Fmt(" %8.4f", slam::paper::kTable4.mean_m) +
            Fmt(" %8.4f", slam::paper::kTable4.median_m) + "        -        -" +
            Fmt(" %8.4f", slam::paper::kTable4.sd_m) + "\n";
  }
  if (o.contains("filter") && o["filter"]["filtered"].contains("mean_m")) {
    const nlohmann::json& f = o["filter"];
    text += "Table 3 (statistical filter): centroid error " +
            Fmt("%.4f", f["unfiltered"]["mean_m"].get<double>()) + " -> " +
            Fmt("%.4f", f["filtered"]["mean_m"].get<double>()) +
            " m (mean per batch), points " +
            std::to_string(f["points_before"].get<int64_t>()) + " -> " +
            std::to_string(f["points_after"].get<int64_t>()) + "; paper " +
            Fmt("%.2f", slam::paper::kTable3.unfiltered_error_m) + " -> " +
            Fmt("%.2f", slam::paper::kTable3.filtered_error_m) + " m, " +
            std::to_string(slam::paper::kTable3.unfiltered_points) + " -> " +
            std::to_string(slam::paper::kTable3.filtered_points) + "\n";
  }
  if (o.contains("factors") && !o["factors"]["rows"].empty())
    text += FormatFactorTable(o["factors"]);
  return text;
}

// The association lines and Table 9.
std::string FormatGeoTables(const nlohmann::json& report) {
  std::string text;
  const nlohmann::json& g = report.value("geo", nlohmann::json::object());
  if (g.contains("association_correct")) {
    text += std::string("geo: automatic association ") +
            (g["association_correct"].get<bool>() ? "right" : "WRONG or incomplete") +
            " (" + std::to_string(g.value("association_pairs", 0)) + " pairs)" +
            (g.value("refined", false) ? ", refined by the 12-observation rule" : "") +
            "\n";
    if (g.contains("association_chosen_by"))
      text += "  chosen among " + std::to_string(g.value("association_rivals", 0) + 1) +
              " that fit the survey by " + g["association_chosen_by"].get<std::string>() +
              "\n";
  }
  if (g.contains("association_withdrawals"))
    text += "geo: " + std::to_string(g["association_withdrawals"].get<int>()) +
            " association(s) the GNSS fixes chose withdrawn when they no longer backed "
            "them; the last time: " +
            g["association_last_withdrawal"].get<std::string>() + "\n";
  if (g.contains("rmse_m")) {
    text +=
        "Table 9 (geo-positioning error, m)   RMSE     mean      max      min       SD\n";
    if (g.contains("first_t_s"))
      text += "  (online from t = " + Fmt("%.1f", g["first_t_s"].get<double>()) + " s, " +
              std::to_string(g.value("frames", 0)) + " frames)\n";
    const auto row = [](const char* label, double rmse, double mean, double max,
                        double min, double sd) {
      return std::string(label) + Fmt(" %8.4f", rmse) + Fmt(" %8.4f", mean) +
             Fmt(" %8.4f", max) + Fmt(" %8.4f", min) + Fmt(" %8.4f", sd) + "\n";
    };
    const auto json_row = [&row](const char* label, const nlohmann::json& e) {
      return row(label, e["rmse_m"].get<double>(), e["mean_m"].get<double>(),
                 e["max_m"].get<double>(), e["min_m"].get<double>(),
                 e["sd_m"].get<double>());
    };
    text += json_row("  ours, online                ", g);
    if (g.contains("final") && g["final"].contains("rmse_m"))
      text += json_row("  ours, final transform       ", g["final"]);
    const auto& paper = slam::paper::kTable9;
    text += row("  paper (object-based)        ", paper.rmse_m, paper.mean_m, paper.max_m,
                paper.min_m, paper.sd_m);
  }
  return text;
}

// Table 8's semantic timings beside the paper's.
std::string FormatSemanticTimings(const nlohmann::json& report) {
  std::string text;
  const nlohmann::json& t = report["timing"];
  if (t.contains("semantic_batch_ms") && t["semantic_batch_ms"].contains("median")) {
    text += "Table 8 (ms, median): track " +
            Fmt("%.1f", t["track_ms"].value("median", 0.0)) + ", segmentation " +
            Fmt("%.1f", t["segmentation_ms"].value("median", 0.0)) + ", semantic batch " +
            Fmt("%.1f", t["semantic_batch_ms"]["median"].get<double>()) + " (depth " +
            Fmt("%.1f", t["depth_ms"].value("median", 0.0)) + ", positioning " +
            Fmt("%.1f", t["positioning_ms"].value("median", 0.0)) + "); paper track " +
            Fmt("%.0f", slam::paper::kTable8.track_ms) + ", segmentation " +
            Fmt("%.0f", slam::paper::kTable8.segmentation_ms) +
            ", semantic positioning " +
            Fmt("%.0f", slam::paper::kTable8.semantic_positioning_ms) + "\n";
  }
  return text;
}

}  // namespace

std::string FormatSemanticTables(const nlohmann::json& report) {
  if (!report.contains("objects")) return "";
  return FormatObjectTables(report) + FormatGeoTables(report) +
         FormatSemanticTimings(report);
}

}  // namespace ptisim::tools
