# The CI-sized sibling of iti_barge_operating_32.yaml (same scene, channels
# and lifetime): 4 wind speeds x 2 turbulence seeds, 120 s each, statistics
# from 30 s. tests/app/test_cmd_sweep.c runs it every way a sweep runs.
scene: ../scenes/iti_barge_wamit_operating.yaml
set:
  simulation.duration: 120
  turbine.aero.model: table
product:
  wind.speed: [6, 10, 14, 20]
  wind.seed: [1, 2]
wind_bins: {range: [3, 25]}
channels:
  - GenPwr
  - RotSpeed
  - BldPitch1
  - PtfmSurge
  - PtfmPitch
  - {name: RotThrust, wohler: [4, 10]}
  - {name: RotTorq, wohler: 4}
  - {name: FairTen1, wohler: 3}
statistics: {start: 30}
lifetime:
  years: 20
  weibull: {k: 2, mean: 10}
