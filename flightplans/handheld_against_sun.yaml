# Table 5's extreme case (Section 4.5.1): the UAV is carried by hand from side
# to side in front of the miniature tower, facing the sun. The camera stands
# WEST of the tower (x = -4 m) and looks EAST at it (look_direction_deg 0 is
# the ENU +x axis, compass azimuth 90 deg); it sweeps +-1.2 m north-south
# while keeping the tower centre [0, 0, 1.35] in view. For the sun to be
# behind the tower the lighting must put it in the EAST, low: compass
# azimuth about 90 deg, elevation 5-20 deg (the camera pitch is about -2 deg).
# Every field is documented in docs/configuration.md.
type: handheld
name: handheld_against_sun
scene: ../scenes/miniature_t_tower.yaml
camera:
  rate_hz: 20
  exposure_s: 0.005
target: [0.0, 0.0, 1.35]
look_direction_deg: 0
distance_m: 4.0
height_m: 1.5
amplitude_m: 1.2
period_s: 6
cycles: 5
ramp_s: 2
look: target
tremor:
  enabled: true
  position_sigma_m: 0.001
  rotation_sigma_deg: 0.1
  min_hz: 4
  max_hz: 12
