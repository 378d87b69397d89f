# The seed paper's 4-chamber OWC barge alone: free pitch decay from 8 degrees
# with NONLINEAR hydrostatics (buoyancy integrated over the generated hull
# mesh clipped at the still-water level in its current pose; docs/theory/hydro.md).
#
# Figures (undisplaced frame: origin at still water on the centreline, z up):
#   hull: 40 x 40 x 10 m, draft 4 m, four 5 x 5 m OWC chambers open at keel
#     and deck (seed Table 2), set 2 x 2 round the centre with 0.5 m walls
#     (the generator's `owc4` preset); displaced volume 6000 m^3, waterplane
#     1500 m^2 (`hydrode mesh-info barge:owc4`).
#   mass: the displacement, rho V = 1025 x 6000 = 6.15e6 kg (seed eq. 28), CM
#     0.281768 m below SWL, roll/pitch inertia 726,900,000 and yaw
#     1,453,900,000 kg m^2 (the ITI-barge table of NREL's ElastoDyn model).
#   added mass and radiation damping: the database hydrode computed itself
#     for this hull (data/owc4_barge, made by data/regenerate.sh with its
#     panel BEM solver: the chambers' water surfaces are free surfaces, no
#     panels), radiation as a fitted state space. Pitch 8 deg lifts the
#     keel corner 20 sin 8 = 2.8 m, still under water; past 11.3 deg the keel
#     edge emerges and the restoring is no longer linear.
name: owc4_barge_nonlinear_pitch_decay
title: "4-chamber OWC barge: pitch decay from 8 deg, nonlinear hydrostatics, hydrode BEM radiation"

simulation:
  dt: 0.0125
  duration: 120
  platform: barge

environment:
  rho: 1025
  g: 9.80665
  water_depth: 150

bodies:
  - name: barge
    mass: 6.15e6
    center_of_mass: [0, 0, -0.281768]
    inertia: [7.269e8, 7.269e8, 1.4539e9]
    initial_displacement: [0, 0, 0, 0, 8, 0]
    hydro:
      reference_point: [0, 0, 0]
      database: data/owc4_barge
      radiation: state-space
      mesh:
        barge: {preset: owc4, panel_size: 2}
        hydrostatics: nonlinear

outputs:
  formats: [out]
  channels: [PtfmSurge, PtfmHeave, PtfmPitch, "PtfmHsNL*"]
  decimation: 4

render:
  width: 1280
  height: 720
  fps: 25
  duration: 20
  camera: {preset: quarter}
  overlay: [PtfmPitch, PtfmHeave]
  formats: [mp4]
  shapes:
    - {body: barge, hull: {}}
