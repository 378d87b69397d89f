# expect: boolean_number.yaml:6:12: environment.rho: expected a number, got 'true'
simulation: {dt: 0.01, duration: 10}
bodies:
  - {name: box, mass: 1000, inertia: [100, 100, 100]}
environment:
  rho:     true
