# Strap-on booster separation in the atmosphere (issue 15): a core stage with two spent
# boosters at Mach 3, 42 km. The forward attachments are cut at t = 0; each booster then
# hangs on its aft ball joint (the thrust pin), swings outward about it under the nose
# separation rocket until the joint releases, then flies free under the separation rockets
# and aerodynamic loads that include the core's interference (proximity increments).
# All numbers are chosen for the example (no vehicle's data); the reasoning:
#
# Bodies (E: the core's axes at t = 0, x forward along the flight path, z in the vertical
#   plane towards the ground; E moves with the vehicle's air speed, see aero below):
#   core 20 t (the core stage still burning is not modelled: the example isolates the
#     separation), cylinder radius 1.5 m, 20 m long; Ix = m r^2 / 2 = 2.25e4,
#     Iy = Iz = m (3 r^2 + L^2) / 12 = 6.8e5 kg m^2.
#   booster_1 / booster_2: 3 t spent boosters, radius 0.6 m, 12 m long, CG 2 m aft of the
#     core's and 2.2 m off its axis on +y / -y (0.1 m gap between the skins);
#     Ix = 540, Iy = Iz = 3.63e4 kg m^2.
# Joints: aft ball joints 5 m behind each booster CG, on the core's skin (point on the core
#   at y = +-1.5 m, on the booster at y = -+0.7 m from its CG: the same place at t = 0),
#   released at 100 ms, when the booster has swung out a little. (Two ball joints on one
#   pair hold the rotations across the line through them twice: the constraint solver drops
#   the dependent row and solves the rest, docs/constraints.md; the forward attachment here
#   is taken as cut at t = 0 so that the booster swings out about the aft one.)
# Separation rockets: on each booster one near the nose (station +5 m) and one near the
#   tail (-5 m), thrusting straight outward (cant 90 deg in the radial plane; azimuth 0 on
#   booster_1 = its +y, 180 deg on booster_2 = its -y), 4000 N s over 0.5 s (8 kN each):
#   16 kN on 3 t is 5.3 m/s^2, about 2.7 m/s outward at burn-out. Fired at 5 ms.
# Aero (docs/aerodynamics.md): Mach 3 at 42 km (US 1976: a = 320.7 m/s, rho = 3.0e-3 kg/m^3)
#   is V = 965 m/s and q = 1.39 kPa (1.14 kPa at 1.5 s: the vehicle climbs 1.2 km meanwhile). E moves at `velocity` = [965 m/s, 0, 0] through still
#   air; the flight-path angle is 60 deg, so up = [sin 60, 0, -cos 60]. Core: CA = 0.5 on
#   its 7.07 m^2 section. Boosters: a Mach-alpha-beta table (strapon_booster_aero.csv,
#   slender-body CN, stable Cm) and interference increments in the core's position
#   relative to the booster (strapon_proximity.csv: a side force away from the core,
#   0.3 when attached, 0.1 at 4 m, 0 beyond 8 m). clamp: true holds the tables' edges:
#   beyond 8 m the interference is 0 anyway, and the boosters stay within +-30 deg.
#   The boosters' drag per mass (0.45 x 1.131 / 3000) is 3.3 times the core's, so they
#   also fall back along the core as they leave: the usual strap-on geometry.
# Gravity: uniform, -9.81 m/s^2 along up; it moves all bodies alike (no relative effect)
#   but keeps the flight condition honest over the run.
# Requirements: each booster's own clearance to the core (`pair:`, history columns
#   clearance.core-booster_1 and clearance.core-booster_2) stays above 5 cm; the boosters
#   are on opposite sides of the core and cannot touch each other (contact.never_touch: that
#   pair costs nothing and has no column); the boosters' tip-off rates stay below 30 deg/s.
#   relative: both booster-core pairs (rel.* is core-booster_1, rel.core-booster_2.* the other).
# Monte Carlo: rocket impulse per motor (2 % at 3 sigma), their ignition delay (2 ms),
#   the boosters' mass (1 %) and aerodynamic coefficients (10 %, independent per booster).
# Measured (nominal, dopri5 rtol 1e-9, 2026-12-19): the minimum clearance is 9.7 cm at
#   0.105 s, just after the aft release: the booster's aft end, 1 m behind the pivot,
#   swings inward while the nose swings out; at 1.5 s the boosters are 5.8 m from the core
#   (CG distance), moving apart at 2.7 m/s, max tip-off 3.9 deg/s; both sides alike (the
#   set-up is mirror-symmetric, so any difference would be a bug).
name: strapon
description: "Two strap-on boosters leave the core at Mach 3, 42 km: ball joints, separation rockets, aero with interference"
time: {end: 1.5 s, output_step: 5 ms}
integrator: {plugin: dopri5, rtol: 1e-9, atol: 1e-11}

