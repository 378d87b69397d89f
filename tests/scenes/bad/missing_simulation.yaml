# expect: missing_simulation.yaml:3:1: (top level): missing required key 'simulation'
# the scene has no simulation block
bodies:
  - {name: box, mass: 1000, inertia: [100, 100, 100]}
