# Variant of params/paper250.yaml: the gyroscopic couple of the engine's
# rotating parts (Cossalter, Motorcycle Dynamics, 2nd ed., gyroscopic effects
# of the engine). The engine's mass stays in the chassis; only the spin of the
# crankshaft and the parts geared to it is added.
base: paper250
description: >-
  paper250 with the rotating parts of a transverse inline-four sport engine
  (600-1000 cc class): polar inertia 0.012 kg m^2 referred to the crankshaft,
  turning forward like the wheels at 5 times the rear wheel's spin rate (a top
  gear).
engine:
  spin_inertia: {value: 0.012, source: "engineering estimate: inline-four crankshaft of a 600-1000 cc sport engine, about 12 kg with a radius of gyration of about 0.03 m (0.011 kg m^2), plus alternator rotor and primary gear referred to crankshaft speed; Cossalter (Motorcycle Dynamics) notes the engine's spin momentum is a small fraction of the wheels' (here 0.012 x 5 = 0.06 kg m^2 against 0.9 kg m^2 of wheel spin inertia)"}
  spin_axis: {value: [0.0, 1.0, 0.0], source: "transverse crankshaft: along the chassis y axis (SAE, to the right)"}
  speed_ratio: {value: 5.0, source: "engineering estimate: overall reduction crankshaft to rear wheel in top gear of a 600-1000 cc sport machine, primary about 1.6-2.0 x sixth gear about 1.0-1.2 x final drive about 2.5-2.9 = 4.5-6; positive: a conventional crankshaft turns forward, like the wheels"}
