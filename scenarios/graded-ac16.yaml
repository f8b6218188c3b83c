# Graded AC 16 specimen — an EXTENSION beyond the paper (issue 13), not its
# canonical scenario. Keys not given here keep their canonical values
# (scenarios/canonical.yaml); every key is documented in docs/scenario.md.
#
# What differs from the paper's "average particle size" specimen:
#  - particles drawn from the sieve curve down to the cut-off (1 mm), every
#    particle wholly inside the mould, their volume fraction derived from the
#    mix volumetrics below (aggregate above the cut-off; the rest is mastic);
#  - the weighted (power) Delaunay triangulation of the spheres;
#  - each element's stiffness from its own two particles (unequal radii) and
#    each particle's own film by eqn (3).
# Run:  asphalt-dem marshall --scenario scenarios/graded-ac16.yaml --out out-graded
# Finer: --set gradation.cutoff_mm=0.5 (the smallest particle follows the cut-off).
name: graded AC 16 (extension, issue 13)
gradation:                       # the canonical AC 16 curve (errata E-FIG9)
  cutoff_mm: 1.0                 # the smallest particle modelled; finer aggregate is in the mastic
film:
  thickness_um: null             # eqn (3) per particle ...
  per_particle: true             # ... from each particle's own diameter
mix:                             # declared assumptions: a typical AC 16 surface course
  binder_content_percent: 5.0    # by mass of the mix (EN 13108-1 AC 16: about 4.6-5.4 %)
  air_voids_percent: 4.0         # of the compacted specimen (Marshall design: 3-5 %)
  aggregate_density_kg_m3: 2650  # granite
  binder_density_kg_m3: 1030     # paving-grade bitumen
specimen:
  packing: polydisperse
  containment: whole             # the mould confines every stone
  min_diameter_mm: null          # = gradation.cutoff_mm
  volume_fraction: mix           # target_volume_fraction derived from the mix section
network:
  triangulation: weighted        # power Delaunay of the spheres
  selection: gap_cutoff
  max_gap_mm: 1.0
  min_per_node: 6
  stiffness: two_particle        # unequal radii, each particle's own film
  min_gap_mm: 0.01
