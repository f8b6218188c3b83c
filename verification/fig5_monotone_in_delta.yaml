id: fig5_monotone_in_delta
requirement: "Fig 5: k_total rises monotonically with the film thickness (0-50 um) for each film modulus E_f = 4e6, 4e7, 4e8 Pa."
source: "Fig 5 and §4.4 ('the increase in bitumen film thickness increases the contact stiffness')"
paper:
  - { label: "curve I, E_f = 4e6 Pa: smallest step of k over 1 um", value: null, unit: N/m }
  - { label: "curve II, E_f = 4e7 Pa: smallest step of k over 1 um", value: null, unit: N/m }
  - { label: "curve III, E_f = 4e8 Pa: smallest step of k over 1 um", value: null, unit: N/m }
tolerance: { kind: condition, description: "every 1 um step of delta raises k_total (smallest step > 0)" }
reading: "canonical; Lg0 and E_b calibrated to Table 2"
calibrated: true
verdict: reproduced_with_calibration
reason: "The rise comes mostly from the film growing into the gap (readings.film_gap). With a fixed gap and R = Rp + delta the 50 um rise is only +1.8 % (too small for Table 2); with a fixed gap and R = Rp the film is a soft spring in series and k_total falls (-0.35 %); tests/calibration_table2.rs pins both."
test: tests/fig5_fig6_trends.rs
