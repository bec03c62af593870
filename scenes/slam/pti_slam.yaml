# PTI-SLAM settings. Every field is optional; the values below are the
# defaults (the paper's, Section 4.1). Override any with --set slam.KEY=VALUE,
# e.g. --set slam.orb.features=2000.
mode: lockstep            # lockstep (deterministic) | realtime (threads run free)
seed: 1                   # RANSAC seeds of initialisation and loop closing
queue_capacity: 16        # keyframes waiting between threads
orb:
  features: 1500          # per image, over all levels
  levels: 8
  scale_factor: 1.2
  fast_threshold: 20      # FAST threshold; cells with no corner retry at:
  min_fast_threshold: 7
  cell_size_px: 30        # grid cell of the uniform distribution
tracking:
  min_init_matches: 100   # matches to attempt monocular initialisation
  min_init_points: 100    # points the initial map must keep
  init_min_parallax_deg: 2.0  # ORB-SLAM uses 1; 2 avoids a weak first map (tracker.h)
  projection_radius_px: 15  # constant-velocity search radius at level 0
  min_inliers: 30         # local-map inliers to stay tracking
  min_inliers_after_reloc: 50
  keyframe_max_frames: 20 # a keyframe at least every this many frames
  keyframe_min_frames: 0
  keyframe_ratio: 0.9     # new keyframe when tracked < ratio * reference's
mapping:
  triangulation_neighbours: 20
  fusion_neighbours: 20
  redundancy_ratio: 0.9   # keyframe culling: the 90 % rule
  cull_min_age: 8         # keyframes younger than this many are never culled
  ba_iterations: 10
loop:
  enabled: true
  consistency: 3          # consecutive consistent detections
  min_matches: 40         # matches after projecting the loop neighbourhood
  global_ba: true         # full bundle adjustment after a closure
