# expect: unknown_platform.yaml:5:13: simulation.platform: no body named 'bargee'
simulation:
  dt: 0.01
  duration: 10
  platform: bargee
bodies:
  - {name: barge, mass: 1000, inertia: [100, 100, 100]}
