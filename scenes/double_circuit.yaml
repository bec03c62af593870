# The double-circuit suspension tower of Figure 2: three crossarm pairs, six
# insulator strings (glass discs), a ground-wire peak with its shield wire.
# Every field is documented in docs/configuration.md.
name: double_circuit
anchor:
  latitude_deg: 30.6012
  longitude_deg: 114.2875
  altitude_m: 30.0
  heading_deg: 90.0
tower:
  type: double_circuit
  body_height_m: 30.0
  base_width_m: 6.0
  top_width_m: 1.5
  panels: 12
  leg_m: 0.12
  brace_m: 0.06
  thickness_m: 0.01
  peak_height_m: 34.0
  crossarms:
    - {height_m: 22.0, span_m: 3.6, depth_m: 1.0}
    - {height_m: 26.0, span_m: 4.8, depth_m: 1.1}
    - {height_m: 30.0, span_m: 3.6, depth_m: 1.0}
  insulator:
    discs: 9
    disc_diameter_m: 0.255
    pitch_m: 0.146
    material: glass
conductors:
  enabled: true
  length_m: 60.0
  sag_m: 2.0
  radius_m: 0.015
  dampers: true
  ground_wire: true
ground:
  type: field
  size_m: 500.0
  clutter: 50
background:
  buildings: 16
  min_distance_m: 70.0
  max_distance_m: 200.0
  min_height_m: 4.0
  max_height_m: 20.0
