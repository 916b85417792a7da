# An example vehicle for the consumer example (examples/consumer): NOT a real vehicle. Every value
# is an EXAMPLE VALUE, made up for the example; the schema is the seed vehicle's
# (generator/vehicles/micro_auv.yaml, installed in share/remora/vehicles/), with a heavier hull
# and a 7th thruster (a second, axial surge thruster at the stern), so S is 6×7.
# Frames: body x forward, y right, z down, origin at the centre of mass.
schema: remora-vehicle/1
name: my_rov
description: example 4 kg ROV, 3 vectored horizontal, 1 axial and 3 vertical thrusters (example values)

rigid_body:
  mass: {value: 4.0, unit: kg, source: "example value"}
  inertia:
    xx: {value: 0.008, unit: kg m^2, source: "example value"}
    yy: {value: 0.035, unit: kg m^2, source: "example value"}
    zz: {value: 0.030, unit: kg m^2, source: "example value"}

added_mass:
  x: {value: 1.4, unit: kg, source: "example value (0.35 × mass)"}
  y: {value: 4.0, unit: kg, source: "example value (1 × mass)"}
  z: {value: 4.6, unit: kg, source: "example value (1.15 × mass)"}

added_inertia:
  xx: {value: 0.0028, unit: kg m^2, source: "example value (0.35 × J_xx)"}
  yy: {value: 0.035,  unit: kg m^2, source: "example value (1 × J_yy)"}
  zz: {value: 0.0345, unit: kg m^2, source: "example value (1.15 × J_zz)"}

hydrostatics:
  rho:    {value: 1025,   unit: kg/m^3, source: "example value (sea water)"}
  g:      {value: 9.81,   unit: m/s^2,  source: "example value"}
  volume: {value: 3.95e-3, unit: m^3,   source: "example value (slightly buoyant: rho V = 4.05 kg)"}
  center_of_buoyancy: {value: [0, 0, 0], unit: m, source: "example value"}

damping:
  linear:
    surge: {value: 0.1,  unit: N s/m,   source: "example value"}
    sway:  {value: 0.1,  unit: N s/m,   source: "example value"}
    heave: {value: 0.1,  unit: N s/m,   source: "example value"}
    roll:  {value: 0.01, unit: N m s,   source: "example value"}
    pitch: {value: 0.01, unit: N m s,   source: "example value"}
    yaw:   {value: 0.01, unit: N m s,   source: "example value"}
  quadratic:
    surge: {value: 8.0,  unit: N s^2/m^2, source: "example value"}
    sway:  {value: 15.0, unit: N s^2/m^2, source: "example value"}
    heave: {value: 25.0, unit: N s^2/m^2, source: "example value"}
    roll:  {value: 6.0,  unit: N m s^2,   source: "example value"}
    pitch: {value: 12.0, unit: N m s^2,   source: "example value"}
    yaw:   {value: 20.0, unit: N m s^2,   source: "example value"}

# tau = [F_s1 F_s2 F_s3 F_s4 F_d1 F_d2 F_d3] in newtons, in this order.
thrusters:
  - name: s1
    position:  {value: [0.08, 0.15, 0], unit: m, source: "example value"}
    direction: {azimuth_deg: -40, dip_deg: 0, source: "example value"}
  - name: s2
    position:  {value: [0.08, -0.15, 0], unit: m, source: "example value"}
    direction: {azimuth_deg: 40, dip_deg: 0, source: "example value"}
  - name: s3
    position:  {value: [-0.30, 0, 0], unit: m, source: "example value"}
    direction: {azimuth_deg: 90, dip_deg: 0, source: "example value"}
  - name: s4
    position:  {value: [-0.32, 0, 0.02], unit: m, source: "example value: the 7th thruster, axial, at the stern"}
    direction: {azimuth_deg: 0, dip_deg: 0, source: "example value: pushes forward"}
  - name: d1
    position:  {value: [0.05, 0.12, 0], unit: m, source: "example value"}
    direction: {value: [0, 0, 1], source: "example value: vertical, body +z"}
  - name: d2
    position:  {value: [0.05, -0.12, 0], unit: m, source: "example value"}
    direction: {value: [0, 0, 1], source: "example value: vertical, body +z"}
  - name: d3
    position:  {value: [-0.22, 0, 0], unit: m, source: "example value"}
    direction: {value: [0, 0, 1], source: "example value: vertical, body +z"}
