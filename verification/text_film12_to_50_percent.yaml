id: text_film12_to_50_percent
requirement: "'The increase in the matrix thickness from 12 um to 50 um or by 24 % gives up to 56 % increase in the total normal contact stiffness.'"
source: "§4.4, paragraph before Fig 5"
paper:
  - { label: "thickness increase 12 -> 50 um", value: 24.0, unit: "%" }
  - { label: "k_total increase 12 -> 50 um", value: 56.0, unit: "%" }
tolerance: { kind: decimals, decimals: 0 }
reading: "canonical (as Table 2), E_f = 4e7 Pa; the other Fig 5 moduli are shown as information"
calibrated: true
verdict: not_reproducible
reason: "12 -> 50 um is a 317 % thickness increase, not 24 %; Table 2 itself gives (7.59 - 7.25)/7.25 = 4.7 % stiffness increase and the calibrated model 4.68 % (2.0-5.0 % for the three Fig 5 moduli). Neither number of the sentence follows from the paper's own table."
test: tests/text_percentages.rs
# The evaluator's inputs (src/verification.rs, fn text_film12_to_50_percent).
inputs: { deltas_um: [12.0, 50.0] }
