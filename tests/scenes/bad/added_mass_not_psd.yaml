# expect: added_mass_not_psd.yaml:8:19: bodies[0].hydro.added_mass: not positive semi-definite
simulation: {dt: 0.01, duration: 10}
bodies:
  - name: box
    mass: 1000
    inertia: [100, 100, 100]
    hydro:
      added_mass: [100, 100, -20, 10, 10, 10]
