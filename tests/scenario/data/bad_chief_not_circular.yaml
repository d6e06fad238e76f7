# The chief of an HCW placement must be on a circular orbit; 'a' has e = 0.01.
name: bad-chief
epoch: 2012-01-01T00:00:00Z
step_s: 1
duration_s: 60
satellites:
  - id: a
    mass_kg: 26
    orbit:
      elements: {altitude_m: 340e3, e: 0.01}
  - id: b
    mass_kg: 26
    orbit:
      hcw:
        chief: a
        c_m: [0, 0, 200, 0, 20, 0]
