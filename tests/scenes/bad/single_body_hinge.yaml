# expect: single_body_hinge.yaml:17:11: joints[1].type
# expect: single-body formulation supports only fixed joints and hinges a body spins on (joint 'rotor_shaft' is hinge whose axis
# The rotor is not axisymmetric about the hinge (2e7 and 2.5e7 across it): its spin would
# move the mass distribution, which the composite body cannot follow.
simulation: {dt: 0.01, duration: 10, formulation: single-body}
bodies:
  - {name: barge, mass: 1.0e6, inertia: [1e8, 1e8, 1e8]}
  - {name: nacelle, mass: 2.4e5, inertia: [1e6, 1e6, 1e6], center_of_mass: [0, 0, 90]}
  - {name: rotor, mass: 1.1e5, inertia: [3.8e7, 2e7, 2.5e7], center_of_mass: [-5, 0, 90]}
joints:
  - name: yaw_bearing
    type: fixed
    body1: barge
    body2: nacelle
  - name: rotor_shaft
    axis: [1, 0, 0]
    type: hinge
    body1: nacelle
    body2: rotor
    anchor: [-5, 0, 90]
