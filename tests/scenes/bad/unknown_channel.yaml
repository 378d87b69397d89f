# expect: unknown_channel.yaml:14
# expect: NoSuchChannel
# A valid scene: the loader cannot know the channel names (they depend on the
# force modules a sim builds), so hd_output_select reports the bad name.
simulation: {dt: 0.01, duration: 1}
bodies:
  - name: box
    mass: 5.125e5
    inertia: [8.541667e6, 8.541667e6, 8.541667e6]
    hydro: {stiffness: [0, 0, 1.005182e6, 7.120108e6, 7.120108e6, 0]}
outputs:
  channels:
    - PtfmHeave
    - NoSuchChannel
    - "Ptfm*"
