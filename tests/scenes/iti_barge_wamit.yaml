# The ITI Energy barge alone, hydrodynamics from OpenFAST's WAMIT files read
# in place from ../shared/reference (third-party data, never copied here).
# Mass properties: the ITI-barge table of NREL's ElastoDyn model. No mooring.
name: iti_barge_wamit
title: "ITI barge, WAMIT database, JONSWAP sea"
simulation: {dt: 0.0125, duration: 300}
environment: {rho: 1025, g: 9.80665, water_depth: 150}
waves:
  type: jonswap
  hs: 2.0
  tp: 10.0
  gamma: 3.3
  heading: 0
  components: 200
  omega_min: 0.2
  omega_max: 2.5
  seed: 7
  ramp: 20
bodies:
  - name: barge
    mass: 5.452e6
    center_of_mass: [0, 0, -0.281768]
    inertia: [7.269e8, 7.269e8, 1.4539e9]
    hydro:
      database: ../../../shared/reference/openfast-5mw-itibarge/hydro/HydroData/barge
      displaced_volume: 6000
      radiation: state-space
outputs:
  channels: [Wave1Elev, PtfmSurge, PtfmHeave, PtfmPitch, "PtfmRad*", "PtfmExc*"]
