id: fig6_saturation_in_ef
requirement: "Fig 6 / §4.4: raising the film modulus matters up to about 100 E_b; beyond that it has no influence on k_total (no change visible at Table 2's precision, half a unit of the third digit = 50 N/m)."
source: "Fig 6; §4.4 ('important up to the ratio 100E23 = E45 and later ... no influence'); §6 ('up to 100Ef = Eb')"
paper:
  - { label: "delta = 4 um: k(1e4 E_b) - k(100 E_b)", value: null, unit: N/m }
  - { label: "delta = 12 um: k(1e4 E_b) - k(100 E_b)", value: null, unit: N/m }
  - { label: "delta = 50 um: k(1e4 E_b) - k(100 E_b)", value: null, unit: N/m }
tolerance: { kind: condition, description: "|k(E_f = 1e4 E_b) - k(E_f = 100 E_b)| < 50 N/m for each delta" }
reading: "canonical; E_b calibrated to Table 2. Note §4.4 writes '100E23 = E45' and §6 '100Ef = Eb' (ratio inverted); the physical reading is E_f = 100 E_b (errata E-RATIO)."
calibrated: true
verdict: reproduced_with_calibration
reason: null
test: tests/fig5_fig6_trends.rs
# The evaluator's inputs (src/verification.rs, fn fig6_saturation_in_ef).
inputs: { deltas_um: [4.0, 12.0, 50.0], saturated_from: 100.0, up_to: 1.0e4 }
