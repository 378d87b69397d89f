# expect: wrong_type.yaml:4:7: simulation.dt: expected a number, got 'abc'
simulation:
  duration: 10
  dt: abc
bodies:
  - {name: box, mass: 1000, inertia: [100, 100, 100]}
