# The smallest valid scenario: only the required keys; everything else takes its default.
name: minimal
epoch: 2012-01-01T00:00:00Z
step_s: 1
duration_s: 60
satellites:
  - id: only
    mass_kg: 26
    orbit:
      elements:
        altitude_m: 340e3
