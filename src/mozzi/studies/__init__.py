"""Parameter studies: the uncertainty of the cross points, modes and statements of a set.

A study (``config/studies/<name>.yaml``) spreads chosen leaves of an analysed
parameter set (its measured inertias, its tyre properties) with a stated source
for each spread, draws a Latin hypercube or Sobol sample of them, evaluates every
sample as the workflow evaluates a set (trim, linearisation, named modes, screw
axes, cross points, the section-2 statements) and gathers the results into
quantiles, shares and rank correlations. Modules: :mod:`~mozzi.studies.spec`
(the study file), :mod:`~mozzi.studies.sampling` (the samples and their
overlays), :mod:`~mozzi.studies.evaluation` (one sample),
:mod:`~mozzi.studies.tables` (the per-sample tables),
:mod:`~mozzi.studies.gather` (quantiles and shares) and
:mod:`~mozzi.studies.sensitivity` (rank correlations).
"""
