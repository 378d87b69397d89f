# The box of box_heave.yaml with a NEGATIVE heave stiffness: an unstable
# system, used to check that a numerical failure ends the run cleanly.
#   growth rate  r = sqrt(|C33| / (m + A33)) = sqrt(1e6 / 8.425e5) = 1.09 1/s
#   (linear damping 5e4 N s/m lowers it by only ~3 %),
# so from 0.5 m the heave velocity passes 1.8e308 (double overflow) after
# about ln(3.6e308) / r = 650 s: well inside the 5000 s duration.
# `hydrode run` must exit 2, name the time and the body 'box', and leave an
# .out file holding every row from t = 0 up to the failing step.
name: unstable_negative_stiffness
title: "Box with negative heave stiffness (diverges; numerical-failure test)"

simulation:
  dt: 0.05
  duration: 5000
  formulation: multibody

environment:
  rho: 1025
  g: 9.80665
  water_depth: 200

bodies:
  - name: box
    mass: 5.125e5
    center_of_mass: [0, 0, 0]
    inertia: [8.541667e6, 8.541667e6, 8.541667e6]
    initial_displacement: [0, 0, 0.5, 0, 0, 0]
    hydro:
      reference_point: [0, 0, 0]
      stiffness: [0, 0, -1.0e6, 7.120108e6, 7.120108e6, 0]
      added_mass: [2.0e5, 2.0e5, 3.3e5, 1.0e6, 1.0e6, 0]
      linear_damping: [1.0e4, 1.0e4, 5.0e4, 1.0e6, 1.0e6, 1.0e5]
      constant_force: [0, 0, 5.025908e6, 0, 0, 0]

outputs:
  formats: [out]
  decimation: 1
