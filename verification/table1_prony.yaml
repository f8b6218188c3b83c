id: table1_prony
requirement: The canonical scenario carries Table 1's Prony constants and E0 of eqn (1) exactly.
source: "Table 1; §1.2 (E0 = 46 MPa)"
paper:
  - { label: "E0", value: 4.6e7, unit: Pa }
  - { label: "alpha_1", value: 0.905, unit: "-" }
  - { label: "t_1", value: 0.113, unit: s }
  - { label: "alpha_2", value: 0.082, unit: "-" }
  - { label: "t_2", value: 2.960, unit: s }
tolerance: { kind: relative, rel: 0.0 }
reading: "scenario matrix.binder (inputs; eqn 1's two forms are tested in tests/eqn01_prony.rs)"
calibrated: false
verdict: reproduced
reason: null
test: tests/table1_prony.rs
