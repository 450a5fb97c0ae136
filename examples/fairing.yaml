# Payload fairing jettison: two fairing halves turn outward about hinges at their aft ends,
# pushed by a small thruster on each, and fly free once they have turned 30 deg (issue 15;
# hinge plugin, docs/constraints.md). The question is the clearance of the halves against
# the payload while they turn and after they leave.
#
# Set-up (chosen for the example, not from a vehicle):
#   stage: the upper stage with the payload, 3000 kg, one body; its geometry is the payload
#     envelope, a cylinder of radius 1.0 m, 4 m long, centred on the stage CG.
#   fairing_p, fairing_m: the halves (+y and -y side), 300 kg each, modelled as flat plates
#     4.8 m x 0.05 m x 2.0 m (a box: the clearance code needs convex parts, and a half shell
#     is not convex; the plate is the inner face of the shell, which is what can touch the
#     payload). Their CGs sit 1.25 m off the axis, so the inner face is 0.225 m from the
#     payload at t = 0. Plate inertia about its CG: Ix = m (ly^2 + lz^2) / 12 = 100,
#     Iy = m (lx^2 + lz^2) / 12 = 676, Iz = m (lx^2 + ly^2) / 12 = 576 kg m^2.
#   Hinges at the aft edge of each plate, 2.4 m behind its CG, axis along z: +z for the +y
#     half and -z for the -y half, so a positive hinge angle is always outward. About the
#     hinge line a half has J = Iz + m 2.4^2 = 2304 kg m^2.
#   Thrusters: one per half, 2 m forward of its CG (4.4 m from the hinge), thrusting
#     outward (cant 90 deg in the radial plane at azimuth 0 / 180 deg), 300 N s over 0.2 s
#     (1500 N): the moment 6600 N m gives theta'' = 2.9 rad/s^2, so theta' = 0.57 rad/s and
#     theta = 0.06 rad at burn-out; coasting, the 30 deg release comes near t = 1 s.
#   Vacuum: jettison happens above ~110 km, beyond the 86 km of the atmosphere model, where
#     the free-molecular loads are negligible; no gravity (it acts alike on all bodies).
# Expected: the stage recoils slightly (it takes the hinge loads), the halves leave at about
# 0.57 rad/s with their CGs moving outward at ~1.4 m/s; the minimum clearance is the initial
# 0.225 m (the halves only move away), which the requirements check with margin, one per
# half (`pair:`: each half's own clearance to the payload, history clearance.stage-fairing_p
# and clearance.stage-fairing_m; clearance.fairing_p-fairing_m is the halves' distance to
# each other). relative: both halves (rel.* is stage-fairing_p, rel.stage-fairing_m.* the
# other), so the symmetry of the jettison shows in the outputs.
name: fairing
description: "Two fairing halves rotating about aft hinges, released at 30 deg, clear of the payload"
time: {end: 3 s, output_step: 5 ms}
integrator: {plugin: dopri5, rtol: 1e-9, atol: 1e-11}

bodies:
  - name: stage
    mass: 3000 kg
    inertia: {Ix: 1500 kg m^2, Iy: 6000 kg m^2, Iz: 6000 kg m^2, Ixy: 0, Ixz: 0, Iyz: 0}
    initial: {position: [0, 0, 0], velocity: [0, 0, 0], euler: [0, 0, 0], rate: [0, 0, 0]}
    geometry:
      - {name: payload, shape: cylinder, radius: 1.0 m, length: 4 m, position: [0, 0, 0]}
  - name: fairing_p
    mass: 300 kg
    inertia: {Ix: 100 kg m^2, Iy: 676 kg m^2, Iz: 576 kg m^2, Ixy: 0, Ixz: 0, Iyz: 0}
    initial: {position: [0, 1.25 m, 0], velocity: [0, 0, 0], euler: [0, 0, 0], rate: [0, 0, 0]}
    geometry:
      - {name: shell, shape: box, size: [4.8 m, 0.05 m, 2.0 m], position: [0, 0, 0]}
  - name: fairing_m
    mass: 300 kg
    inertia: {Ix: 100 kg m^2, Iy: 676 kg m^2, Iz: 576 kg m^2, Ixy: 0, Ixz: 0, Iyz: 0}
    initial: {position: [0, -1.25 m, 0], velocity: [0, 0, 0], euler: [0, 0, 0], rate: [0, 0, 0]}
    geometry:
      - {name: shell, shape: box, size: [4.8 m, 0.05 m, 2.0 m], position: [0, 0, 0]}

relative: [[stage, fairing_p], [stage, fairing_m]]

mechanisms:
  - plugin: solid_rocket
    name: thruster_p
    body: fairing_p
    impulse: 300 N s
    t0: 0 s
    t1: 0.01 s
    t2: 0.2 s
    t3: 0.21 s
    station: 2 m
    azimuth: 0 deg
    cant: 90 deg
    cant_plane: radial
  - plugin: solid_rocket
    name: thruster_m
    body: fairing_m
    impulse: 300 N s
    t0: 0 s
    t1: 0.01 s
    t2: 0.2 s
    t3: 0.21 s
    station: 2 m
    azimuth: 180 deg
    cant: 90 deg
    cant_plane: radial
  - plugin: hinge
    name: hinge_p
    body_a: stage
    body_b: fairing_p
    point_a: [-2.4 m, 1.25 m, 0]
    point_b: [-2.4 m, 0, 0]
    axis: [0, 0, 1]
    angle_limit: 30 deg
  - plugin: hinge
    name: hinge_m
    body_a: stage
    body_b: fairing_m
    point_a: [-2.4 m, -1.25 m, 0]
    point_b: [-2.4 m, 0, 0]
    axis: [0, 0, -1]
    angle_limit: 30 deg

requirements:
  - {name: clearance_p, min_clearance: 10 cm, pair: [stage, fairing_p]}
  - {name: clearance_m, min_clearance: 10 cm, pair: [stage, fairing_m]}
