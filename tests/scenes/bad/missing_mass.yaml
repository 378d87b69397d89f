# expect: missing_mass.yaml:8:5: bodies[1]: missing required key 'mass'
simulation: {dt: 0.01, duration: 10}
bodies:
  - name: barge
    mass: 1000
    inertia: [100, 100, 100]
  # the tower forgot its mass
  - name: tower
    inertia: [100, 100, 100]
