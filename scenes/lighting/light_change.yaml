# Variable illumination: the "light change" scene of Table 7. The sun
# fluctuates smoothly (thin high cloud, seeded by the run's --seed), goes
# behind a cloud bank at 18 s (down to 30 % within 1.5 s, the sky turns grey)
# and comes back at 38 s (the sky dims with the sun, as the square root); cloud shadows drift over the site at 2 m/s.
# Auto exposure lags each change by ~0.8 s, so the brightness pumps.
profile: light_change
sun:
  azimuth_deg: 210
  elevation_deg: 45
  irradiance: 1.0
sky:
  zenith: [0.10, 0.17, 0.36]
  horizon: [0.38, 0.43, 0.50]
  ground: [0.12, 0.11, 0.10]
clouds:
  coverage: 0.35
  scale_m: 30
  opacity: 0.75
  wind_mps: [1.8, 0.8]
light_change:
  period_s: 5
  sun_variation: 0.3
  sky_variation: 0.1
  coverage_variation: 0.15
  overcast_desaturation: 0.6
  sky_coupling: 0.5
  steps:
    - {time_s: 18, level: 0.3, ramp_s: 1.5}
    - {time_s: 38, level: 1.0, ramp_s: 2.5}
exposure:
  mode: auto
  adaptation_s: 0.8
