# expect: joint_missing_body.yaml:12:12: joints[0].body2: no body named 'towr'
simulation: {dt: 0.01, duration: 10}
bodies:
  - {name: barge, mass: 1000, inertia: [100, 100, 100]}
  - {name: tower, mass: 100, inertia: [10, 10, 10]}
joints:
  - name: tower_base
    type: fixed
    body1: barge
    # typo
    anchor: [0, 0, 10]
    body2: towr
