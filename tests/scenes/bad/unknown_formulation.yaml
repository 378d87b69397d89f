# expect: unknown_formulation.yaml:5:16: simulation.formulation: unknown formulation 'singlebody'
# expect: (expected multibody or single-body)
simulation:
  dt: 0.01
  formulation: singlebody
  duration: 10
bodies:
  - {name: box, mass: 1000, inertia: [100, 100, 100]}
