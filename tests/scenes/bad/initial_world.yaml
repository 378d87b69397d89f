# expect: initial_world.yaml:8:27: bodies[0].initial_displacement
# expect: joint tree held by the world (joint 'anchor')
simulation: {dt: 0.01, duration: 10}
bodies:
  - name: pile
    mass: 1000
    inertia: [100, 100, 100]
    initial_displacement: [0.1, 0, 0, 0, 0, 0]
joints:
  - {name: anchor, type: fixed, body1: world, body2: pile}
