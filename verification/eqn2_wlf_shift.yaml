id: eqn2_wlf_shift
requirement: "Eqn (2) with the paper's constants shifts 20 °C to the Marshall temperature 60 °C by a_T = 1e-3."
source: "eqn (2), §1.2 (c1 = 15, c2 = 160, Tref = 20 °C, Ti = 60 °C); the value a_T itself is not printed: log a_T = -15·40/(160+40) = -3"
paper:
  - { label: "a_T(60 °C)", value: 1.0e-3, unit: "-" }
tolerance: { kind: relative, rel: 1.0e-12 }
reading: "scenario matrix.wlf"
calibrated: false
verdict: reproduced
reason: null
test: tests/eqn02_wlf.rs
# The evaluator's inputs (src/verification.rs, fn eqn2_wlf_shift).
inputs: { temperature_c: 60.0 }
