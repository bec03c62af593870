# Checkpoint inspection of the double-circuit tower of Figure 2
# (scenes/double_circuit.yaml), generated from the scene's components: the
# overview, the tower top, the six insulator strings, a clamp and a damper on
# each side, the tower body and the view down the line, each hovered for 3 s,
# joined by minimum-jerk transits. Every point and the whole path keep the
# regulation 2.5 m from all geometry (Section 2.1.1).
# Every field is documented in docs/configuration.md.
type: checkpoint
name: checkpoints_double_circuit
scene: ../scenes/double_circuit.yaml
camera:
  rate_hz: 20
  exposure_s: 0.005
safety_distance_m: 2.5
auto: true
standoff_m: 4.0
view_azimuth_deg: 30
speed_mps: 2.0
yaw_rate_dps: 30
hover_s: 3
