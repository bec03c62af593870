# The extreme scene of Table 5 (Section 4.5.1): examining the target against
# the sun. The sun stands 10 deg above the horizon straight along the
# inspection's look direction: east (azimuth 90), the direction in which the
# handheld plan faces the tower from the west; on the default orbit (centred
# on the tower base) the sun is in view over the west half of the circle. Move
# the camera side to side and the sun enters and leaves the frame: veiling
# glare, bloom and auto exposure make the brightness swing. For another plan,
# set against_sun.look_azimuth_deg to its look direction.
profile: against_sun
against_sun:
  look_azimuth_deg: 90
  azimuth_offset_deg: 10
  elevation_deg: 22
sun:
  irradiance: 1.4
  extinction: true
sky:
  zenith: [0.09, 0.14, 0.30]
  horizon: [0.55, 0.50, 0.44]
  ground: [0.10, 0.09, 0.08]
  aureole: 1.5
  veiling_glare: 0.06
exposure:
  mode: auto
  adaptation_s: 0.4
