# expect: two_initial.yaml:13:23: bodies[1].initial_velocity
# expect: body 'tower' is in the same joint tree as body 'barge', which already has an initial state
simulation: {dt: 0.01, duration: 10}
bodies:
  - name: barge
    mass: 1000
    inertia: [100, 100, 100]
    initial_displacement: [0, 0, 0.5, 0, 0, 0]
  - name: tower
    mass: 100
    inertia: [10, 10, 10]
    center_of_mass: [0, 0, 20]
    initial_velocity: [0, 0, 0, 0, 1, 0]
joints:
  - {name: tower_base, type: fixed, body1: barge, body2: tower}
