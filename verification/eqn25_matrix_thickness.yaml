id: eqn25_matrix_thickness
requirement: "Eqn (25) with r = 3.55 mm and k = 0.77 gives the printed average matrix thickness h = 0.32 mm."
source: "eqn (25), §5.2"
paper:
  - { label: "matrix thickness h", value: 0.32, unit: mm }
tolerance: { kind: decimals, decimals: 2 }
reading: "scenario particle.diameter_mm = 7.1, matrix.particle_volume_fraction = 0.77"
calibrated: false
verdict: reproduced
reason: null
test: tests/eqn25_matrix_thickness.rs
