# expect: inertia_not_symmetric.yaml:6:14: bodies[0].inertia: not symmetric positive definite
simulation: {dt: 0.01, duration: 10}
bodies:
  - name: box
    mass: 1000
    inertia: [[100, 5, 0],
              [0, 100, 0],
              [0, 0, 100]]
