# Suzuki GSX-R1000 of Sharp, Evangelou & Limebeer, "Advances in the modelling of
# motorcycle dynamics", Multibody System Dynamics 12 (2004) 251-283 (SEL2004).
# Rider upper body on a lean joint at the seat point, with SEL2004's passive
# lean stiffness and damping (the block rider_upper_body); the main frame
# carries the rider's lower body. params/variants/sel2004_locked_rider.yaml
# locks the lean joint (rigid rider).
# Transcriptions used (numbers only, no code): BPMinaker/EoM_samples
# models/input_ex_GSXR.jl ("EoM"), TUMFTM/motorcycle_model Data/Group_*.xml
# ("TUMFTM", written from its Data.xlsx). Source points there are (x, z up);
# here z is down, so every z changes sign, and so does every I_xz (see below).
name: sel2004
description: >-
  SEL2004 Suzuki GSX-R1000 with the rider's upper body leaning on the main
  frame (revolute joint about the frame's x axis at the seat point p9, spring
  380 N m/rad and damper 34 N m s/rad), the lower body rigid with the main
  frame. Geometry, masses, inertias and suspension from the EoM_samples
  transcription of SEL2004; tyre Magic Formula coefficients, tyre carcass and
  twist values from the TUMFTM transcription. I_xz signs: both transcriptions
  give the tensor elements +3.691 (main frame) and -0.443 (upper body) in
  x-forward, z-up axes; a 180 deg turn about x to SAE axes flips the sign of
  I_xz, giving -3.691 and +0.443. Check of the principal-axis tilt: the main
  frame's mass runs from the high rear (seat, tail) to the low front (engine),
  i.e. integral(x z_SAE dm) > 0, so I_xz(SAE) < 0; the rider's upper body leans
  forward (shoulders ahead of the hips and higher), integral(x z_SAE dm) < 0, so
  I_xz(SAE) > 0. Rear suspension reduced to an equivalent vertical wheel rate
  at the axle from the rocker-linkage geometry (see the source texts).
gravity: {value: 9.81, source: "SEL2004 (EoM input_ex_GSXR.jl g = 9.81)"}

chassis:
  saddle_point: {value: [0.364, -0.8438], source: "SEL2004 rider attachment (seat) point p9 (EoM input_ex_GSXR.jl), z sign changed"}
  parts:
    main_frame:
      mass: {value: 165.13, source: "SEL2004 main frame with rider's lower body, m_m (EoM input_ex_GSXR.jl)"}
      centre_of_mass: {value: [0.6779, -0.4724], source: "SEL2004 main frame centre of mass p8 (EoM input_ex_GSXR.jl), z sign changed"}
      inertia:
        xx: {value: 11.085, source: "SEL2004 I_m[1] (EoM input_ex_GSXR.jl)"}
        yy: {value: 22.013, source: "SEL2004 I_m[2] (EoM input_ex_GSXR.jl)"}
        zz: {value: 14.982, source: "SEL2004 I_m[3] (EoM input_ex_GSXR.jl)"}
        xz: {value: -3.691, source: "SEL2004 P_m = +3.691 in x-forward z-up axes (EoM input_ex_GSXR.jl; TUMFTM Group_Frame.xml has the same sign for frame and lower body); sign flipped for SAE z-down (mass low at the front, high at the rear)"}

