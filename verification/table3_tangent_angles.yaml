id: table3_tangent_angles
requirement: "The stage-II tangential angles of Table 3: alpha_1 = 71.92 deg (no film), alpha_4 = 73.09 deg (50 um film), alpha_M = 73.79 deg (physical test); alpha = atan(slope in kN/mm)."
source: "Table 3, Fig 13, §5.1"
paper:
  - { label: "alpha_1 (no film)", value: 71.92, unit: deg }
  - { label: "alpha_4 (50 um film, E_f = 4e7 Pa)", value: 73.09, unit: deg }
  - { label: "alpha_M (physical; only its 3.8 mm point is given: atan(9.5/3.8))", value: 73.79, unit: deg }
tolerance: { kind: decimals, decimals: 2 }
reading: "canonical; slope by least squares over 1-3 mm of the curve"
calibrated: true
verdict: not_reproducible
reason: "The model is linear, so its stage-II tangent equals its secant: with F(3.8) = 10.99 kN (Table 4) alpha_1 = atan(2.892) = 70.93 deg, not 71.92 deg; alpha_1 = 71.92 deg needs a slope of 3.063 kN/mm, i.e. 11.64 kN at 3.8 mm through the origin, which contradicts Table 4 unless the paper's curve has a stage I offset (not modelled, not given). alpha_M cannot be computed from the one physical point in the text (its secant gives 68.20 deg)."
test: tests/table3_tangent_angles.rs
# The evaluator's inputs (src/verification.rs, fn table3_tangent_angles).
inputs:
  runs:
    - { film_thickness_um: 0.0, film_modulus_pa: 4.0e7 }
    - { film_thickness_um: 50.0, film_modulus_pa: 4.0e7 }
  paper_numbers: [71.92]   # alpha_1 of Table 3, for the slope it implies
