# `hydrode aero-table` input for the NREL 5-MW rotor: OpenFAST's AeroDyn
# blade and airfoil files read in place from ../shared/reference (tests
# only), tabulated over TSR 2-14 by 0.25 and pitch -2-30 deg by 0.5 (the
# grid bench/bench_operating.c uses). tests/app/test_cmd_sweep.c makes the
# table rotor of its sweeps with it.
name: NREL 5-MW
aerodyn: ../../../shared/reference/openfast-5mw-itibarge/aerodyn/NRELOffshrBsline5MW_ITIBarge4_AeroDyn.dat
blade: ../../../shared/reference/openfast-5mw-itibarge/aerodyn/NRELOffshrBsline5MW_AeroDyn_blade.dat
airfoil_dir: ../../../shared/reference/openfast-5mw-itibarge/airfoils
tsr: {start: 2, stop: 14, step: 0.25}
pitch: {start: -2, stop: 30, step: 0.5}
