# Variant of params/paper250.yaml: the rider's upper body leans on the chassis.
# The chassis part rider_upper_body moves, unchanged, into the block
# rider_upper_body (the part keeps a zero mass, an overlay cannot remove it), so
# the whole-vehicle mass, centre of mass and inertia are those of paper250; the
# lean joint, its stiffness and damping are SEL2004's.
base: paper250
description: >-
  paper250 with the rider's upper body (head, trunk and arms, 45.2 kg) on a
  lean joint about the chassis x axis through the saddle point, with SEL2004's
  passive lean stiffness and damping; the legs stay rigid with the chassis.
chassis:
  parts:
    rider_upper_body:
      mass: {value: 0.0, source: "variant paper250_rider_lean: moved to the block rider_upper_body (base 45.2 kg)"}
      inertia:
        xx: {value: 0.0, source: "variant paper250_rider_lean: moved to the block rider_upper_body"}
        yy: {value: 0.0, source: "variant paper250_rider_lean: moved to the block rider_upper_body"}
        zz: {value: 0.0, source: "variant paper250_rider_lean: moved to the block rider_upper_body"}
        xz: {value: 0.0, source: "variant paper250_rider_lean: moved to the block rider_upper_body"}
rider_upper_body:
  mass: {value: 45.2, source: "paper250 chassis part rider_upper_body: Zatsiorsky-de Leva (de Leva 1996) male fractions, head 6.94 + trunk 43.46 + 2 x (upper arm 2.71 + forearm 1.62 + hand 0.61) % = 60.28 % of 75 kg"}
  centre_of_mass: {value: [0.3, -1.1], source: "paper250 chassis part rider_upper_body: 0.30 m above and 0.05 m ahead of the saddle (SEL2004: 0.30 m above, 0.05 m ahead of its seat point); de Leva's trunk and head centres of mass (44.86 % of the trunk from the neck, 59.76 % of the head from the vertex) give about 0.31 m above the hips"}
  inertia:
    xx: {value: 1.9, source: "paper250 chassis part rider_upper_body (SEL2004 1.428 x 45.2/33.68); a segment model with de Leva's fractions and radii of gyration (trunk 15 deg forward, forearms forward) gives about 1.7"}
    yy: {value: 1.8, source: "paper250 chassis part rider_upper_body (SEL2004 1.347 x 45.2/33.68); the de Leva segment model gives about 1.9"}
    zz: {value: 0.75, source: "paper250 chassis part rider_upper_body (SEL2004 scaled, more upright trunk); the de Leva segment model gives about 0.9"}
    xz: {value: 0.25, source: "paper250 chassis part rider_upper_body (SEL2004 +0.443 reduced for a more upright trunk); the de Leva segment model gives about 0.1"}
  lean_axis_point: {value: [0.25, -0.8], source: "engineering estimate: the saddle point (paper section 4: 0.80 m above the road, 0.25 m ahead of the rear contact), as SEL2004's lean joint at its seat point p9"}
  lean_stiffness: {value: 380.0, source: "SEL2004 rider lean stiffness 380 N m/rad (TUMFTM Group_Frame.xml rider_lean); above m g h = 45.2 x 9.81 x 0.30 = 133 N m/rad, so the upright rider is statically stable"}
  lean_damping: {value: 34.0, source: "SEL2004 rider lean damping 34 N m s/rad (TUMFTM Group_Frame.xml rider_lean)"}