bodies:
  - name: core
    mass: 20000 kg
    inertia: {Ix: 2.25e4 kg m^2, Iy: 6.8e5 kg m^2, Iz: 6.8e5 kg m^2, Ixy: 0, Ixz: 0, Iyz: 0}
    initial: {position: [0, 0, 0], velocity: [0, 0, 0], euler: [0, 0, 0], rate: [0, 0, 0]}
    geometry:
      - {name: tank, shape: cylinder, radius: 1.5 m, length: 20 m, position: [0, 0, 0]}
  - name: booster_1
    mass: {nominal: 3000 kg, tol: 30 kg}
    inertia: {Ix: 540 kg m^2, Iy: 3.63e4 kg m^2, Iz: 3.63e4 kg m^2, Ixy: 0, Ixz: 0, Iyz: 0}
    initial: {position: [-2 m, 2.2 m, 0], velocity: [0, 0, 0], euler: [0, 0, 0], rate: [0, 0, 0]}
    geometry:
      - {name: case, shape: cylinder, radius: 0.6 m, length: 12 m, position: [0, 0, 0]}
  - name: booster_2
    mass: {nominal: 3000 kg, tol: 30 kg}
    inertia: {Ix: 540 kg m^2, Iy: 3.63e4 kg m^2, Iz: 3.63e4 kg m^2, Ixy: 0, Ixz: 0, Iyz: 0}
    initial: {position: [-2 m, -2.2 m, 0], velocity: [0, 0, 0], euler: [0, 0, 0], rate: [0, 0, 0]}
    geometry:
      - {name: case, shape: cylinder, radius: 0.6 m, length: 12 m, position: [0, 0, 0]}

relative: [[core, booster_1], [core, booster_2]]
contact: {never_touch: [[booster_1, booster_2]]}

mechanisms:
  - plugin: ball_joint
    name: aft_1
    body_a: core
    body_b: booster_1
    point_a: [-7 m, 1.5 m, 0]
    point_b: [-5 m, -0.7 m, 0]
    t_release: 100 ms
  - plugin: ball_joint
    name: aft_2
    body_a: core
    body_b: booster_2
    point_a: [-7 m, -1.5 m, 0]
    point_b: [-5 m, 0.7 m, 0]
    t_release: 100 ms
  - plugin: solid_rocket
    name: sep_1
    count: 2
    body: booster_1
    impulse: {nominal: 4000 N s, tol: 2 %}
    t0: 5 ms
    t1: 15 ms
    t2: 495 ms
    t3: 505 ms
    delay: {nominal: 0 ms, tol: 2 ms}
    station: [5 m, -5 m]
    radius: 0 m
    azimuth: [0 deg, 0 deg]
    cant: 90 deg
    cant_plane: radial
    direction: forward
  - plugin: solid_rocket
    name: sep_2
    count: 2
    body: booster_2
    impulse: {nominal: 4000 N s, tol: 2 %}
    t0: 5 ms
    t1: 15 ms
    t2: 495 ms
    t3: 505 ms
    delay: {nominal: 0 ms, tol: 2 ms}
    station: [5 m, -5 m]
    radius: 0 m
    azimuth: [180 deg, 180 deg]
    cant: 90 deg
    cant_plane: radial
    direction: forward

forces:
  - plugin: gravity
    name: gravity
    g: [-8.4957 m/s^2, 0, 4.905 m/s^2]
  - plugin: aero
    name: aero_core
    body: core
    ref_area: 7.0686 m^2
    ref_length: 3 m
    c_axial: 0.5
    altitude: 42 km
    up: [0.8660254, 0, -0.5]
    velocity: [965 m/s, 0, 0]
  - plugin: aero
    name: aero_1
    body: booster_1
    ref_area: 1.131 m^2
    ref_length: 1.2 m
    coefficients: {file: strapon_booster_aero.csv}
    coefficient_scale: {nominal: 1, tol: 10 %}
    clamp: true
    altitude: 42 km
    up: [0.8660254, 0, -0.5]
    velocity: [965 m/s, 0, 0]
    proximity_body: core
    proximity_increments: {file: strapon_proximity.csv}
  - plugin: aero
    name: aero_2
    body: booster_2
    ref_area: 1.131 m^2
    ref_length: 1.2 m
    coefficients: {file: strapon_booster_aero.csv}
    coefficient_scale: {nominal: 1, tol: 10 %}
    clamp: true
    altitude: 42 km
    up: [0.8660254, 0, -0.5]
    velocity: [965 m/s, 0, 0]
    proximity_body: core
    proximity_increments: {file: strapon_proximity.csv}

requirements:
  - {name: clearance_1, min_clearance: 5 cm, pair: [core, booster_1]}
  - {name: clearance_2, min_clearance: 5 cm, pair: [core, booster_2]}
  - {name: tipoff_1, max_tipoff_rate: 30 deg/s, body: booster_1}
  - {name: tipoff_2, max_tipoff_rate: 30 deg/s, body: booster_2}

monte_carlo: {runs: 200, seed: 15, sampling: mc, run_timeout: 60 s}
