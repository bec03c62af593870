# The paper's experiment (Section 4.1): a miniature T-type lattice tower on a
# rooftop, carrying real-size 35 kV suspension strings (3 x XP-70 ceramic
# discs) with link fittings and clamps, plus two extra strings on stands on
# each side (Section 4.4) so geo-positioning sees >= 3 objects.
# Every field is documented in docs/configuration.md.
name: miniature_t_tower
anchor:
  latitude_deg: 30.5284
  longitude_deg: 114.3566
  altitude_m: 42.0
  heading_deg: 90.0
tower:
  type: t_type
  body_height_m: 2.0
  base_width_m: 0.7
  top_width_m: 0.24
  panels: 6
  leg_m: 0.03
  brace_m: 0.018
  thickness_m: 0.004
  peak_height_m: 2.4
  peak_string: true
  crossarms:
    - {height_m: 1.85, span_m: 0.95, depth_m: 0.2}
  insulator:
    discs: 3
    disc_diameter_m: 0.255
    pitch_m: 0.146
    material: ceramic
stands:
  - {name: stand_w1, base: [-1.6, -0.55, 0.0], height_m: 1.45, arm_m: 0.3, yaw_deg: 0}
  - {name: stand_w2, base: [-1.6, 0.55, 0.0], height_m: 1.25, arm_m: 0.3, yaw_deg: 180}
  - {name: stand_e1, base: [1.6, -0.55, 0.0], height_m: 1.25, arm_m: 0.3, yaw_deg: 0}
  - {name: stand_e2, base: [1.6, 0.55, 0.0], height_m: 1.45, arm_m: 0.3, yaw_deg: 180}
conductors:
  enabled: false
ground:
  type: roof
  size_m: 16.0
  gravel_bed_m: 6.0
  parapet_height_m: 1.0
  street_depth_m: 18.0
  clutter: 12
background:
  buildings: 26
  min_distance_m: 20.0
  max_distance_m: 55.0
  min_height_m: 6.0
  max_height_m: 28.0
