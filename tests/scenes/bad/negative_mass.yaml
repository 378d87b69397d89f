# expect: negative_mass.yaml:6:11: bodies[0].mass
# expect: must be > 0, got -5
simulation: {dt: 0.01, duration: 10}
bodies:
  - name: box
    mass: -5
    inertia: [1, 1, 1]
