# Variant of params/sel2004.yaml: the rider's lean joint locked (rigid rider).
# The upper body stays a separate body held at its design position, so this
# set is the rigid-rider SEL2004 machine (the upper body rigid with the main
# frame, as a chassis part would be).
base: sel2004
description: >-
  sel2004 with the rider's upper body locked to the main frame (no lean
  freedom): the rigid-rider SEL2004 machine.
locked: [rider_lean]
