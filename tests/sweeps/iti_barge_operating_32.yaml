# Issue 19, "Done when" 2 and 5: 32 operating load cases of the NREL 5-MW on
# the moored ITI barge (tests/scenes/iti_barge_wamit_operating.yaml: WAMIT
# hydrodynamics read in place from ../shared/reference, 8 catenary chains,
# native baseline controller with the ITI gains, JONSWAP Hs 4 m, Tp 10 s),
# 8 mean wind speeds x 4 turbulence seeds, 600 s each, with a Cp/Ct/Cq table
# rotor. The table is made by `hydrode aero-table` from the AeroDyn files in
# ../shared/reference and given on the command line (an absolute path: a
# relative one would be relative to the scene's folder):
#
#   hydrode aero-table tests/scenes/nrel5mw_blade.yaml -o out/Cp_Ct_Cq.txt
#   hydrode sweep tests/sweeps/iti_barge_operating_32.yaml -o out/dlc12 \
#     --set turbine.aero.table=$PWD/out/Cp_Ct_Cq.txt
#
# The first 60 s (start-up from the scene's initial rotor state) are left
# out of the statistics. Lifetime: 20 years, Rayleigh winds (Weibull k 2)
# with a 10 m/s mean at hub height (IEC class I), bins halfway between the
# speeds, cut-in 3 m/s and cut-out 25 m/s as the outer edges.
scene: ../scenes/iti_barge_wamit_operating.yaml
set:
  simulation.duration: 600
  turbine.aero.model: table
product:
  wind.speed: [4, 6, 8, 10, 12, 14, 18, 24]
  wind.seed: [1, 2, 3, 4]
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
statistics: {start: 60}
lifetime:
  years: 20
  weibull: {k: 2, mean: 10}
