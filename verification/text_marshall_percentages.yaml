id: text_marshall_percentages
requirement: "The text's Marshall percentages: the 4 um film raises the force by ~0.29 %, the 50 um film by 6.5 %; the DE model is ~13 % above the physical test at 3.8 mm (F_DE = 10.9 kN vs 9.5 kN)."
source: "§6, paragraphs after Fig 11"
paper:
  - { label: "(F4 - F0)/F0, 4 um film", value: 0.29, unit: "%" }
  - { label: "(F50 - F0)/F0, 50 um film", value: 6.5, unit: "%" }
  - { label: "(F_DE - F_phys)/F_DE at 3.8 mm", value: 13.0, unit: "%" }
  - { label: "F_DE at 3.8 mm", value: 10.9, unit: kN }
tolerance: { kind: decimals, decimals: 1 }
reading: "canonical (E_f = 4e7 Pa); the 4e8 Pa value is shown as information"
calibrated: true
verdict: not_reproducible
reason: "The model gives +0.23 % (4 um) and +2.9 % (50 um, E_f = 4e7 Pa; +6.2 % at 4e8 Pa). The text's F_DE = 10.9 kN contradicts Table 4's 10.99 kN (which rounds to 11.0); from 10.99 kN the difference to 9.5 kN is 13.6 % (the paper's 10.9 kN gives 12.8 %)."
test: tests/text_marshall_percentages.rs
# The evaluator's inputs (src/verification.rs, fn text_marshall_percentages).
inputs:
  runs:
    - { film_thickness_um: 0.0, film_modulus_pa: 4.0e7 }
    - { film_thickness_um: 4.0, film_modulus_pa: 4.0e7 }
    - { film_thickness_um: 50.0, film_modulus_pa: 4.0e7 }
    - { film_thickness_um: 50.0, film_modulus_pa: 4.0e8 }
  paper_numbers: [10.9, 9.5]   # the text's DE and physical forces, kN
