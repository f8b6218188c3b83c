id: text_film50_percent
requirement: "'The difference between normal contact stiffness of two particles without matrix film and with bitumen film is ~5.7 %' (50 um film)."
source: "§6, paragraph after Fig 11"
paper:
  - { label: "(k50 - k0) / k0", value: 5.7, unit: "%" }
tolerance: { kind: decimals, decimals: 1 }
reading: "canonical (as Table 2), E_f = 4e7 Pa"
calibrated: true
verdict: not_reproducible
reason: "Table 2 itself gives (7.59 - 7.15)/7.15 = 6.15 %, and every pair of values that rounds to Table 2 gives 6.01-6.30 % relative to no film (5.67-5.93 % relative to the film value). The calibrated model gives 6.18 % (5.82 %); 5.7 % fits only the 'relative to the film value' reading at the edge of Table 2's rounding, which the model does not reach."
test: tests/text_percentages.rs
# The evaluator's inputs (src/verification.rs, fn text_film50_percent).
inputs: { deltas_um: [0.0, 50.0], table2_printed: [7.15, 7.59] }
