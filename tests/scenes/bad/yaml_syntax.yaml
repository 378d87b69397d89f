# expect: yaml_syntax.yaml:6:
# expect: YAML syntax error
simulation: {dt: 0.01, duration: 10}
bodies:
  - name: box
    mass: [1000
    inertia: [100, 100, 100]
