#include "slam/pipeline/system_options_io.h"

namespace ptisim::slam {
namespace {

void ReadOrb(const YamlMap& m, OrbExtractor::Options* o) {
  o->num_features =
      m.Int("features", o->num_features, 100, 20000, "per image, over all levels");
  o->num_levels = m.Int("levels", o->num_levels, 1, 12, "pyramid levels");
  o->scale_factor =
      m.Number("scale_factor", o->scale_factor, 1.05, 2.0, "between pyramid levels");
  o->fast_threshold =
      m.Int("fast_threshold", o->fast_threshold, 1, 100,
            "FAST threshold; cells with no corner retry at min_fast_threshold");
  o->min_fast_threshold = m.Int("min_fast_threshold", o->min_fast_threshold, 1,
                                o->fast_threshold, "at most fast_threshold");
  // The range above holds a given min_fast_threshold only; the default (7)
  // must not exceed a lower fast_threshold either (found by fuzzing).
  if (o->min_fast_threshold > o->fast_threshold) {
    m.Fail("fast_threshold", "must be at least min_fast_threshold (" +
                                 std::to_string(o->min_fast_threshold) + ")");
  }
  o->cell_px_at_640 = m.Int(
      "cell_size_px", o->cell_px_at_640, 8, 200,
      "grid cell of the uniform distribution at 640 px width, grown with wider images");
  m.Finish();
}

void ReadTracking(const YamlMap& m, Tracker::Options* o) {
  o->min_init_matches = m.Int("min_init_matches", o->min_init_matches, 8, 5000,
                              "matches to attempt monocular initialisation");
  o->min_init_points = m.Int("min_init_points", o->min_init_points, 8, 5000,
                             "points the initial map must keep");
  o->two_view.min_parallax_deg =
      m.Number("init_min_parallax_deg", o->two_view.min_parallax_deg, 0.1, 30,
               "ORB-SLAM uses 1; 2 avoids a weak first map (tracker.h)");
  o->projection_radius_px =
      m.Number("projection_radius_px", o->projection_radius_px, 1, 200,
               "constant-velocity search radius at level 0, at 640 px and 78 deg (grown "
               "with the focal length)");
  o->min_inliers =
      m.Int("min_inliers", o->min_inliers, 5, 1000, "local-map inliers to stay tracking");
  o->min_inliers_after_reloc =
      m.Int("min_inliers_after_reloc", o->min_inliers_after_reloc, o->min_inliers, 1000,
            "for a relocalisation to be accepted; at least min_inliers");
  if (o->min_inliers_after_reloc < o->min_inliers) {  // the default, below a given min
    m.Fail("min_inliers", "must be at most min_inliers_after_reloc (" +
                              std::to_string(o->min_inliers_after_reloc) + ")");
  }
  o->keyframe_max_frames = m.Int("keyframe_max_frames", o->keyframe_max_frames, 1, 1000,
                                 "a keyframe at least every this many frames");
  o->keyframe_min_frames = m.Int("keyframe_min_frames", o->keyframe_min_frames, 0, 1000,
                                 "frames at least between keyframes");
  o->keyframe_ratio = m.Number("keyframe_ratio", o->keyframe_ratio, 0.1, 1.0,
                               "new keyframe when tracked < ratio x the reference's");
  o->reset_below_keyframes =
      m.Int("reset_below_keyframes", o->reset_below_keyframes, 0, 100000,
            "lost with a map this small: start over (tracker.h)");
  o->collapse_depth_ratio =
      m.Number("collapse_depth_ratio", o->collapse_depth_ratio, 0.0, 0.99,
               "or its median depth fell below this x the first: start over (0: off)");
  o->new_map_after_lost_s =
      m.Number("new_map_after_lost_s", o->new_map_after_lost_s, 0.0, 1e6,
               "lost this long with a larger map: start a new one (0: relocalise only)");
  o->relocalise_in_other_maps =
      m.Bool("relocalise_in_other_maps", o->relocalise_in_other_maps,
             "until a new map is initialised, relocalise in the kept ones too");
  m.Finish();
}

void ReadMapping(const YamlMap& m, LocalMapper::Options* o) {
  o->triangulation_neighbours =
      m.Int("triangulation_neighbours", o->triangulation_neighbours, 1, 100,
            "covisible keyframes a new keyframe triangulates with");
  o->fusion_neighbours = m.Int("fusion_neighbours", o->fusion_neighbours, 1, 100,
                               "keyframes whose points a new keyframe fuses with");
  o->redundancy_ratio = m.Number("redundancy_ratio", o->redundancy_ratio, 0.5, 1.0,
                                 "keyframe culling: the 90 % rule");
  o->cull_min_age = m.Int("cull_min_age", o->cull_min_age, 0, 1000,
                          "keyframes younger than this many are never culled");
  o->scale_anchor_min_keyframes =
      m.Int("scale_anchor_min_keyframes", o->scale_anchor_min_keyframes, 0, 100000,
            "a whole-map local BA this big holds the scale (ours; 0: off)");
  o->ba.max_iterations = m.Int("ba_iterations", o->ba.max_iterations, 1, 100,
                               "local bundle adjustment iterations");
  m.Finish();
}

void ReadLoop(const YamlMap& m, SystemOptions* o) {
  o->loop_closing = m.Bool("enabled", o->loop_closing, "loop closing thread");
  o->loop.consistency = m.Int("consistency", o->loop.consistency, 1, 10,
                              "consecutive consistent detections");
  o->loop.min_loop_matches =
      m.Int("min_matches", o->loop.min_loop_matches, o->loop.min_sim3_inliers, 1000,
            "matches after projecting the loop neighbourhood");
  o->loop.global_ba =
      m.Bool("global_ba", o->loop.global_ba, "full bundle adjustment after a closure");
  m.Finish();
}

// The semantic block's geo-positioning fields: the GNSS-aided association,
// the source of the transform and Algorithm 1's refit.
void ReadGeoPositioning(const YamlMap& m, SemanticOptions* o) {
  o->gnss_prior.enabled = m.Bool(
      "gnss_prior", o->gnss_prior.enabled,
      "let GNSS fixes (gnss.csv, ptisim run --gnss) choose between association "
      "hypotheses the survey leaves open (a symmetric tower); never used as a position");
  o->gnss_prior.min_fixes = m.Int("gnss_min_fixes", o->gnss_prior.min_fixes, 3, 100000,
                                  "camera positions with a fix before GNSS may choose");
  o->gnss_prior.max_rms_m =
      m.Number("gnss_max_rms_m", o->gnss_prior.max_rms_m, 1e-3, 1000.0,
               "the chosen track's RMS from the fixes, offset removed");
  o->gnss_prior.margin_m = m.Number("gnss_margin_m", o->gnss_prior.margin_m, 1e-3, 1000.0,
                                    "... and every other track's, this much larger");
  o->gnss_prior.max_offset_sigmas = m.Number(
      "gnss_max_offset_sigmas", o->gnss_prior.max_offset_sigmas, 1e-3, 1000.0,
      "... and the track's mean offset from the fixes within this many of their reported "
      "1-sigma accuracies; a choice is withdrawn when its track leaves them");
  o->gnss_prior.max_lever_arm_m =
      m.Number("gnss_max_lever_arm_m", o->gnss_prior.max_lever_arm_m, 0.0, 100.0,
               "... beyond this antenna-to-camera distance GNSS does not choose");
  o->geo_source = ParseGeoSource(
      m.Choice("geo_source", GeoSourceName(o->geo_source), {"algorithm1", "object_map"},
               "object_map (Umeyama on all associated mapped objects, each batch) or "
               "algorithm1 (the paper's per-batch fit + refit)"));
  // The refit takes the best `refit_best` of `refit_after` observations, all
  // kept in the `max_history` most recent ones.
  o->geo.refit_after = m.Int("geo_refit_after", o->geo.refit_after, 3, o->geo.max_history,
                             "Algorithm 1: continuous observations before the refit");
  o->geo.refit_best = m.Int("geo_refit_best", o->geo.refit_best, 3, o->geo.refit_after,
                            "... using this many lowest-deviation observations");
  // As for fast_threshold: the default refit_best (5) must not exceed a lower
  // refit_after either (found by fuzzing: geo_refit_after 2 passed, then
  // failed the positioner's Check()).
  if (o->geo.refit_best > o->geo.refit_after) {
    m.Fail("geo_refit_after",
           "must be at least geo_refit_best (" + std::to_string(o->geo.refit_best) + ")");
  }
}

void ReadSemantic(const YamlMap& m, SemanticOptions* o) {
  o->enabled =
      m.Bool("enabled", o->enabled, "needs a segmenter (ptisim run: the simulated one)");
  o->segment_class =
      m.String("segment_class", o->segment_class,
               "what the segmenter's masks show; the surveyed class matched");
  if (o->segment_class.empty()) m.Fail("segment_class", "must name a class");
  o->window =
      m.Int("window", o->window, 2, 100, "N, keyframes per batch (Section 4.5.1)");
  o->depth_window = ParseDepthWindow(
      m.Choice("depth_window", DepthWindowName(o->depth_window), {"sliding", "long_term"},
               "sliding (the paper) or long_term (ablation: one reference tracked over "
               "long_term_keyframes later keyframes)"));
  o->long_term_keyframes = m.Int("long_term_keyframes", o->long_term_keyframes, 1, 1000,
                                 "the long_term depth window's length");
  o->min_baseline_x_depth =
      m.Number("min_baseline_x_depth", o->min_baseline_x_depth, 0.0, 10.0,
               "a keyframe joins the window after moving this share of the scene depth");
  o->segment_margin_px =
      m.Int("segment_margin_px", o->segment_margin_px, -1, 100,
            "depth for segmented RoI pixels grown by this; -1: whole cells");
  o->min_prior_points =
      m.Int("min_prior_points", o->min_prior_points, 1, 10000,
            "d_ini of a RoI: median depth of at least this many map points it covers");
  o->cluster_tolerance_x_depth =
      m.Number("cluster_tolerance_x_depth", o->cluster_tolerance_x_depth, 1e-6, 10.0,
               "a RoI's cloud splits into objects at gaps of this share of d_ini");
  o->min_cluster_share = m.Number("min_cluster_share", o->min_cluster_share, 0.0, 1.0,
                                  "clusters smaller than this x the largest are dropped");
  o->roi.cell_px_at_640 = m.Int("cell_px", o->roi.cell_px_at_640, 2, 100,
                                "grid RoI cell at 640 px width, scaled with the image");
  o->roi.min_cells =
      m.Int("min_roi_cells", o->roi.min_cells, 1, 10000, "smaller RoIs are dropped");
  o->depth.gradient_threshold =
      m.Number("gradient_threshold", o->depth.gradient_threshold, 0.0, 1000.0,
               "reference pixels with a weaker gradient are skipped");
  o->depth.zncc_threshold =
      m.Number("zncc_threshold", o->depth.zncc_threshold, -0.999, 0.999,
               "eq. 4: a match needs a ZNCC above this (at 1 none would, at -1 all)");
  o->depth.block_px = m.Int("block_px", o->depth.block_px, 3, 31,
                            "ZNCC block side, odd (a centre pixel)");
  if (o->depth.block_px % 2 == 0)
    m.Fail("block_px", "must be odd (a block has a centre pixel)");
  o->depth.initial_sigma_x_depth =
      m.Number("initial_sigma_x_depth", o->depth.initial_sigma_x_depth, 1e-6, 100.0,
               "the paper's sigma 0.1 /m at d_ini 3 m, scale-free");
  o->depth.final_sigma_x_depth = m.Number(
      "final_sigma_x_depth", o->depth.final_sigma_x_depth, 1e-9, 100.0,
      "the paper's threshold 0.001 as a depth variance (m^2) at 3 m, scale-free");
  o->positioning.neighbours =
      m.Int("filter_neighbours", o->positioning.neighbours, 1, 1000,
            "statistical outlier removal (Section 3.2.2): neighbours");
  o->positioning.stddev_multiplier =
      m.Number("filter_stddev", o->positioning.stddev_multiplier, 0.0, 10.0,
               "... and the standard-deviation multiplier");
  o->objects.confirm_batches =
      m.Int("confirm_batches", o->objects.confirm_batches, 1, 100,
            "a new object needs this many consecutive batches");
  o->objects.cull_unfound_batches =
      m.Int("cull_unfound_batches", o->objects.cull_unfound_batches, 0, 10000,
            "an object in view this many batches and never observed again is removed as "
            "a ghost (ours; 0: never)");
  o->objects.keep_apart_batches =
      m.Int("keep_apart_batches", o->objects.keep_apart_batches, 0, 1000,
            "objects seen apart in this many batches never merge (ours; 0: off)");
  o->objects.depth_sigma_ratio =
      m.Number("object_depth_sigma_ratio", o->objects.depth_sigma_ratio, 1.0, 1000.0,
               "a batch centroid's sigma along its ray / across it (ours); 1: eq. 3's "
               "point-count weights alone");
  ReadGeoPositioning(m, o);
  m.Finish();
}

}  // namespace

SystemOptions ReadSystemOptions(const YamlMap& root) {
  SystemOptions o;
  o.mode = ParsePipelineMode(
      root.Choice("mode", "lockstep", PipelineModeNames(),
                  "lockstep (deterministic) or realtime (threads run free)"));
  const uint64_t seed = static_cast<uint64_t>(
      root.Int("seed", 1, 0, 1 << 30, "RANSAC seeds of initialisation and loop closing"));
  o.tracker.two_view.seed = seed;
  o.loop.seed = seed;
  o.queue_capacity = root.Int("queue_capacity", o.queue_capacity, 1, 1000,
                              "keyframes waiting between threads");
  o.atlas = root.Bool("atlas", o.atlas,
                      "keep the maps tracking lost and merge them back on a recognised "
                      "place (false: discard them)");
  o.atlas_min_keyframes =
      root.Int("atlas_min_keyframes", o.atlas_min_keyframes, 1, 100000,
               "a lost map with fewer keyframes is discarded (ORB-SLAM3's rule)");
  ReadOrb(root.MapOrEmpty("orb", "ORB features (Section 3.1)"), &o.tracker.orb);
  ReadTracking(root.MapOrEmpty("tracking", "the tracking thread"), &o.tracker);
  ReadMapping(root.MapOrEmpty("mapping", "the local mapping thread"), &o.mapper);
  ReadLoop(root.MapOrEmpty("loop", "the loop closing thread"), &o);
  ReadSemantic(root.MapOrEmpty("semantic",
                               "segmentation + semantic positioning threads "
                               "(Section 3.2) and geo-positioning (3.3)"),
               &o.semantic);
  root.Finish();
  return o;
}

SystemOptions LoadSystemOptions(const std::string& path,
                                const std::vector<YamlOverride>& overrides) {
  return ReadSystemOptions(
      path.empty() ? YamlMap::Parse("{}", "<built-in SLAM defaults>", overrides, "slam.")
                   : YamlMap::Load(path, overrides, "slam."));
}

FieldLog DescribeSystemOptions() {
  auto log = std::make_shared<FieldLog>();
  ReadSystemOptions(YamlMap::Describe("{}", "<built-in SLAM defaults>", log));
  return *log;
}

}  // namespace ptisim::slam
