id: fig12_physical_curve
requirement: "Fig 12 / §6 / Conclusions: the largest difference between the physical and the DE curves is ~9 % at 0.8 s; the secant stiffness differs by only 0.9 % in the viscoelastic stage."
source: "§6 ('at 0.8 seconds exceeding ~9%'), Conclusions ('the difference exceeds only 0.9%')"
paper:
  - { label: "max difference physical vs DE at 0.8 s", value: 9.0, unit: "%" }
  - { label: "secant stiffness difference in the viscoelastic stage", value: 0.9, unit: "%" }
tolerance: { kind: not_computable, missing: "the physical force-displacement curve of Fig 12 (only plotted; the text gives one point, 9.5 kN at 3.8 mm)" }
reading: "canonical"
calibrated: true
verdict: not_computable
reason: "The physical curve of Fig 12 is not given numerically; the text states only one physical point (9.5 kN at 3.8 mm). Neither percentage can be computed, so neither is claimed."
test: tests/text_marshall_percentages.rs
