id: eqn24_mean_diameter
requirement: "Eqn (24) on the AC 16 sieve curve (fractions >= 1 mm) gives the mean particle size D = 7.1 mm, with 34 % by mass finer than 1 mm."
source: "eqn (24), §5.2 ('the average particle size D = 7.1 mm'; '~34%' finer than 1 mm), Fig 9"
paper:
  - { label: "mean diameter D", value: 7.1, unit: mm }
  - { label: "passing 1 mm", value: 34.0, unit: "%" }
tolerance: { kind: significant_figures, digits: 2 }
reading: "gradation.ac16_canonical: an assumed AC 16 curve; Fig 9's data are not in the text (errata E-FIG9)"
calibrated: true
verdict: reproduced_with_calibration
reason: "The sieve curve was chosen to meet exactly these two stated numbers, so this checks eqn (24)'s arithmetic on it, not the paper's gradation."
test: tests/eqn24_mean_diameter.rs
# The evaluator's inputs (src/verification.rs, fn eqn24_mean_diameter).
inputs: { passing_at_mm: 1.0 }
