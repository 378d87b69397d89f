# expect: dt_zero.yaml:4:7: simulation.dt: must be > 0, got 0
simulation:
  duration: 10
  dt: 0
bodies:
  - {name: box, mass: 1000, inertia: [100, 100, 100]}
