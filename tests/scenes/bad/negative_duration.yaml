# expect: negative_duration.yaml:4:13: simulation.duration: must be >= 0, got -1
simulation:
  dt: 0.01
  duration: -1
bodies:
  - {name: box, mass: 1000, inertia: [100, 100, 100]}
