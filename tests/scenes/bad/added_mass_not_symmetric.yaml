# expect: added_mass_not_symmetric.yaml:9:19: bodies[0].hydro.added_mass: not symmetric
simulation: {dt: 0.01, duration: 10}
bodies:
  - name: box
    mass: 1000
    inertia: [100, 100, 100]
    hydro:
      # surge-pitch coupling given on one side only
      added_mass: [[100, 0, 0, 0, 50, 0],
                   [0, 100, 0, 0, 0, 0],
                   [0, 0, 100, 0, 0, 0],
                   [0, 0, 0, 10, 0, 0],
                   [0, 0, 0, 0, 10, 0],
                   [0, 0, 0, 0, 0, 10]]
