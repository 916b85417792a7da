# Test vehicle for the generator's generality: the seed micro-AUV with a centre of
# buoyancy above the centre of mass (restoring moments in roll and pitch) and a fourth horizontal
# thruster replaced by a tilted one, plus non-zero linear damping on every axis.
# The values are made up for the tests; they are not a real vehicle.
schema: remora-vehicle/1
name: tilted_auv
description: test vehicle — non-zero r_B, seven thrusters, one tilted out of the body planes

rigid_body:
  mass: {value: 3.1, unit: kg, source: "test value"}
  inertia:
    xx: {value: 0.011, unit: kg m^2, source: "test value"}
    yy: {value: 0.034, unit: kg m^2, source: "test value"}
    zz: {value: 0.029, unit: kg m^2, source: "test value"}

added_mass:
  x: {value: 0.7, unit: kg, source: "test value"}
  y: {value: 2.9, unit: kg, source: "test value"}
  z: {value: 3.3, unit: kg, source: "test value"}

added_inertia:
  xx: {value: 0.004, unit: kg m^2, source: "test value"}
  yy: {value: 0.021, unit: kg m^2, source: "test value"}
  zz: {value: 0.017, unit: kg m^2, source: "test value"}

hydrostatics:
  rho:    {value: 1025, unit: kg/m^3, source: "sea water"}
  g:      {value: 9.81, unit: m/s^2,  source: "standard"}
  volume: {value: 3.0e-3, unit: m^3,  source: "test value"}
  center_of_buoyancy: {value: [0.004, -0.002, -0.015], unit: m, source: "test value: above the CM"}

damping:
  linear:
    surge: {value: 0.5,  unit: N s/m, source: "test value"}
    sway:  {value: 0.8,  unit: N s/m, source: "test value"}
    heave: {value: 0.9,  unit: N s/m, source: "test value"}
    roll:  {value: 0.02, unit: N m s, source: "test value"}
    pitch: {value: 0.03, unit: N m s, source: "test value"}
    yaw:   {value: 0.01, unit: N m s, source: "test value"}
  quadratic:
    surge: {value: 6.0,  unit: N s^2/m^2, source: "test value"}
    sway:  {value: 12.0, unit: N s^2/m^2, source: "test value"}
    heave: {value: 20.0, unit: N s^2/m^2, source: "test value"}
    roll:  {value: 0.05, unit: N m s^2,   source: "test value"}
    pitch: {value: 0.08, unit: N m s^2,   source: "test value"}
    yaw:   {value: 0.06, unit: N m s^2,   source: "test value"}

thrusters:
  - name: port
    position:  {value: [0.05, 0.13, 0.01], unit: m, source: "test value"}
    direction: {azimuth_deg: -35, dip_deg: 0, source: "test value"}
  - name: starboard
    position:  {value: [0.05, -0.13, 0.01], unit: m, source: "test value"}
    direction: {azimuth_deg: 35, dip_deg: 0, source: "test value"}
  - name: lateral
    position:  {value: [-0.27, 0, 0], unit: m, source: "test value"}
    direction: {azimuth_deg: 90, dip_deg: 0, source: "test value"}
  - name: tilted
    position:  {value: [-0.12, 0.04, 0.06], unit: m, source: "test value"}
    direction: {azimuth_deg: 30, dip_deg: 45, source: "test value: tilted out of both body planes"}
  - name: vert_fwd_port
    position:  {value: [0.03, 0.1, 0], unit: m, source: "test value"}
    direction: {value: [0, 0, 1], source: "vertical"}
  - name: vert_fwd_stbd
    position:  {value: [0.03, -0.1, 0], unit: m, source: "test value"}
    direction: {value: [0, 0, 1], source: "vertical"}
  - name: vert_aft
    position:  {value: [-0.19, 0, 0.02], unit: m, source: "test value"}
    direction: {value: [0.1, 0, 1], source: "vertical, slightly canted (normalised when read)"}
