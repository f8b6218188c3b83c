id: table4_marshall_force
requirement: "The virtual Marshall test gives Table 4's force at 3.8 mm: 10.99 kN without film and 11.11, 11.73, 11.75 kN for film moduli 4e6, 4e7, 4e8 Pa."
source: "Table 4; §6 (Fig 12). Film thickness not stated for Table 4: 50 um assumed (the thickest film of Figs 12, 13)."
paper:
  - { label: "no film", value: 10.99, unit: kN }
  - { label: "delta = 50 um, E_f = 4e6 Pa", value: 11.11, unit: kN }
  - { label: "delta = 50 um, E_f = 4e7 Pa", value: 11.73, unit: kN }
  - { label: "delta = 50 um, E_f = 4e8 Pa", value: 11.75, unit: kN }
tolerance: { kind: decimals, decimals: 2 }
reading: "canonical: 1012/4812 network (seed 2014), bands boundary, 50.8 mm/min, 60 °C, eqn (1) printed form in reduced time, hereditary, matrix modulus factor 0.8706 calibrated to the no-film column"
calibrated: true
verdict: not_reproducible
reason: "The no-film column is the declared Marshall calibration point (modulus factor 0.8706 x eqn 1), so it is met by construction. The film columns are predictions of the two-particle model and miss: 8.63, 11.31, 11.67 kN. With Table 2's own element stiffness the network gives 1.17 kN; with eqn (1) x the mastic factor 2 of §5.2 it gives 25 kN (both shown as information)."
test: tests/table4_marshall_force.rs
# The evaluator's inputs (src/verification.rs, fn table4_marshall_force).
inputs:
  runs:
    - { film_thickness_um: 0.0, film_modulus_pa: 4.0e7 }
    - { film_thickness_um: 50.0, film_modulus_pa: 4.0e6 }
    - { film_thickness_um: 50.0, film_modulus_pa: 4.0e7 }
    - { film_thickness_um: 50.0, film_modulus_pa: 4.0e8 }
