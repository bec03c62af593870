# The circumvolant flight of the paper's experiment (Section 4.1): one lap
# around the miniature T-type tower on the roof (scenes/miniature_t_tower.yaml),
# 3.0 m from the tower axis at 1.7 m height, the gimbal holding the middle of
# the tower (1.35 m) in the image centre. Insulators are seen from 1.3 to
# 4.0 m (the paper: 1-3.8 m). 60 s at 20 Hz = 1200 frames; the UAV starts and
# stops at rest (3 s speed ramps). The default plan.
# Every field is documented in docs/configuration.md.
type: circumvolant
name: circumvolant
scene: ../scenes/miniature_t_tower.yaml
camera:
  rate_hz: 20
  exposure_s: 0.005
centre: [0.0, 0.0]
radius_m: 3.0
altitude_m: 1.7
laps: 1
duration_s: 60
ramp_s: 3
direction: ccw
start_angle_deg: -90
gimbal:
  look_at: [0.0, 0.0, 1.35]
