# Four pneumatic pistons separate two stages at rest (the gas_spring example plugin).
#
# Each piston: charge pressure p0 = 20 bar, area A = 20 cm^2, gas volume V0 = 0.2 L, stroke
# L = 10 cm, nitrogen (gamma 1.4). Initial force p0 A = 4000 N per piston; at the end of the
# stroke the volume has doubled and the force is 4000 x 0.5^1.4 = 1516 N. Work per piston
#   W = p0 V0 / (gamma - 1) (1 - (V0 / (V0 + A L))^(gamma - 1)) = 1000 J x (1 - 0.5^0.4) = 242.1 J,
# so with mu = 2000 x 500 / 2500 = 400 kg the stages part at sqrt(2 x 4 x 242.1 / 400) = 2.200 m/s.
# Run it with the plugin's build folder on the plugin path:
#   STAGESEP_PLUGIN_PATH=$PWD/build stagesep run gas_spring.yaml -o out
name: gas_spring
description: "four pneumatic pistons, 20 bar, 0.2 L, 10 cm stroke, between two stages at rest"
time: {end: 0.5 s, output_step: 1 ms}
integrator: {plugin: dopri5, rtol: 1e-10, atol: 1e-12}
bodies:
  - name: lower
    mass: 2000 kg
    inertia: {Ix: 2500 kg m^2, Iy: 25000 kg m^2, Iz: 25000 kg m^2, Ixy: 0, Ixz: 0, Iyz: 0}
    initial: {position: [0, 0, 0], velocity: [0, 0, 0], euler: [0, 0, 0], rate: [0, 0, 0]}
  - name: upper
    mass: 500 kg
    inertia: {Ix: 50 kg m^2, Iy: 200 kg m^2, Iz: 200 kg m^2, Ixy: 0, Ixz: 0, Iyz: 0}
    initial: {position: [3 m, 0, 0], velocity: [0, 0, 0], euler: [0, 0, 0], rate: [0, 0, 0]}
relative: [lower, upper]
mechanisms:
  - plugin: gas_spring
    name: pistons
    count: 4
    body_a: lower
    body_b: upper
    pressure: 20 bar
    area: 20 cm^2
    volume: 0.2 L
    stroke: 10 cm
    radius: 0.5 m
    azimuth: 45 deg
    x_a: 2.5 m
    x_b: -0.5 m
