# expect: duplicate_body.yaml:10:11: bodies[1].name: duplicate body name 'barge' (also bodies[0])
simulation: {dt: 0.01, duration: 10}
bodies:
  - name: barge
    mass: 1000
    inertia: [100, 100, 100]
  # copied from the first body and not renamed
  - mass: 1000
    inertia: [100, 100, 100]
    name: barge