# The rider's upper body on its lean joint (SEL2004: revolute joint between the
# upper body and the main frame at the seat point p9, axis along the frame's x).
rider_upper_body:
  mass: {value: 33.68, source: "SEL2004 rider upper body m_ub (EoM input_ex_GSXR.jl; TUMFTM Group_Frame.xml m_upper_body)"}
  centre_of_mass: {value: [0.415, -1.14], source: "SEL2004 upper body centre of mass p10 (EoM input_ex_GSXR.jl), z sign changed"}
  inertia:
    xx: {value: 1.428, source: "SEL2004 I_ub[1] (EoM input_ex_GSXR.jl; TUMFTM T_upper_body)"}
    yy: {value: 1.347, source: "SEL2004 I_ub[2] (EoM input_ex_GSXR.jl; TUMFTM T_upper_body)"}
    zz: {value: 0.916, source: "SEL2004 I_ub[3] (EoM input_ex_GSXR.jl; TUMFTM T_upper_body)"}
    xz: {value: 0.443, source: "SEL2004 P_ub = -0.443 in x-forward z-up axes (EoM input_ex_GSXR.jl; TUMFTM T_upper_body off-diagonal -0.443); sign flipped for SAE z-down (trunk leaning forward)"}
  lean_axis_point: {value: [0.364, -0.8438], source: "SEL2004 rider attachment (seat) point p9 where the upper body joins the main frame (EoM input_ex_GSXR.jl \"Seat\"; TUMFTM Group_Frame.xml joint_rider = p9 - p10), z sign changed"}
  lean_stiffness: {value: 380.0, source: "SEL2004 rider lean stiffness 380 N m/rad (TUMFTM Group_Frame.xml rider_lean)"}
  lean_damping: {value: 34.0, source: "SEL2004 rider lean damping 34 N m s/rad (TUMFTM Group_Frame.xml rider_lean)"}

swingarm:
  pivot: {value: [0.549, -0.3608], source: "SEL2004 swing arm pivot p11 (EoM input_ex_GSXR.jl), z sign changed"}
  mass: {value: 8.0, source: "SEL2004 m_sa (EoM input_ex_GSXR.jl)"}
  centre_of_mass: {value: [0.196, -0.3113], source: "SEL2004 swing arm centre of mass p14 (EoM input_ex_GSXR.jl), z sign changed"}
  inertia:
    xx: {value: 0.02, source: "SEL2004 I_sa[1] (EoM input_ex_GSXR.jl)"}
    yy: {value: 0.259, source: "SEL2004 I_sa[2] (EoM input_ex_GSXR.jl)"}
    zz: {value: 0.259, source: "SEL2004 I_sa[3] (EoM input_ex_GSXR.jl)"}
    xz: {value: 0.0, source: "SEL2004: no product of inertia given for the swing arm (EoM input_ex_GSXR.jl)"}

rear_wheel:
  centre: {value: [0.0, -0.297], source: "SEL2004 rear wheel centre p7 (EoM input_ex_GSXR.jl; TUMFTM r_RW = 0.297)"}
  mass: {value: 14.7, source: "SEL2004 m_rw (EoM input_ex_GSXR.jl; TUMFTM m_RW)"}
  spin_inertia: {value: 0.638, source: "SEL2004 I_rw[2] (EoM input_ex_GSXR.jl; TUMFTM T_RW)"}
  diametral_inertia: {value: 0.383, source: "SEL2004 I_rw[1] = I_rw[3] (EoM input_ex_GSXR.jl; TUMFTM T_RW)"}

