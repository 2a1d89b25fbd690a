# Parameter study of the report's set: how well do its measurable inputs decide the
# paper's cross points? The set's inertias and tyre properties are spread at the
# uncertainty a measurement of the real vehicle would leave (each spread with its
# source); 256 samples, each evaluated as the workflow evaluates the set (docs/studies.md).
description: >-
  paper250_calibrated with its body inertias at laboratory-pendulum uncertainty, the
  rider's segment data at the spread of the Zatsiorsky-de Leva tables, and the tyres'
  cornering and camber stiffness (+-10 %) and relaxation lengths (+-20 %) at the spread
  of tyre measurements.
base: paper250_calibrated
samples: 256
sampler: latin_hypercube
seed: 2021
batch_size: 32
# speeds: absent = the workflow's centrode_speeds (10, 30, 50 m/s)
parameters:
  # Body inertias, measured on a pendulum (compound or trifilar) in a laboratory.
  - path: chassis.parts.main_frame.inertia
    distribution: normal
    relative_std: 0.05
    source: >-
      engineering estimate: pendulum measurements of a motorcycle frame's moments of
      inertia, 5 % standard uncertainty (+-10 % at two standard deviations: period,
      pivot distance and the frame's centre of mass); one factor for the whole tensor,
      since the calibrated frame sits on its triangle inequality (Ixx + Izz = Iyy)
  - path: front_frame.upper_fork.inertia
    distribution: normal
    relative_std: 0.05
    source: "engineering estimate: pendulum measurement of the steered assembly, 5 % standard uncertainty"
  - path: front_frame.lower_fork.inertia
    distribution: normal
    relative_std: 0.05
    source: "engineering estimate: pendulum measurement of the fork sliders, 5 % standard uncertainty"
  - path: front_wheel.spin_inertia
    distribution: normal
    relative_std: 0.03
    source: "engineering estimate: torsional-pendulum measurement of a wheel about its axle, 3 % standard uncertainty (a wheel is a compact, balanced body)"
  - path: rear_wheel.spin_inertia
    distribution: normal
    relative_std: 0.03
    source: "engineering estimate: torsional-pendulum measurement of a wheel about its axle, 3 % standard uncertainty"
  - path: front_wheel.diametral_inertia
    distribution: normal
    relative_std: 0.03
    source: "engineering estimate: compound-pendulum measurement of a wheel about a diameter on the same rig, 3 % standard uncertainty"
  - path: rear_wheel.diametral_inertia
    distribution: normal
    relative_std: 0.03
    source: "engineering estimate: compound-pendulum measurement of a wheel about a diameter on the same rig, 3 % standard uncertainty"
  # The rider, from segment tables (Zatsiorsky-Seluyanov data adjusted by de Leva 1996).
  - path: chassis.parts.rider_upper_body.inertia
    distribution: normal
    relative_std: 0.10
    source: >-
      engineering estimate: segment inertias of one rider predicted by the
      Zatsiorsky-de Leva regressions (de Leva 1996) scatter between individuals of one
      mass by about 10 %; one factor for the tensor (the posture, not the axis, is unknown)
  - path: chassis.parts.rider_lower_body.inertia
    distribution: normal
    relative_std: 0.10
    source: "engineering estimate: as the upper body, about 10 % between individuals (de Leva 1996 segment tables)"
  - path: chassis.parts.rider_upper_body.centre_of_mass[1]
    distribution: normal
    std: 0.02
    source: >-
      engineering estimate: height of the upper body's centre of mass from de Leva's
      segment centre-of-mass fractions and the rider's posture on the saddle, 0.02 m
      standard uncertainty
  # Tyres: flat-track or trailer measurements.
  - path: tyres.front.lateral.pKy1
    distribution: uniform
    relative_half_width: 0.10
    source: "engineering estimate: cornering stiffness of a motorcycle tyre measured on a flat track or a trailer, +-10 % with inflation, temperature and wear"
  - path: tyres.rear.lateral.pKy1
    distribution: uniform
    relative_half_width: 0.10
    source: "engineering estimate: cornering stiffness, +-10 % (as the front)"
  - path: tyres.front.lateral.pKy6
    distribution: uniform
    relative_half_width: 0.10
    source: "engineering estimate: camber stiffness of a motorcycle tyre measured on a flat track or a trailer, +-10 %"
  - path: tyres.rear.lateral.pKy6
    distribution: uniform
    relative_half_width: 0.10
    source: "engineering estimate: camber stiffness, +-10 % (as the front)"
  - path: tyres.front.lateral_relaxation_length
    distribution: uniform
    relative_half_width: 0.20
    source: "engineering estimate: relaxation length from a step-steer or rolling-tyre test, +-20 % (it also varies with load and speed)"
  - path: tyres.rear.lateral_relaxation_length
    distribution: uniform
    relative_half_width: 0.20
    source: "engineering estimate: relaxation length, +-20 % (as the front)"
