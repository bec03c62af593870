# A full-size 35 kV T-type lattice suspension tower in a field, with
# conductors and Stockbridge dampers. Every field is documented in
# docs/configuration.md.
name: tower_35kv_t
anchor:
  latitude_deg: 30.4921
  longitude_deg: 114.4102
  altitude_m: 25.0
  heading_deg: 90.0
tower:
  type: t_type
  body_height_m: 14.0
  base_width_m: 3.4
  top_width_m: 0.9
  panels: 9
  leg_m: 0.09
  brace_m: 0.05
  thickness_m: 0.008
  peak_height_m: 16.0
  peak_string: true
  crossarms:
    - {height_m: 13.0, span_m: 2.4, depth_m: 0.7}
  insulator:
    discs: 3
    disc_diameter_m: 0.255
    pitch_m: 0.146
    material: ceramic
conductors:
  enabled: true
  length_m: 45.0
  sag_m: 1.2
  radius_m: 0.012
  dampers: true
ground:
  type: field
  size_m: 400.0
  clutter: 40
background:
  buildings: 18
  min_distance_m: 45.0
  max_distance_m: 140.0
  min_height_m: 4.0
  max_height_m: 16.0
