# Canonical scenario: AC 16 PD 70/100 as modelled by Rimša, Kačianauskas &
# Sivilevičius (2014). Every key is documented in docs/scenario.md.
name: canonical AC 16 PD 70/100 (Rimsa et al. 2014)
particle:
  youngs_modulus_pa: 3.0e10      # granite, §1.2
  poisson_ratio: 0.25            # granite, §1.2
  diameter_mm: 7.1               # §5.2 (eqn 24 on the gradation below gives 7.12)
gradation:                       # assumed AC 16 curve (Fig 9 data not in the text), errata E-FIG9
  sieves_mm:       [0.063, 0.125, 0.25, 0.5, 1.0, 2.0, 4.0, 5.6, 8.0, 11.2, 16.0]
  passing_percent: [7.0,   11.0,  17.0, 25.0, 34.0, 42.0, 52.0, 61.0, 73.0, 89.0, 100.0]
  cutoff_mm: 1.0                 # eqn (24) leaves out particles < 1 mm
film:
  thickness_um: 0.0              # Table 2 row "0 (no film)"
  youngs_modulus_pa: 4.0e7       # Fig 5 curve II; assumed for Table 2
  poisson_ratio: 0.46            # not stated; assumed = matrix
  law: { b: 11.0, m: 0.84 }      # eqn (3), granite
matrix:
  binder:                        # eqn (1), Table 1 (reference temperature)
    e0_pa: 4.6e7
    terms:
      - { alpha: 0.905, tau_s: 0.113 }
      - { alpha: 0.082, tau_s: 2.960 }
  poisson_ratio: 0.46            # §1.2
  wlf: { c1: 15.0, c2_k: 160.0, t_ref_c: 20.0 }   # eqn (2)
  temperature_c: 60.0            # Marshall test temperature
  mastic_factor: 2.0             # §5.2, Fig 10
  particle_volume_fraction: 0.77 # eqn (25), §5.2
interface:                       # NOT stated by the paper: calibrated to Table 2
  gap_mm: 0.6680954              # Lg0, least squares (feasible 0.6448-0.6942 mm; 2h = 0.6463 mm is inside)
  youngs_modulus_pa: 4.248790e6  # E_b, least squares (feasible 4.165e6-4.342e6 Pa)
  provenance: "calibrated to Table 2 (asphalt-dem calibrate: two-parameter least squares, E_f = 4e7 Pa assumed); tests/calibration_table2.rs re-derives it"
readings:                        # docs/errata.md argues each choice
  prefactor: as_printed
  k13_form: series
  gap_geometry: one_sided
  film_radius: adds
  film_gap: shrinks_by_delta
  interface_integral: closed_form
  prony_form: printed
specimen:                        # §5.2, Fig 2e; EN 12697-34 / ASTM D6927 size
  diameter_mm: 101.6             # paper rounds to 102
  height_mm: 63.5                # paper rounds to 64
  seed: 2014
  packing: mean_size             # the paper's "average particle size" approach
  particles: 1012                # §5.2
  containment: centres           # centres inside the cylinder
  mc_sweeps: 200                 # hard-sphere Monte Carlo sweeps that randomise the packing
  target_volume_fraction: 0.40   # polydisperse mode only
  min_diameter_mm: 4.0           # polydisperse mode only (sieve fractions below are left out)
  max_attempts: 5000             # polydisperse mode only
network:                         # §2.1, §5.2, Eqn (5)
  selection: target_count
  target_elements: 4812          # §5.2: 1012 nodes, 4812 elements
  min_per_node: 6                # shortest edges each node keeps (6: rigid for both packings)
  max_gap_mm: 1.0                # gap_cutoff selection only
  stiffness: uniform             # every element gets the two-particle k_total
  min_gap_mm: 0.01               # gap_dependent stiffness only
marshall:                        # §5, §6; EN 12697-34 / ASTM D6927
  rate_mm_per_min: 50.8
  max_displacement_mm: 3.8       # Table 4 reports F at 3.8 mm
  steps: 190                     # 0.02 mm per step
  boundary: bands                # bands: nodes near the top/bottom generatrix driven/held; rigid_heads: unilateral contact
  band_mm: 7.1                   # one particle diameter
  head_radius_mm: 50.8           # rigid_heads: inner radius of the breaking heads (EN 12697-34)
  head_half_angle_deg: 60        # rigid_heads: each head an arc of +-60 deg about the vertical (assumption)
  seat_contacts: 3               # rigid_heads: particles each head touches at seating (u = 0)
  head_contact: no_slip          # rigid_heads: no_slip (particles move with the head) or frictionless (normal contact only)
  modulus: prony                 # eqn (1) in reduced time (eqn 2) at matrix.temperature_c
  modulus_factor: 0.8705789      # declared Marshall calibration (the mastic factor of §5.2 would be 2)
  modulus_provenance: "calibrated to Table 4 (no film, 10.99 kN at 3.8 mm) by asphalt-dem calibrate --marshall; tests/marshall_calibration.rs re-derives it"
  formulation: hereditary
  geometry: small_strain         # corotational: geometrically nonlinear (secant formulation)
  stage2_window_mm: [1.0, 3.0]
  physical_point: [3.8, 9.5]     # §6: physical test, 9.5 kN at 3.8 mm
