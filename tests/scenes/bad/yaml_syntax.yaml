# expect: yaml_syntax.yaml:7:12: YAML syntax error
# expect: while parsing a flow sequence (started at line 6, column 11)
simulation: {dt: 0.01, duration: 10}
bodies:
  - name: box
    mass: [1000
    inertia: [100, 100, 100]
