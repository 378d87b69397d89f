# NREL 5-MW turbine on the ITI Energy barge, hydrodynamics from OpenFAST's
# WAMIT files read in place from ../shared/reference (third-party data, never
# copied here). Still water, no mooring: the free-decay scene of the
# frequency-domain checks (tests/hydro/test_frequency_domain.c), which set an
# initial displacement with --set.
#
# Bodies as scenes/iti_barge_pitch_decay.yaml (barge, tower and RNA welded
# by fixed joints; figures and sources there), but the analytic added mass,
# stiffness and buoyancy replaced by the database: A_inf and radiation
# memory from barge.1, hydrostatic stiffness from barge.hst, buoyancy
# rho g V with V = 6000 m^3. The three bodies weigh 6,149,460 kg = rho V
# within 0.01 %, so the system floats at its undisplaced position. The
# Morison drag of the shipped scenes is left out: it is not linear.
name: iti_barge_wamit_turbine
title: "NREL 5-MW on the ITI barge, WAMIT database, still water"

simulation:
  dt: 0.0125
  duration: 200
  platform: barge

environment:
  rho: 1025
  g: 9.80665
  water_depth: 150

bodies:
  - name: barge
    mass: 5.452e6
    center_of_mass: [0, 0, -0.281768]
    inertia: [7.269e8, 7.269e8, 1.4539e9]
    hydro:
      reference_point: [0, 0, 0]
      database: ../../../shared/reference/openfast-5mw-itibarge/hydro/HydroData/barge
      displaced_volume: 6000
      radiation: state-space
  - name: tower
    mass: 347460
    center_of_mass: [0, 0, 38.18]
    inertia: [2.2220e8, 2.2220e8, 1.0e6]
  - name: rna
    mass: 350000
    center_of_mass: [-0.2746, 0, 89.554]
    inertia: [4.05e7, 2.30e7, 2.56e7]

joints:
  - {name: tower_base, type: fixed, body1: barge, body2: tower, anchor: [0, 0, 0]}
  - {name: yaw_bearing, type: fixed, body1: tower, body2: rna, anchor: [0, 0, 87.6]}

outputs:
  channels: [PtfmSurge, PtfmHeave, PtfmPitch]
