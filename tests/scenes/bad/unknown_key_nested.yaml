# expect: unknown_key_nested.yaml:11:7: bodies[0].hydro.stifness: unknown key
# expect: (expected one of: reference_point, stiffness, added_mass
simulation:
  dt: 0.01
  duration: 10
bodies:
  - name: box
    mass: 1000
    inertia: [100, 100, 100]
    hydro:
      stifness: [0, 0, 1e4, 0, 0, 0]
