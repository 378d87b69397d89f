# expect: unknown_fixed_joints.yaml:3:51: simulation.fixed_joints
# expect: unknown fixed_joints 'glue' (expected weld or constraint)
simulation: {dt: 0.01, duration: 1, fixed_joints: glue}
bodies:
  - {name: a, mass: 1, inertia: [1, 1, 1]}
