id: text_film4_percent
requirement: "'The force reaction ratio between no film and model with 4 um is only ~0.29 %'; with one stiffness for every element the network is linear in k, so the ratio equals the two-particle stiffness ratio."
source: "§6, paragraph after Fig 11 (Marshall force); Table 2 (two-particle stiffness)"
paper:
  - { label: "(k4 - k0) / k0", value: 0.29, unit: "%" }
tolerance: { kind: decimals, decimals: 2 }
reading: "canonical (as Table 2), E_f = 4e7 Pa; uniform element stiffness"
calibrated: true
verdict: not_reproducible
reason: "Table 2 as printed gives 0.42 % (0.28-0.56 % over its rounding); the calibrated model gives 0.48 %. 0.29 % lies inside Table 2's rounding envelope but not at the least-squares fit; the Marshall test issue re-checks it on the network."
test: tests/text_percentages.rs
# The evaluator's inputs (src/verification.rs, fn text_film4_percent).
inputs: { deltas_um: [0.0, 4.0], table2_printed: [7.15, 7.18] }
