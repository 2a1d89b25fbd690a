# A small study that runs on its own, without the calibration (base paper250):
# 8 samples in 2 batches. Run it with
#   snakemake --config studies='[smoke]' studies
description: "paper250 with its tyre cornering stiffness and relaxation lengths and the main frame's inertia spread; a quick check of the study rules."
base: paper250
samples: 8
sampler: latin_hypercube
seed: 7
batch_size: 4
parameters:
  - path: chassis.parts.main_frame.inertia
    distribution: normal
    relative_std: 0.05
    source: "engineering estimate: pendulum measurement, 5 % standard uncertainty"
  - path: tyres.front.lateral.pKy1
    distribution: uniform
    relative_half_width: 0.10
    source: "engineering estimate: cornering stiffness, +-10 %"
  - path: tyres.front.lateral_relaxation_length
    distribution: uniform
    relative_half_width: 0.20
    source: "engineering estimate: relaxation length, +-20 %"