front_frame:
  caster: {value: 0.4189, source: "SEL2004 caster E = 0.4189 rad (EoM input_ex_GSXR.jl)"}
  steering_axis_point: {value: [1.173, -0.749], source: "SEL2004 steer joint on the main frame p2 (EoM input_ex_GSXR.jl), z sign changed"}
  twist_axis_point: {value: [1.173, -0.749], source: "SEL2004: twist joint at the steer joint p2 (motorcycle-datasets note; EoM input_ex_GSXR.jl)"}
  twist_axis_direction: {value: [0.9135369243014657, -0.406755808732731], source: "SEL2004: twist axis perpendicular to the steering axis, (cos caster, -sin caster), forward-up"}
  upper_fork:
    mass: {value: 9.99, source: "SEL2004 upper fork m_ff_u (EoM input_ex_GSXR.jl)"}
    centre_of_mass: {value: [1.164, -0.77], source: "SEL2004 upper fork centre of mass p3 (EoM input_ex_GSXR.jl), z sign changed"}
    inertia:
      xx: {value: 1.341, source: "SEL2004 I_ff_u[1] (EoM input_ex_GSXR.jl)"}
      yy: {value: 1.548, source: "SEL2004 I_ff_u[2] = 1.548 (EoM input_ex_GSXR.jl; the project note lists 1.584: transcription disagreement, EoM value kept)"}
      zz: {value: 0.4125, source: "SEL2004 I_ff_u[3] (EoM input_ex_GSXR.jl)"}
      xz: {value: 0.0, source: "SEL2004: no product of inertia for the upper fork (EoM input_ex_GSXR.jl)"}
  lower_fork:
    mass: {value: 7.25, source: "SEL2004 lower fork m_ff_l (EoM input_ex_GSXR.jl)"}
    centre_of_mass: {value: [1.365, -0.324], source: "SEL2004 lower fork centre of mass p5 (EoM input_ex_GSXR.jl), z sign changed"}
    inertia:
      xx: {value: 0.1754, source: "engineering estimate: SEL2004 gives no lower-fork inertia; two sliders as slender rods 0.45 m long along the steering axis, 0.10 m either side of the plane, rotated by the caster (I_axis 0.078, I_normal 0.195)"}
      yy: {value: 0.1253, source: "engineering estimate: slender rods 0.45 m, 7.25 kg (m L^2/12 plus 0.003 for calipers and axle)"}
      zz: {value: 0.0969, source: "engineering estimate: as xx, rotated by the caster"}
      xz: {value: -0.0436, source: "engineering estimate: as xx; negative because the fork runs down-forward (integral(x z dm) > 0 in SAE)"}

front_wheel:
  centre: {value: [1.41, -0.282], source: "SEL2004 front wheel centre p6 (EoM input_ex_GSXR.jl; TUMFTM r_FW = 0.282)"}
  mass: {value: 11.9, source: "SEL2004 m_fw (EoM input_ex_GSXR.jl; TUMFTM m_FW)"}
  spin_inertia: {value: 0.484, source: "SEL2004 I_fw[2] (EoM input_ex_GSXR.jl; TUMFTM T_FW)"}
  diametral_inertia: {value: 0.27, source: "SEL2004 I_fw[1] = I_fw[3] (EoM input_ex_GSXR.jl; TUMFTM T_FW)"}

suspension:
  rear_wheel_rate: {value: 17953.0, source: "SEL2004 shock kr = 58570 N/m through the rocker linkage (EoM input_ex_GSXR.jl points p11, p13, p19-p22): virtual rotation of the swing arm about p11 gives shock compression / vertical axle travel = 0.5537 at the static position, so wheel rate = 58570 x 0.5537^2"}
  rear_damping: {value: 3571.0, source: "SEL2004 shock cr = 11650 N s/m (EoM input_ex_GSXR.jl) times the same motion ratio squared 0.5537^2"}
  front_stiffness: {value: 25000.0, source: "SEL2004 fork spring kf = 25000 N/m along the fork (EoM input_ex_GSXR.jl, two legs of kf/2)"}
  front_damping: {value: 2134.0, source: "SEL2004 fork damper cf = 2134 N s/m along the fork (EoM input_ex_GSXR.jl)"}

front_frame_compliance:
  stiffness: {value: 163000.0, source: "TUMFTM Group_Frame.xml tors_Frame = 163000 N m/rad (SEL2004 via TUMFTM; other transcriptions give 100000)"}
  damping: {value: 100.0, source: "TUMFTM Group_Frame.xml tors_Frame damping 100 N m s/rad"}

steering_damper: {value: 6.944, source: "SEL2004 steering damper 6.944 N m s/rad (motorcycle-datasets note, TUMFTM model)"}

