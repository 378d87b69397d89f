# expect: matrix_size.yaml:9:18: bodies[0].hydro.stiffness: expected 6 numbers (diagonal), 36 (row-major) or a 6x6 nested list, got 5 numbers
simulation: {dt: 0.01, duration: 10}
bodies:
  - name: box
    mass: 1000
    inertia: [100, 100, 100]
    hydro:
      # yaw is missing
      stiffness: [0, 0, 1e4, 1e5, 1e5]
