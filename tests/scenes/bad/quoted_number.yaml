# expect: quoted_number.yaml:7:11: bodies[0].mass: expected a number, got '1000'
# expect: quoted, so a string
simulation: {dt: 0.01, duration: 10}
bodies:
  - name: box
    inertia: [100, 100, 100]
    mass: "1000"
