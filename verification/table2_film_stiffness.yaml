id: table2_film_stiffness
requirement: "k_total of two particles of average size rounds to Table 2's printed three significant figures for delta = 0, 4, 12, 50 um."
source: "Table 2, §4.4"
paper:
  - { label: "delta = 0 um", value: 7.15e4, unit: N/m }
  - { label: "delta = 4 um", value: 7.18e4, unit: N/m }
  - { label: "delta = 12 um", value: 7.25e4, unit: N/m }
  - { label: "delta = 50 um", value: 7.59e4, unit: N/m }
tolerance: { kind: significant_figures, digits: 3 }
reading: "canonical readings as_printed/series/one_sided/adds/shrinks_by_delta; E_f = 4e7 Pa assumed; Lg0 and E_b calibrated to this table (two-parameter least squares)"
calibrated: true
verdict: reproduced_with_calibration
reason: "Two unstated inputs (Lg0, E_b) are fitted to these four numbers, so two of the four are predictions. Only readings in which the film grows into the gap can reproduce the table at all (48 of 72 readings; none with a fixed gap), see tests/calibration_table2.rs."
test: tests/table2_film_stiffness.rs
# The evaluator's inputs (src/verification.rs, fn table2_film_stiffness).
inputs: { deltas_um: [0.0, 4.0, 12.0, 50.0] }
