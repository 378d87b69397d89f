# expect: decimation_zero.yaml:7:15: outputs.decimation: must be >= 1, got 0
simulation: {dt: 0.01, duration: 10}
bodies:
  - {name: box, mass: 1000, inertia: [100, 100, 100]}
outputs:
  formats: csv
  decimation: 0
