# The circumvolant orbit of circumvolant.yaml with occasional rapid rotation
# (Section 4.6, Table 7: "flight with occasional rapid rotation in steady
# illumination"): four sharp swings of the camera away from the tower and
# back, at peak rates of 120-180 deg/s, plus light gimbal jitter.
# Every field is documented in docs/configuration.md.
type: circumvolant
name: rapid_rotation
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
perturbations:
  bursts:
    - {start_s: 12.0, duration_s: 0.8, yaw_rate_dps: 150}
    - {start_s: 24.0, duration_s: 0.6, yaw_rate_dps: -180}
    - {start_s: 36.0, duration_s: 1.0, yaw_rate_dps: 120, pitch_rate_dps: 60}
    - {start_s: 48.0, duration_s: 0.8, yaw_rate_dps: -150, pitch_rate_dps: -40}
  jitter:
    position_sigma_m: 0.005
    rotation_sigma_deg: 0.1
    min_hz: 0.3
    max_hz: 3.0
