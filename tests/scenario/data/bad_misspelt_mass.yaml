# A scenario with one mistake: satellite 'b' misspells mass_kg (line 17, column 5).
name: bad-misspelt-mass
epoch: 2012-01-01T00:00:00Z
step_s: 1
duration_s: 60
satellites:
  - id: a
    mass_kg: 26
    orbit:
      elements:
        altitude_m: 340e3
        i_deg: 51.7
  - id: b
    orbit:
      hcw: {chief: a, c_m: [0, 0, 200, 0, 20, 0]}
    aero: {body_area_m2: 0.1}
    mass_gk: 26
