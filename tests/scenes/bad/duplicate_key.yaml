# expect: duplicate_key.yaml:5:3: simulation.dt: duplicate key (first given at line 3)
simulation:
  dt: 0.01
  duration: 10
  dt: 0.02
bodies:
  - {name: box, mass: 1000, inertia: [100, 100, 100]}
