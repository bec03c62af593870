# Steady light: the paper's "normal scene" (Tables 5 and 7). A clear October
# afternoon at the scene's anchor (Wuhan for the built-in scenes): the sun is
# in the south-west at about 38 deg, behind a camera that looks east (the
# handheld plan, facing the tower from the west). The sun follows the clock,
# about 0.25 deg a minute. Every field is documented in docs/configuration.md.
profile: normal
sun:
  date: 2021-10-15
  local_time: "14:30:00"
  utc_offset_h: 8
  refraction: true
  irradiance: 1.0
  colour: [1.0, 0.97, 0.92]
  extinction: true
sky:
  zenith: [0.10, 0.17, 0.36]
  horizon: [0.38, 0.43, 0.50]
  ground: [0.12, 0.11, 0.10]
  aureole: 0.6
  veiling_glare: 0.02
exposure:
  mode: auto
  adaptation_s: 0.5
