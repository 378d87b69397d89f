# A 10 x 10 x 10 m box floating freely, half submerged (draft 5 m), released
# from 0.5 m above equilibrium: a heave decay test with hand-checkable numbers.
#   mass     = rho * V_sub = 1025 * 10*10*5          = 5.125e5 kg
#   inertia  = m (a^2 + a^2) / 12 = 5.125e5 * 200/12 = 8.541667e6 kg m^2
#   C33      = rho g A_wp = 1025 * 9.80665 * 100     = 1.005182e6 N/m
#   C44, C55 = rho g (a^4/12 + V_sub z_B) - m g z_G
#            = 1025 * 9.80665 * (833.33 - 50*2.5)    = 7.120108e6 N m/rad
#   F0_z     = m g (buoyancy at equilibrium balances the weight) = 5.025908e6 N
# Heave period 2 pi sqrt((m + A33) / C33) = 5.76 s.
name: box_heave
title: "Free-floating 10 m cube, heave decay from 0.5 m"

simulation:
  dt: 0.02
  duration: 20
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
      stiffness: [0, 0, 1.005182e6, 7.120108e6, 7.120108e6, 0]
      added_mass: [2.0e5, 2.0e5, 3.3e5, 1.0e6, 1.0e6, 0]
      linear_damping: [1.0e4, 1.0e4, 5.0e4, 1.0e6, 1.0e6, 1.0e5]
      constant_force: [0, 0, 5.025908e6, 0, 0, 0]

outputs:
  formats: [out]
  decimation: 1
