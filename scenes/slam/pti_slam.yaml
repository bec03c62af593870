# PTI-SLAM settings. Every field is optional; the values below are the
# defaults (the paper's, Section 4.1). Override any with --set slam.KEY=VALUE,
# e.g. --set slam.orb.features=2000.
mode: lockstep            # lockstep (deterministic) | realtime (threads run free)
seed: 1                   # RANSAC seeds of initialisation and loop closing
queue_capacity: 16        # keyframes waiting between threads
atlas: true               # keep the maps tracking lost and merge them back on a recognised place (false: discard them)
atlas_min_keyframes: 10   # a lost map with fewer keyframes is discarded (ORB-SLAM3's rule)
orb:
  features: 1500          # per image, over all levels
  levels: 8
  scale_factor: 1.2
  fast_threshold: 20      # FAST threshold; cells with no corner retry at:
  min_fast_threshold: 7
  cell_size_px: 30        # grid cell of the uniform distribution at 640 px width, grown with wider images
tracking:
  min_init_matches: 100   # matches to attempt monocular initialisation
  min_init_points: 100    # points the initial map must keep
  init_min_parallax_deg: 2.0  # ORB-SLAM uses 1; 2 avoids a weak first map (tracker.h)
  projection_radius_px: 15  # constant-velocity search radius at level 0, at 640 px and 78 deg (grown with the focal length)
  min_inliers: 30         # local-map inliers to stay tracking
  min_inliers_after_reloc: 50
  keyframe_max_frames: 20 # a keyframe at least every this many frames
  keyframe_min_frames: 0
  keyframe_ratio: 0.9     # new keyframe when tracked < ratio * reference's
  reset_below_keyframes: 60  # lost with a map this small: start over (tracker.h)
  collapse_depth_ratio: 0.1  # or its median depth fell below 0.1 x the first: start over (0: off)
  new_map_after_lost_s: 1.0  # lost this long with a larger map: start a new one (0: relocalise only)
  relocalise_in_other_maps: true  # until a new map is initialised, relocalise in the kept ones too
mapping:
  triangulation_neighbours: 20
  fusion_neighbours: 20
  redundancy_ratio: 0.9   # keyframe culling: the 90 % rule
  cull_min_age: 8         # keyframes younger than this many are never culled
  scale_anchor_min_keyframes: 30  # a whole-map local BA this big holds the scale (ours; 0: off; README)
  ba_iterations: 10
loop:
  enabled: true
  consistency: 3          # consecutive consistent detections
  min_matches: 40         # matches after projecting the loop neighbourhood
  global_ba: true         # full bundle adjustment after a closure
semantic:                 # segmentation + semantic positioning threads (Section 3.2)
  enabled: true           # needs a segmenter (ptisim run: the simulated one)
  segment_class: insulator  # what the segmenter's masks show; the surveyed class matched
  window: 10              # N, keyframes per batch (Section 4.5.1)
  depth_window: sliding   # sliding (the paper) | long_term (ablation: one reference
                          #   tracked over long_term_keyframes later keyframes)
  long_term_keyframes: 30
  min_baseline_x_depth: 0.05  # a keyframe joins the window after moving 5 % of the
                          #   scene depth (ours come more often than the paper's)
  segment_margin_px: 1    # depth for segmented RoI pixels grown by this; -1: whole cells
  min_prior_points: 5     # d_ini of a RoI: median depth of the map points it covers
  cluster_tolerance_x_depth: 0.03  # a RoI's cloud splits into objects at gaps this
  min_cluster_share: 0.5  #   share of d_ini; smaller clusters than this x the largest go
  cell_px: 10             # grid RoI cell at 640 px width, scaled with the image
  min_roi_cells: 4        # smaller RoIs are dropped
  gradient_threshold: 50  # reference pixels with a weaker gradient are skipped
  zncc_threshold: 0.85    # eq. 4
  block_px: 5             # ZNCC block side
  initial_sigma_x_depth: 0.3   # the paper's sigma 0.1 /m at d_ini 3 m, scale-free
  final_sigma_x_depth: 0.0105  # the paper's threshold 0.001 as a depth variance (m^2) at 3 m, scale-free
  filter_neighbours: 80   # statistical outlier removal (Section 3.2.2)
  filter_stddev: 0.5
  confirm_batches: 3      # a new object needs this many consecutive batches
  cull_unfound_batches: 20  # an object in view this many batches and never observed
                            #   again is removed as a ghost (ours; 0 = never)
  keep_apart_batches: 3   # objects seen apart in this many batches never merge (ours; 0 = off)
  object_depth_sigma_ratio: 10  # a batch centroid's sigma along its ray / across it
                                #   (ours); 1 = eq. 3's point-count weights alone
  gnss_prior: true        # let GNSS fixes (gnss.csv, ptisim run --gnss) choose between
                          #   association hypotheses the survey leaves open (a
                          #   symmetric tower); never used as a position
  gnss_min_fixes: 10      # ... camera positions with a fix before it may choose
  gnss_max_rms_m: 0.6     # ... the chosen track's RMS from the fixes, offset removed
  gnss_margin_m: 1.0      # ... and every other track's, this much larger
  gnss_max_offset_sigmas: 4.0  # ... and the track's mean offset from the fixes within
                               #   this many of their reported 1-sigma accuracies;
                               #   a choice is withdrawn when its track leaves them
  gnss_max_lever_arm_m: 0.5    # ... beyond this antenna-to-camera distance
  geo_source: object_map  # object_map (Umeyama on all associated mapped objects, each
                          #   batch) | algorithm1 (the paper's per-batch fit + refit)
  geo_refit_after: 12     # Algorithm 1: continuous observations before the refit
  geo_refit_best: 5       # ... using this many lowest-deviation observations
