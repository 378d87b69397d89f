# expect: unknown_joint_type.yaml:9:11: joints[0].type: unknown joint type 'ball'
# expect: (expected fixed, hinge or slider)
simulation: {dt: 0.01, duration: 10}
bodies:
  - {name: barge, mass: 1000, inertia: [100, 100, 100]}
  - {name: tower, mass: 100, inertia: [10, 10, 10]}
joints:
  - name: tower_base
    type: ball
    body1: barge
    body2: tower
