# expect: inertia_not_spd.yaml:8:14: bodies[0].inertia: not symmetric positive definite
simulation: {dt: 0.01, duration: 10}
bodies:
  - name: box
    mass: 1000
    # products of inertia larger than the moments: no real body has this
    # (Ixx, Iyy, Izz, Ixy, Ixz, Iyz)
    inertia: [100, 100, 100, 150, 0, 0]
