#include "slam/pipeline/system_options_io.h"

namespace ptisim::slam {
namespace {

void ReadOrb(const YamlMap& m, OrbExtractor::Options* o) {
  o->num_features = m.Int("features", o->num_features, 100, 20000);
  o->num_levels = m.Int("levels", o->num_levels, 1, 12);
  o->scale_factor = m.Number("scale_factor", o->scale_factor, 1.05, 2.0);
  o->fast_threshold = m.Int("fast_threshold", o->fast_threshold, 1, 100);
  o->min_fast_threshold =
      m.Int("min_fast_threshold", o->min_fast_threshold, 1, o->fast_threshold);
  // The range above holds a given min_fast_threshold only; the default (7)
  // must not exceed a lower fast_threshold either (found by fuzzing).
  if (o->min_fast_threshold > o->fast_threshold) {
    m.Fail("fast_threshold", "must be at least min_fast_threshold (" +
                                 std::to_string(o->min_fast_threshold) + ")");
  }
  o->cell_px_at_640 = m.Int("cell_size_px", o->cell_px_at_640, 8, 200);
  m.Finish();
}

void ReadTracking(const YamlMap& m, Tracker::Options* o) {
  o->min_init_matches = m.Int("min_init_matches", o->min_init_matches, 8, 5000);
  o->min_init_points = m.Int("min_init_points", o->min_init_points, 8, 5000);
  o->two_view.min_parallax_deg =
      m.Number("init_min_parallax_deg", o->two_view.min_parallax_deg, 0.1, 30);
  o->projection_radius_px =
      m.Number("projection_radius_px", o->projection_radius_px, 1, 200);
  o->min_inliers = m.Int("min_inliers", o->min_inliers, 5, 1000);
  o->min_inliers_after_reloc =
      m.Int("min_inliers_after_reloc", o->min_inliers_after_reloc, o->min_inliers, 1000);
  if (o->min_inliers_after_reloc < o->min_inliers) {  // the default, below a given min
    m.Fail("min_inliers", "must be at most min_inliers_after_reloc (" +
                              std::to_string(o->min_inliers_after_reloc) + ")");
  }
  o->keyframe_max_frames = m.Int("keyframe_max_frames", o->keyframe_max_frames, 1, 1000);
  o->keyframe_min_frames = m.Int("keyframe_min_frames", o->keyframe_min_frames, 0, 1000);
  o->keyframe_ratio = m.Number("keyframe_ratio", o->keyframe_ratio, 0.1, 1.0);
  o->reset_below_keyframes =
      m.Int("reset_below_keyframes", o->reset_below_keyframes, 0, 100000);
  o->collapse_depth_ratio =
      m.Number("collapse_depth_ratio", o->collapse_depth_ratio, 0.0, 0.99);
  o->new_map_after_lost_s =
      m.Number("new_map_after_lost_s", o->new_map_after_lost_s, 0.0, 1e6);
  o->relocalise_in_other_maps =
      m.Bool("relocalise_in_other_maps", o->relocalise_in_other_maps);
  m.Finish();
}

void ReadMapping(const YamlMap& m, LocalMapper::Options* o) {
  o->triangulation_neighbours =
      m.Int("triangulation_neighbours", o->triangulation_neighbours, 1, 100);
  o->fusion_neighbours = m.Int("fusion_neighbours", o->fusion_neighbours, 1, 100);
  o->redundancy_ratio = m.Number("redundancy_ratio", o->redundancy_ratio, 0.5, 1.0);
  o->cull_min_age = m.Int("cull_min_age", o->cull_min_age, 0, 1000);
  o->scale_anchor_min_keyframes =
      m.Int("scale_anchor_min_keyframes", o->scale_anchor_min_keyframes, 0, 100000);
  o->ba.max_iterations = m.Int("ba_iterations", o->ba.max_iterations, 1, 100);
  m.Finish();
}

void ReadLoop(const YamlMap& m, SystemOptions* o) {
  o->loop_closing = m.Bool("enabled", o->loop_closing);
  o->loop.consistency = m.Int("consistency", o->loop.consistency, 1, 10);
  o->loop.min_loop_matches =
      m.Int("min_matches", o->loop.min_loop_matches, o->loop.min_sim3_inliers, 1000);
  o->loop.global_ba = m.Bool("global_ba", o->loop.global_ba);
  m.Finish();
}

void ReadSemantic(const YamlMap& m, SemanticOptions* o) {
  o->enabled = m.Bool("enabled", o->enabled);
  o->segment_class = m.String("segment_class", o->segment_class);
  if (o->segment_class.empty()) m.Fail("segment_class", "must name a class");
  o->window = m.Int("window", o->window, 2, 100);
  o->depth_window = ParseDepthWindow(m.Choice(
      "depth_window", DepthWindowName(o->depth_window), {"sliding", "long_term"}));
  o->long_term_keyframes = m.Int("long_term_keyframes", o->long_term_keyframes, 1, 1000);
  o->min_baseline_x_depth =
      m.Number("min_baseline_x_depth", o->min_baseline_x_depth, 0.0, 10.0);
  o->segment_margin_px = m.Int("segment_margin_px", o->segment_margin_px, -1, 100);
  o->min_prior_points = m.Int("min_prior_points", o->min_prior_points, 1, 10000);
  o->cluster_tolerance_x_depth =
      m.Number("cluster_tolerance_x_depth", o->cluster_tolerance_x_depth, 1e-6, 10.0);
  o->min_cluster_share = m.Number("min_cluster_share", o->min_cluster_share, 0.0, 1.0);
  o->roi.cell_px_at_640 = m.Int("cell_px", o->roi.cell_px_at_640, 2, 100);
  o->roi.min_cells = m.Int("min_roi_cells", o->roi.min_cells, 1, 10000);
  o->depth.gradient_threshold =
      m.Number("gradient_threshold", o->depth.gradient_threshold, 0.0, 1000.0);
  o->depth.zncc_threshold =
      m.Number("zncc_threshold", o->depth.zncc_threshold, -1.0, 1.0);
  o->depth.block_px = m.Int("block_px", o->depth.block_px, 3, 31);
  o->depth.initial_sigma_x_depth =
      m.Number("initial_sigma_x_depth", o->depth.initial_sigma_x_depth, 1e-6, 100.0);
  o->depth.final_sigma_x_depth =
      m.Number("final_sigma_x_depth", o->depth.final_sigma_x_depth, 1e-9, 100.0);
  o->positioning.neighbours =
      m.Int("filter_neighbours", o->positioning.neighbours, 1, 1000);
  o->positioning.stddev_multiplier =
      m.Number("filter_stddev", o->positioning.stddev_multiplier, 0.0, 10.0);
  o->objects.confirm_batches =
      m.Int("confirm_batches", o->objects.confirm_batches, 1, 100);
  o->objects.cull_unfound_batches =
      m.Int("cull_unfound_batches", o->objects.cull_unfound_batches, 0, 10000);
  o->objects.keep_apart_batches =
      m.Int("keep_apart_batches", o->objects.keep_apart_batches, 0, 1000);
  o->objects.depth_sigma_ratio =
      m.Number("object_depth_sigma_ratio", o->objects.depth_sigma_ratio, 1.0, 1000.0);
  o->gnss_prior.enabled = m.Bool("gnss_prior", o->gnss_prior.enabled);
  o->gnss_prior.min_fixes = m.Int("gnss_min_fixes", o->gnss_prior.min_fixes, 3, 100000);
  o->gnss_prior.max_rms_m =
      m.Number("gnss_max_rms_m", o->gnss_prior.max_rms_m, 1e-3, 1000.0);
  o->gnss_prior.margin_m =
      m.Number("gnss_margin_m", o->gnss_prior.margin_m, 1e-3, 1000.0);
  o->gnss_prior.max_offset_sigmas =
      m.Number("gnss_max_offset_sigmas", o->gnss_prior.max_offset_sigmas, 1e-3, 1000.0);
  o->gnss_prior.max_lever_arm_m =
      m.Number("gnss_max_lever_arm_m", o->gnss_prior.max_lever_arm_m, 0.0, 100.0);
  o->geo_source = ParseGeoSource(
      m.Choice("geo_source", GeoSourceName(o->geo_source), {"algorithm1", "object_map"}));
  // The refit takes the best `refit_best` of `refit_after` observations, all
  // kept in the `max_history` most recent ones.
  o->geo.refit_after =
      m.Int("geo_refit_after", o->geo.refit_after, 3, o->geo.max_history);
  o->geo.refit_best = m.Int("geo_refit_best", o->geo.refit_best, 3, o->geo.refit_after);
  // As for fast_threshold: the default refit_best (5) must not exceed a lower
  // refit_after either (found by fuzzing: geo_refit_after 2 passed, then
  // failed the positioner's Check()).
  if (o->geo.refit_best > o->geo.refit_after) {
    m.Fail("geo_refit_after",
           "must be at least geo_refit_best (" + std::to_string(o->geo.refit_best) + ")");
  }
  m.Finish();
}

}  // namespace

SystemOptions LoadSystemOptions(const std::string& path,
                                const std::vector<YamlOverride>& overrides) {
  const YamlMap root =
      path.empty() ? YamlMap::Parse("{}", "<built-in SLAM defaults>", overrides, "slam.")
                   : YamlMap::Load(path, overrides, "slam.");
  SystemOptions o;
  o.mode = ParsePipelineMode(root.Choice("mode", "lockstep", PipelineModeNames()));
  const uint64_t seed = static_cast<uint64_t>(root.Int("seed", 1, 0, 1 << 30));
  o.tracker.two_view.seed = seed;
  o.loop.seed = seed;
  ReadOrb(root.MapOrEmpty("orb"), &o.tracker.orb);
  ReadTracking(root.MapOrEmpty("tracking"), &o.tracker);
  ReadMapping(root.MapOrEmpty("mapping"), &o.mapper);
  ReadLoop(root.MapOrEmpty("loop"), &o);
  ReadSemantic(root.MapOrEmpty("semantic"), &o.semantic);
  o.queue_capacity = root.Int("queue_capacity", o.queue_capacity, 1, 1000);
  o.atlas = root.Bool("atlas", o.atlas);
  o.atlas_min_keyframes =
      root.Int("atlas_min_keyframes", o.atlas_min_keyframes, 1, 100000);
  root.Finish();
  return o;
}

}  // namespace ptisim::slam
