# Rare re-contact (issue 17, docs/rare_events.md): the spent lower stage's engine tail-off
# catches up with the upper stage and closes the gap below the 10 cm clearance requirement in
# about one run in a thousand. The set-up of recontact.yaml, with a 0.3 m initial axial gap
# and the separation speed and the tail-off dispersed:
#   gap(t) = 0.3 + v0 t - (f0 / m1) (tau t - tau^2 (1 - exp(-t / tau)))   (no rotation)
# Once the relative speed turns negative the gap only shrinks, so for most runs the minimum
# clearance of the 2 s run is at its end: m1 = 2000 kg, tau = 0.5 s, f0 = 1500 N make the
# lower stage gain 0.566 m by t = 2 s, so the nominal gap at 2 s is 0.3 + 2 v0 - 0.566 =
# 0.234 m for v0 = 0.25 m/s. The margin, minimum clearance - 10 cm, is about linear in v0
# (sd 0.017 m/s) and f0 (sd 5 %): reliability index near 3, P of order 1e-3. The clearance
# limit makes the margin continuous where it crosses zero; contact mode stop ends a run at
# contact (its margin is then -10 cm, flat, but well inside the failure domain). The limit
# sits well above contact because a run whose clearance closes to ~0 costs ~20 times more
# (the exact clearance of the rim against the face near touch, 0.5 s instead of 0.02 s),
# which would make the 1e5-run plain campaign of the benchmark unaffordable.
name: rare_recontact
description: "Tail-off catch-up tuned to a clearance failure probability near 1e-3: subset simulation, FORM, importance sampling and a plain campaign agree"
time: {end: 2 s, output_step: 50 ms}
integrator: {plugin: dopri5, rtol: 1e-7, atol: 1e-9}

bodies:
  - name: lower
    mass: {nominal: 2000 kg, tol: 30 kg}
    inertia: {Ix: 2500 kg m^2, Iy: 25000 kg m^2, Iz: 25000 kg m^2, Ixy: 0, Ixz: 0, Iyz: 0}
    initial: {position: [0, 0, 0], velocity: [0, 0, 0], euler: [0, 0, 0], rate: [0, 0, 0]}
    geometry:
      - {name: skirt, shape: tube, inner_radius: 0.6 m, outer_radius: 0.62 m, length: 1 m,
         position: [2.0 m, 0, 0]}
  - name: upper
    mass: {nominal: 500 kg, tol: 7.5 kg}
    inertia: {Ix: 50 kg m^2, Iy: 200 kg m^2, Iz: 200 kg m^2, Ixy: 0, Ixz: 0, Iyz: 0}
    initial:
      position: [3.3 m, 0, 0]
      velocity: [{nominal: 0.25 m/s, tol: 0.05 m/s}, 0, 0]
      euler: [0, 0, 0]
      rate: [0, {nominal: 0, tol: 0.006 rad/s}, 0]
    geometry:
      # the aft face (at the upper CG - 0.5 m) meets the skirt's front rim (radii 0.6 to
      # 0.61 m); no nozzle: it stays 0.15 m inside the skirt and would only set a constant
      # minimum clearance above the axial gap
      - {name: body, shape: cylinder, radius: 0.61 m, length: 2 m, position: [0.5 m, 0, 0]}

relative: [lower, upper]

forces:
  - plugin: residual_thrust
    name: tailoff
    body: lower
    model: exponential
    f0: {nominal: 1500 N, tol: 15 %}
    tau: {nominal: 0.5 s, tol: 0.03 s}

contact: {mode: stop}   # a run ends at contact: its margin is then -10 cm (min clearance 0)

requirements:
  - {name: clearance, min_clearance: 10 cm}
monte_carlo: {runs: 1000, seed: 17}
