# Transient specular flashes off the glazed insulators. Every 2 s slot holds,
# with probability 0.8, one 0.25 s flash at a seeded time: the sun brightens
# up to 4x and its direction swings out by up to 4 deg and back, so the mirror
# highlights of the glazed sheds run across the discs and flare (the swing
# stands in for the gimbal jitter and string sway that cause real glints).
# The sun is in the south-south-east, front-right of a camera looking east.
profile: flashes
sun:
  azimuth_deg: 150
  elevation_deg: 35
  irradiance: 1.0
sky:
  aureole: 0.8
  veiling_glare: 0.03
flashes:
  rate_hz: 0.5
  probability: 0.8
  duration_s: 0.25
  gain: 4.0
  sweep_deg: 4.0
  start_s: 1.0
exposure:
  mode: auto
  adaptation_s: 0.5
