# Failure-injection test scenario (tests/integration/failure_injection_test.cpp): four small satellites with a
# GE pyramid of four reaction wheels, magnetorquers and ADCS each, 300 s at 1 s steps. The test runs it paced
# (--realtime 20), injects wheel failures with `constellation inject` while it runs, and reruns it in batch mode
# with the schedule `constellation schedule` exports. No failures here: they come from the test.

name: failure-injection-4sat

epoch: 2025-03-20T00:00:00Z

step_s: 1
duration_s: 300

environment:
  gravity:
    j2: true
  atmosphere:
    model: exponential
    corotating: true
  magnetic_field:
    model: tilted-dipole

run:
  domain_id: 80
  transport: shm
  grant_window_steps: 10
  seed: 1

satellites:
  - id: alpha
    mass_kg: 20
    orbit:
      elements: {altitude_m: 550e3, e: 0, i_deg: 53, raan_deg: 0, argp_deg: 0, true_anomaly_deg: 0}
    inertia_kg_m2: [0.9, 1.0, 1.1]
    wheels:
      layout: ge-pyramid
      gamma_deg: 72
      rotor_inertia_kg_m2: 2e-4
      max_torque_Nm: 0.01
      max_momentum_Nms: 0.2
      dry_friction_Nm: 1e-5
      initial_speed_rad_s: 0
    magnetorquers: {max_dipole_Am2: 1}
    adcs: {period_s: 2}

  - id: bravo
    mass_kg: 20
    orbit:
      elements: {altitude_m: 550e3, e: 0, i_deg: 53, raan_deg: 0, argp_deg: 0, true_anomaly_deg: 90}
    inertia_kg_m2: [0.9, 1.0, 1.1]
    wheels:
      layout: ge-pyramid
      gamma_deg: 72
      rotor_inertia_kg_m2: 2e-4
      max_torque_Nm: 0.01
      max_momentum_Nms: 0.2
      dry_friction_Nm: 1e-5
      initial_speed_rad_s: 0
    magnetorquers: {max_dipole_Am2: 1}
    adcs: {period_s: 2}

  - id: charlie
    mass_kg: 20
    orbit:
      elements: {altitude_m: 550e3, e: 0, i_deg: 53, raan_deg: 0, argp_deg: 0, true_anomaly_deg: 180}
    inertia_kg_m2: [0.9, 1.0, 1.1]
    wheels:
      layout: ge-pyramid
      gamma_deg: 72
      rotor_inertia_kg_m2: 2e-4
      max_torque_Nm: 0.01
      max_momentum_Nms: 0.2
      dry_friction_Nm: 1e-5
      initial_speed_rad_s: 0
    magnetorquers: {max_dipole_Am2: 1}
    adcs: {period_s: 2}

  - id: delta
    mass_kg: 20
    orbit:
      elements: {altitude_m: 550e3, e: 0, i_deg: 53, raan_deg: 0, argp_deg: 0, true_anomaly_deg: 270}
    inertia_kg_m2: [0.9, 1.0, 1.1]
    wheels:
      layout: ge-pyramid
      gamma_deg: 72
      rotor_inertia_kg_m2: 2e-4
      max_torque_Nm: 0.01
      max_momentum_Nms: 0.2
      dry_friction_Nm: 1e-5
      initial_speed_rad_s: 0
    magnetorquers: {max_dipole_Am2: 1}
    adcs: {period_s: 2}
