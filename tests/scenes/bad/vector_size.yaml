# expect: vector_size.yaml:6:21: bodies[0].center_of_mass: expected a list of 3 numbers, got 2 numbers
simulation: {dt: 0.01, duration: 10}
bodies:
  - name: box
    mass: 1000
    center_of_mass: [0, -1]
    inertia: [100, 100, 100]