tyres:
  rear:
    model: magic_formula
    crown_radius: {value: 0.095, source: "SEL2004 rear crown radius (TUMFTM Group_Rear_wheel.xml rc_RW)"}
    radial_stiffness: {value: 141000.0, source: "SEL2004 ktr (EoM input_ex_GSXR.jl; TUMFTM c_z_RW)"}
    radial_damping: {value: 800.0, source: "TUMFTM Group_Rear_wheel.xml d_z_RW"}
    lateral_relaxation_length: {value: 0.21, source: "engineering estimate: sigma = K_alpha / k_y with K_alpha = 20.3 kN/rad from these coefficients at the static rear load and lateral carcass stiffness k_y = 100 kN/m (lower end of Cossalter's 100-250 kN/m); within the 0.17-0.26 m of SEL2004's linearised tyres"}
    longitudinal_relaxation_length: {value: 0.12, source: "engineering estimate: K_kappa / k_x with K_kappa = pKx1 x load = 35 kN and longitudinal carcass stiffness about 300 kN/m"}
    rolling_resistance: {value: 0.015, source: "engineering estimate: typical motorcycle tyre on asphalt 0.01-0.02"}
    nominal_load: {value: 1600.0, source: "SEL2004 rear F_z0 (motorcycle-datasets note from TUMFTM Data.xlsx; TUMFTM Group_Rear_wheel.xml uses 1305.17)"}
    lateral:
      C: {value: 0.9, source: "SEL2004 rear Cy (TUMFTM Group_Rear_wheel.xml)"}
      mu: {value: 1.3, source: "SEL2004 rear pDy1 (TUMFTM Group_Rear_wheel.xml)"}
      E: {value: -2.2227, source: "SEL2004 rear pEy1 (TUMFTM Group_Rear_wheel.xml)"}
      pKy1: {value: 15.791, source: "SEL2004 rear pKy1 (TUMFTM Group_Rear_wheel.xml)"}
      pKy2: {value: 1.6935, source: "SEL2004 rear pKy2 (TUMFTM Group_Rear_wheel.xml)"}
      C_camber: {value: 0.61397, source: "SEL2004 rear C_gamma, Cga (TUMFTM Group_Rear_wheel.xml)"}
      pKy6: {value: 0.45512, source: "SEL2004 rear pKy6 (TUMFTM Group_Rear_wheel.xml)"}
      E_camber: {value: -19.99, source: "SEL2004 rear E_gamma, Ega (TUMFTM Group_Rear_wheel.xml)"}
    longitudinal:
      C: {value: 1.6064, source: "SEL2004 rear Cx (TUMFTM Group_Rear_wheel.xml)"}
      mu: {value: 1.355, source: "SEL2004 rear pDx1 (TUMFTM Group_Rear_wheel.xml)"}
      E: {value: 0.0263, source: "SEL2004 rear pEx1 (TUMFTM Group_Rear_wheel.xml)"}
      pKx1: {value: 25.94, source: "SEL2004 rear pKx1 (TUMFTM Group_Rear_wheel.xml)"}
    aligning:
      pneumatic_trail: {value: 0.0782, source: "SEL2004 rear qDz1 R0 = 0.26331 x 0.297 m (TUMFTM Group_Rear_wheel.xml; Pacejka 2002 D_t at F_z0, zero camber)"}
      pneumatic_trail_decay: {value: 10.041, source: "SEL2004 rear qBz1 = B_t at F_z0 (TUMFTM Group_Rear_wheel.xml)"}
      camber_twist: {value: 0.1498, source: "SEL2004 rear qDz8 R0 = 0.50453 x 0.297 m (TUMFTM Group_Rear_wheel.xml; Pacejka 2002 residual torque D_r per unit load and camber)"}
  front:
    model: magic_formula
    crown_radius: {value: 0.06, source: "SEL2004 front crown radius (TUMFTM Group_Front_wheel.xml rc_FW)"}
    radial_stiffness: {value: 130000.0, source: "SEL2004 ktf (EoM input_ex_GSXR.jl; TUMFTM c_z_FW)"}
    radial_damping: {value: 800.0, source: "TUMFTM Group_Front_wheel.xml d_z_FW"}
    lateral_relaxation_length: {value: 0.19, source: "engineering estimate: sigma = K_alpha / k_y with K_alpha = 19.2 kN/rad from these coefficients at the static front load and k_y = 100 kN/m; within SEL2004's 0.17-0.26 m"}
    longitudinal_relaxation_length: {value: 0.11, source: "engineering estimate: K_kappa / k_x with K_kappa = pKx1 x load = 28.5 kN and k_x about 250 kN/m"}
    rolling_resistance: {value: 0.015, source: "engineering estimate: typical motorcycle tyre on asphalt 0.01-0.02"}
    nominal_load: {value: 1100.0, source: "SEL2004 front F_z0 (motorcycle-datasets note from TUMFTM Data.xlsx; TUMFTM Group_Front_wheel.xml uses 1139.58)"}
    lateral:
      C: {value: 0.8327, source: "SEL2004 front Cy (TUMFTM Group_Front_wheel.xml)"}
      mu: {value: 1.3, source: "SEL2004 front pDy1 (TUMFTM Group_Front_wheel.xml)"}
      E: {value: -1.2556, source: "SEL2004 front pEy1 (TUMFTM Group_Front_wheel.xml)"}
      pKy1: {value: 22.841, source: "SEL2004 front pKy1 (TUMFTM Group_Front_wheel.xml)"}
      pKy2: {value: 2.1578, source: "SEL2004 front pKy2 (TUMFTM Group_Front_wheel.xml)"}
      C_camber: {value: 0.86765, source: "SEL2004 front C_gamma, Cga (TUMFTM Group_Front_wheel.xml)"}
      pKy6: {value: 0.69677, source: "SEL2004 front pKy6 (TUMFTM Group_Front_wheel.xml)"}
      E_camber: {value: -15.815, source: "SEL2004 front E_gamma, Ega (TUMFTM Group_Front_wheel.xml)"}
    longitudinal:
      C: {value: 1.6064, source: "SEL2004 front Cx (TUMFTM Group_Front_wheel.xml)"}
      mu: {value: 1.381, source: "SEL2004 front pDx1 (TUMFTM Group_Front_wheel.xml)"}
      E: {value: 0.0263, source: "SEL2004 front pEx1 (TUMFTM Group_Front_wheel.xml)"}
      pKx1: {value: 25.94, source: "SEL2004 front pKx1 (TUMFTM Group_Front_wheel.xml)"}
    aligning:
      pneumatic_trail: {value: 0.0558, source: "SEL2004 front qDz1 R0 = 0.19796 x 0.282 m (TUMFTM Group_Front_wheel.xml; Pacejka 2002 D_t at F_z0, zero camber)"}
      pneumatic_trail_decay: {value: 10.486, source: "SEL2004 front qBz1 = B_t at F_z0 (TUMFTM Group_Front_wheel.xml)"}
      camber_twist: {value: 0.1038, source: "SEL2004 front qDz8 R0 = 0.3682 x 0.282 m (TUMFTM Group_Front_wheel.xml; Pacejka 2002 residual torque per unit load and camber)"}

aerodynamics:
  drag_area: {value: 0.312, source: "SEL2004 C_D 0.48 x area 0.65 m^2 (motorcycle-datasets note)"}
  lift_area: {value: 0.0507, source: "SEL2004 C_L 0.078 x area 0.65 m^2 (motorcycle-datasets note)"}
  air_density: {value: 1.2, source: "engineering estimate: air at about 20 C, sea level"}
  centre_of_pressure: {value: [0.6, -0.62], source: "engineering estimate: no public value found; taken near the rider's torso/fairing, close to the vehicle centre of mass height"}

locked: []
