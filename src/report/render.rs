//! REPORT.md from a [`ReportData`], one function per section.

use super::ReportData;
use crate::verification::{Tolerance, Verdict};
use std::fmt::Write;

fn verdict_name(v: Verdict) -> &'static str {
    match v {
        Verdict::Reproduced => "reproduced",
        Verdict::ReproducedWithCalibration => "reproduced with calibration",
        Verdict::NotReproducible => "not reproducible",
        Verdict::NotComputable => "not computable",
    }
}

/// Escape a table cell.
fn cell(s: &str) -> String {
    s.replace('|', "\\|")
}

fn num(x: f64) -> String {
    if x == 0.0 {
        "0".into()
    } else if x.abs() >= 1e4 || x.abs() < 1e-2 {
        format!("{x:.4e}")
    } else {
        format!("{x:.4}")
    }
}

fn tol_text(t: &Tolerance) -> String {
    match t {
        Tolerance::SignificantFigures { digits } => format!("{digits} s.f."),
        Tolerance::Decimals { decimals } => format!("{decimals} decimals"),
        Tolerance::Relative { rel } => format!("rel {rel:e}"),
        Tolerance::Condition { description } => description.clone(),
        Tolerance::NotComputable { missing } => format!("not computable: needs {missing}"),
    }
}

/// The whole REPORT.md.
pub fn markdown(d: &ReportData) -> String {
    let mut md = String::new();
    header(&mut md, d);
    summary_table(&mut md, d);
    reasons(&mut md, d);
    calibrations(&mut md, d);
    ensemble(&mut md, d);
    options(&mut md, d);
    figures(&mut md);
    errata(&mut md, d);
    crosscheck(&mut md, d);
    crosscheck_curve(&mut md, d);
    crosscheck_heads(&mut md, d);
    modulus(&mut md, d);
    graded(&mut md, d);
    failure(&mut md, d);
    let _ = writeln!(md, "## Limitations");
    let _ = writeln!(md);
    let _ = writeln!(
        md,
        "No tangential interaction between particles, no plasticity; stage III only as the declared failure extension; rigid heads without slip and in small strain only: [docs/limitations.md](../limitations.md)."
    );
    md
}

fn header(md: &mut String, d: &ReportData) {
    let count = |v: Verdict| d.outcomes.iter().filter(|(_, o)| o.verdict == v).count();
    let _ = writeln!(
        md,
        "# Verification report — asphalt-dem {}",
        env!("CARGO_PKG_VERSION")
    );
    let _ = writeln!(md);
    let _ = writeln!(
        md,
        "Rimša, Kačianauskas & Sivilevičius (2014), J. Civil Eng. Manag. 20(4):570–580, against this implementation. \
         Regenerate with `cargo run --release -- report` (writes `docs/verification/`); `tests/report_is_current.rs` fails when this file is stale."
    );
    let _ = writeln!(md);
    let _ = writeln!(
        md,
        "**{} cases: {} reproduced, {} reproduced with calibration, {} not reproducible, {} not computable.**",
        d.outcomes.len(),
        count(Verdict::Reproduced),
        count(Verdict::ReproducedWithCalibration),
        count(Verdict::NotReproducible),
        count(Verdict::NotComputable)
    );
    let _ = writeln!(md);
}

fn summary_table(md: &mut String, d: &ReportData) {
    let _ = writeln!(md, "## Summary");
    let _ = writeln!(md);
    let _ = writeln!(
        md,
        "| case | source | value | paper | computed | tolerance | verdict | test |"
    );
    let _ = writeln!(md, "|---|---|---|---|---|---|---|---|");
    for (c, o) in &d.outcomes {
        for (k, r) in o.computed.iter().enumerate() {
            let first = k == 0;
            let _ = writeln!(
                md,
                "| {} | {} | {}{} | {} | {} {} | {} | {} | {} |",
                if first { c.id.as_str() } else { "" },
                if first {
                    cell(&c.source)
                } else {
                    String::new()
                },
                cell(&r.label),
                if r.informational {
                    " *(information)*"
                } else {
                    ""
                },
                r.paper.map(num).unwrap_or_else(|| "—".into()),
                r.computed.map(num).unwrap_or_else(|| "—".into()),
                r.unit,
                if first {
                    cell(&tol_text(&c.tolerance))
                } else {
                    String::new()
                },
                if first {
                    verdict_name(o.verdict)
                } else if r.informational {
                    ""
                } else if r.computed.is_none() {
                    "not computed"
                } else if r.pass {
                    "within"
                } else {
                    "outside"
                },
                if first { c.test.as_str() } else { "" },
            );
        }
    }
    let _ = writeln!(md);
}

fn reasons(md: &mut String, d: &ReportData) {
    let _ = writeln!(md, "## Readings, calibrations, reasons");
    let _ = writeln!(md);
    for (c, o) in &d.outcomes {
        let _ = writeln!(
            md,
            "* **{}** ({}): {} — reading: {}.",
            c.id,
            verdict_name(o.verdict),
            c.requirement,
            c.reading
        );
        if let Some(r) = &c.reason {
            let _ = writeln!(md, "  Why: {r}");
        }
    }
}

fn calibrations(md: &mut String, d: &ReportData) {
    let (sc, cal) = (&d.scenario, &d.calibration);
    let _ = writeln!(md);
    let _ = writeln!(md, "## Calibrations");
    let _ = writeln!(md);
    let _ = writeln!(
        md,
        "* Table 2 (two parameters fitted to four numbers): Lg0 = {:.6} mm, Eb = {:.6e} Pa; residuals {}.",
        cal.gap0_m * 1e3,
        cal.eb_pa,
        cal.residuals
            .iter()
            .map(|r| format!("{r:+.2e}"))
            .collect::<Vec<_>>()
            .join(", ")
    );
    if let Some(f) = &cal.feasible {
        let _ = writeln!(
            md,
            "  Feasible set (all four round to Table 2): Lg0 ∈ [{:.4}, {:.4}] mm, Eb ∈ [{:.4e}, {:.4e}] Pa. Predicted rather than fitted: two of the four values, and the gap 2h = {:.4} mm of eqn (25) lies inside.",
            f.gap0_min_m * 1e3,
            f.gap0_max_m * 1e3,
            f.eb_min_pa,
            f.eb_max_pa,
            2.0 * sc.matrix_thickness_mm()
        );
    }
    let _ = writeln!(
        md,
        "* Marshall test (one parameter fitted to one number): matrix modulus factor {} × eqn (1), {}. Predicted: Table 4's three film columns, Table 3, the text's percentages.",
        sc.marshall.modulus_factor, sc.marshall.modulus_provenance
    );
}

fn ensemble(md: &mut String, d: &ReportData) {
    let _ = writeln!(md);
    let _ = writeln!(md, "## Seed ensemble");
    let _ = writeln!(md);
    let _ = writeln!(
        md,
        "| value | mean | sd | 95 % interval of the mean | per seed |"
    );
    let _ = writeln!(md, "|---|---|---|---|---|");
    for st in &d.ensemble {
        let _ = writeln!(
            md,
            "| {} | {:.4} | {:.4} | {:.4} – {:.4} | {} |",
            st.name,
            st.mean,
            st.sd,
            st.ci95_low,
            st.ci95_high,
            st.values
                .iter()
                .map(|v| format!("{v:.4}"))
                .collect::<Vec<_>>()
                .join(", ")
        );
    }
}

fn options(md: &mut String, d: &ReportData) {
    let _ = writeln!(md);
    let _ = writeln!(md, "## Boundary and kinematics options");
    let _ = writeln!(md);
    let _ = writeln!(
        md,
        "Default specimen and calibration (modulus factor {}), hereditary formulation; the calibration is defined on the first row. Informational: the paper names no head model beyond Fig 7's plates.",
        num(d.scenario.marshall.modulus_factor)
    );
    let _ = writeln!(md);
    let _ = writeln!(
        md,
        "| boundary | geometry | F(3.8 mm) kN | stage-II slope kN/mm | α deg | head nodes at the end (top, bottom) |"
    );
    let _ = writeln!(md, "|---|---|---|---|---|---|");
    for o in &d.options {
        let m = &o.summary;
        let _ = writeln!(
            md,
            "| {} | {} | {:.4} | {:.4} | {:.3} | {}, {} |",
            crate::numfmt::plain(&o.boundary),
            crate::numfmt::plain(&o.geometry),
            m.force_at_3_8mm_kn.unwrap_or(f64::NAN),
            m.stage2_slope_kn_per_mm,
            m.tangent_angle_deg,
            m.head_contacts[0],
            m.head_contacts[1]
        );
    }
    let _ = writeln!(md);
    let _ = writeln!(
        md,
        "Rigid heads touch three particles each at seating and pick up more as the gaps close, so their curve starts softer and stiffens (a stage I, Fig 8); bands drive all nodes within one particle diameter from the start. ![options](boundary_options.svg)"
    );
}

fn figures(md: &mut String) {
    let _ = writeln!(md);
    let _ = writeln!(md, "## Figures");
    let _ = writeln!(md);
    for line in [
        "* Fig 5 equivalent, with Table 2's points: ![fig5](fig5_k_vs_delta.svg)",
        "* Fig 6 equivalent: ![fig6](fig6_k_vs_ef.svg)",
        "* Fig 12 equivalent (calibrated model, 4 film thicknesses) with the physical point: ![fig12](fig12_marshall_curves.svg)",
        "* Fig 13 equivalent, stage-II tangents of the model and Table 3's slopes: ![fig13](fig13_tangents.svg)",
        "* Film-modulus influence (Table 4) with the paper's values: ![table4](table4_film_modulus.svg)",
        "* Seed-ensemble spread of the force at 3.8 mm: ![ensemble](ensemble_spread.svg)",
    ] {
        let _ = writeln!(md, "{line}");
    }
}

fn errata(md: &mut String, d: &ReportData) {
    let _ = writeln!(md);
    let _ = writeln!(md, "## Errata");
    let _ = writeln!(md);
    let _ = writeln!(
        md,
        "From [docs/errata.md](../errata.md), each with its evidence:"
    );
    let _ = writeln!(md);
    for line in d.errata.lines().skip_while(|l| !l.starts_with("## ")) {
        if let Some(h) = line.strip_prefix("## ") {
            let _ = writeln!(md, "### {h}");
        } else {
            let _ = writeln!(md, "{line}");
        }
    }
}

fn crosscheck(md: &mut String, d: &ReportData) {
    let _ = writeln!(md);
    let _ = writeln!(md, "## Cross-check with LAMMPS and YADE");
    let _ = writeln!(md);
    let _ = writeln!(
        md,
        "The report does not run the engines (its bytes must not depend on what is installed); it reads the results file \
         `docs/crosscheck.json` written by `asphalt-dem crosscheck --engine all --mpi 2 --json > docs/crosscheck.json`. \
         `tests/crosscheck_lammps.rs` (required agreement 1e-6, MPI 1e-9) and `tests/crosscheck_yade.rs` (1e-5) re-run the engines on every CI run \
         with `REQUIRE_ENGINES=1`. Details: [docs/crosscheck.md](../crosscheck.md)."
    );
    let _ = writeln!(md);
    let Some(rows) = &d.crosscheck else {
        let _ = writeln!(
            md,
            "**Not run: engine missing** — no results file `docs/crosscheck.json`; no engine agreement is claimed."
        );
        return;
    };
    let _ = writeln!(
        md,
        "| engine | version | case | ours F_top (N) | engine F_top (N) | rel. force | rel. displacement | required | pass |"
    );
    let _ = writeln!(md, "|---|---|---|---|---|---|---|---|---|");
    for r in rows.as_array().map(Vec::as_slice).unwrap_or(&[]) {
        let g = |k: &str| r[k].as_f64().unwrap_or(f64::NAN);
        let _ = writeln!(
            md,
            "| {} | {} | {} | {:.15e} | {:.15e} | {:.2e} | {:.2e} | {:e} | {} |",
            r["engine"].as_str().unwrap_or("?"),
            r["version"].as_str().unwrap_or("?"),
            r["case"].as_str().unwrap_or("?"),
            g("ours_force_n"),
            g("engine_force_n"),
            g("rel_force"),
            g("rel_displacement"),
            g("tolerance"),
            if r["pass"].as_bool() == Some(true) {
                "yes"
            } else {
                "NO"
            }
        );
    }
}

/// Extension (issue 13): the paper network's Young's modulus, and the
/// Table 2 / Table 4 inconsistency as one number.
fn modulus(md: &mut String, d: &ReportData) {
    let m = &d.modulus;
    let e = &m.modulus;
    let factor = m.f_table4_kn / m.f_elastic_kn;
    let _ = writeln!(md);
    let _ = writeln!(md, "## Beyond the paper: what modulus the network has");
    let _ = writeln!(md);
    let _ = writeln!(
        md,
        "Extension (issue 13), information, no verdict. The paper's specimen ({} equal spheres, {} elements) with every element at the \
         two-particle stiffness of Table 2 without film, k = {} N/m. Affine (Voigt) estimate for central springs E_aff = Σ k ℓ² / (6V) \
         (ν = 1/4); uniaxial: a numerical compression between frictionless platens one particle deep (`network::modulus`, \
         `asphalt-dem specimen --modulus`). The network is linear in a uniform k, so the rate-independent Marshall force \
         (`marshall.modulus: table2`, `formulation: secant`, bands, small strain) scales with it: Table 4's {} kN needs k × {:.3}.",
        m.nodes,
        m.elements,
        num(m.k_table2),
        num(m.f_table4_kn),
        factor
    );
    let _ = writeln!(md);
    let _ = writeln!(
        md,
        "| quantity | at Table 2's k | implied by Table 4's {} kN |",
        num(m.f_table4_kn)
    );
    let _ = writeln!(md, "|---|---|---|");
    let _ = writeln!(
        md,
        "| element stiffness k (N/m) | {} | {} |",
        num(m.k_table2),
        num(m.k_table2 * factor)
    );
    let _ = writeln!(
        md,
        "| F(3.8 mm), rate-independent (kN) | {} | {} |",
        num(m.f_elastic_kn),
        num(m.f_table4_kn)
    );
    let _ = writeln!(
        md,
        "| E_aff, affine (MPa) | {} | {} |",
        num(1e-6 * e.affine_pa),
        num(1e-6 * e.affine_pa * factor)
    );
    let _ = writeln!(
        md,
        "| E, uniaxial compression (MPa) | {} | {} |",
        num(1e-6 * e.uniaxial_pa),
        num(1e-6 * e.uniaxial_pa * factor)
    );
    let _ = writeln!(
        md,
        "| network Poisson ratio (uniaxial) | {} | same |",
        num(e.poisson_ratio)
    );
    let _ = writeln!(md);
    let _ = writeln!(
        md,
        "So Table 2's element stiffness makes a specimen of about {:.0} MPa, and Table 4's force asks for about {:.0} MPa: \
         the factor {:.2} between them is the paper's Table 2 / Table 4 inconsistency (the declared Marshall calibration \
         `marshall.modulus_factor` absorbs it). Typical moduli of AC 16 at 60 °C under the Marshall loading rate are not \
         compared here: no source for them is at hand.",
        1e-6 * e.uniaxial_pa,
        1e-6 * e.uniaxial_pa * factor,
        factor
    );
}

/// Extension (issue 13): the graded AC 16 preset, from docs/graded.json.
fn graded(md: &mut String, d: &ReportData) {
    let _ = writeln!(md);
    let _ = writeln!(md, "## Beyond the paper: a graded AC 16 specimen");
    let _ = writeln!(md);
    let _ = writeln!(
        md,
        "Extension (issue 13), information, no verdict: `scenarios/graded-ac16.yaml` — the AC 16 curve down to the cut-off, \
         whole particles in the mould at the volume fraction the mix volumetrics give, the weighted (power) Delaunay \
         triangulation, each element from its own two particles with their eqn (3) films (docs/model.md). The report reads \
         `docs/graded.json`, written by `cargo bench --bench graded -- --write` (its runs take minutes; the machine and date \
         are in docs/performance.md). Figure: [graded_curve.svg](graded_curve.svg)."
    );
    let _ = writeln!(md);
    let Some(g) = &d.graded else {
        let _ = writeln!(md, "**Not run** — no results file `docs/graded.json`.");
        return;
    };
    let arr = |k: &str| g[k].as_array().cloned().unwrap_or_default();
    let f = |v: &serde_json::Value| v.as_f64().map_or("—".to_owned(), num);
    let _ = writeln!(
        md,
        "| cut-off (mm) | particles | elements | φ from the mix | φ reached | worst sieve difference (points) | specimen (s) | Marshall (s) | solver | F(3.8 mm) (kN) | stage-II angle (°) |"
    );
    let _ = writeln!(md, "|---|---|---|---|---|---|---|---|---|---|---|");
    for r in arr("cutoffs") {
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
            f(&r["cutoff_mm"]),
            r["particles"],
            r["elements"],
            f(&r["volume_fraction_derived"]),
            f(&r["volume_fraction_reached"]),
            f(&r["sieve_worst_points"]),
            f(&r["specimen_s"]),
            f(&r["marshall_s"]),
            r["solver"].as_str().unwrap_or("?"),
            f(&r["force_at_3_8mm_kn"]),
            f(&r["tangent_angle_deg"])
        );
    }
    let _ = writeln!(md);
    let _ = writeln!(md, "What each change does at 1 mm (seed 2014):");
    let _ = writeln!(md);
    let _ = writeln!(md, "| network | elements | F(3.8 mm) (kN) |");
    let _ = writeln!(md, "|---|---|---|");
    for r in arr("variants") {
        let _ = writeln!(
            md,
            "| {} | {} | {} |",
            cell(r["variant"].as_str().unwrap_or("?")),
            r["elements"],
            f(&r["force_at_3_8mm_kn"])
        );
    }
    let _ = writeln!(md);
    let _ = writeln!(md, "Seed ensemble of the 1 mm preset:");
    let _ = writeln!(md);
    let _ = writeln!(md, "| quantity | mean | sd | 95 % interval of the mean |");
    let _ = writeln!(md, "|---|---|---|---|");
    for r in arr("ensemble") {
        let ci = r["ci95"].as_array().cloned().unwrap_or_default();
        let _ = writeln!(
            md,
            "| {} | {} | {} | [{}, {}] |",
            r["name"].as_str().unwrap_or("?"),
            f(&r["mean"]),
            f(&r["sd"]),
            ci.first().map_or("—".into(), f),
            ci.get(1).map_or("—".into(), f)
        );
    }
    let _ = writeln!(md);
    let _ = writeln!(md, "Network modulus:");
    let _ = writeln!(md);
    let _ = writeln!(
        md,
        "| specimen | E_aff (MPa) | E uniaxial (MPa) | Poisson ratio |"
    );
    let _ = writeln!(md, "|---|---|---|---|");
    for r in arr("moduli") {
        let mpa = |k: &str| r[k].as_f64().map_or("—".to_owned(), |v| num(1e-6 * v));
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} |",
            cell(r["specimen"].as_str().unwrap_or("?")),
            mpa("affine_pa"),
            mpa("uniaxial_pa"),
            f(&r["poisson_ratio"])
        );
    }
}

/// Frictionless rigid heads in the engines (issue 15), from docs/crosscheck-heads.json.
fn crosscheck_heads(md: &mut String, d: &ReportData) {
    let _ = writeln!(md);
    let _ = writeln!(md, "### Frictionless rigid heads");
    let _ = writeln!(md);
    let _ = writeln!(
        md,
        "Our rigid heads with normal contact only (`marshall.head_contact: frictionless`; small strain, exact unilateral \
         contact) against penalty heads in the engines: LAMMPS a cylinder about the moving axis (its law in `fix addforce` \
         variables; `fix wall/region` freezes its energy in this LAMMPS), YADE one frictionless facet per candidate, laid \
         tangent to its moved cylinder at the particle. A 150-particle specimen (the paper's particles and element density, 50 × 30 mm, heads of \
         25 mm, eight particles seated per head), the Table 2 element, six increments to 0.3 mm (YADE: three, to 0.05 mm, before any \
         particle enters). LAMMPS runs at wall stiffnesses 10², 10³, 10⁴ × k, YADE at 10, 10², 10³ × k (its relaxation \
         slows with the wall); the force is extrapolated to a rigid wall (Richardson on the two stiffest, error \
         bounded by the same on the two softest), and the engine's F/u drift over the increments before any contact enters \
         gives the small-strain difference g·u. Required at each increment: |F∞ − F| ≤ 2 (extrapolation + g·u) F, and the \
         contact count on each head equal to ours at every wall. Both engines start each increment from our solution there \
         (docs/crosscheck.md says why and what that leaves them to find). Results file `docs/crosscheck-heads.json`, written by \
         `cargo bench --bench crosscheck -- --heads --write`; `tests/crosscheck_heads.rs` re-runs it in CI."
    );
    let _ = writeln!(md);
    let Some(rows) = &d.crosscheck_heads else {
        let _ = writeln!(
            md,
            "**Not run** — no results file `docs/crosscheck-heads.json`; no engine agreement of the heads is claimed."
        );
        return;
    };
    let _ = writeln!(
        md,
        "| engine | version | u (mm) | ours (N) | engine, rigid wall (N) | rel. difference | extrapolation | small strain | required | contacts ours | contacts engine |"
    );
    let _ = writeln!(md, "|---|---|---|---|---|---|---|---|---|---|---|");
    for c in rows.as_array().map(Vec::as_slice).unwrap_or(&[]) {
        for r in c["rows"].as_array().map(Vec::as_slice).unwrap_or(&[]) {
            let g = |k: &str| r[k].as_f64().unwrap_or(f64::NAN);
            let pair = |k: &str| {
                format!(
                    "{} / {}",
                    r[k][0].as_u64().unwrap_or(0),
                    r[k][1].as_u64().unwrap_or(0)
                )
            };
            let _ = writeln!(
                md,
                "| {} | {} | {} | {:.6} | {:.6} | {:.2e} | {:.1e} | {:.1e} | {:.1e} | {} | {} |",
                c["engine"].as_str().unwrap_or("?"),
                c["version"].as_str().unwrap_or("?"),
                num(g("u_mm")),
                g("ours"),
                g("extrapolated"),
                g("rel_diff"),
                g("extrapolation"),
                g("small_strain"),
                g("tolerance"),
                pair("ours_contacts"),
                pair("engine_contacts")
            );
        }
    }
    let _ = writeln!(md);
    for c in rows.as_array().map(Vec::as_slice).unwrap_or(&[]) {
        let _ = writeln!(
            md,
            "* {}: small-strain drift g = {:.1} per metre (fitted over {} increments), worst difference / required {:.2}, converged {}, contacts equal {}: **{}**.",
            c["engine"].as_str().unwrap_or("?"),
            c["drift_per_m"].as_f64().unwrap_or(f64::NAN),
            c["drift_increments"],
            c["worst_ratio"].as_f64().unwrap_or(f64::NAN),
            c["converged"],
            c["contacts_equal"],
            if c["pass"].as_bool() == Some(true) {
                "pass"
            } else {
                "NOT passed"
            }
        );
    }
}

/// The whole loading curve in the engines (issue 15), from docs/crosscheck-curve.json.
fn crosscheck_curve(md: &mut String, d: &ReportData) {
    let _ = writeln!(md);
    let _ = writeln!(md, "### The whole loading curve");
    let _ = writeln!(md);
    let _ = writeln!(
        md,
        "Our co-rotational Marshall curve of the paper's specimen, and the same network loaded along the \
         same increments in LAMMPS (displace, minimise, shrink-wrapped box) and YADE (move, relax), each increment with the springs \
         our step used (new `bond_coeff` lines, or YADE's `kn` and `unp`, when they change). The engines re-solve each increment's \
         large-displacement equilibrium; the viscoelastic update of the springs is ours alone. Results file \
         `docs/crosscheck-curve.json`, written by `cargo bench --bench crosscheck -- --curve --write`; \
         `tests/crosscheck_curve.rs` re-runs LAMMPS on all three element laws and YADE on two of them in CI (`.ci/run` installs the engines \
         and sets `REQUIRE_ENGINES=1`). Figure: [crosscheck_curve.svg](crosscheck_curve.svg)."
    );
    let _ = writeln!(md);
    let Some(rows) = &d.crosscheck_curve else {
        let _ = writeln!(
            md,
            "**Not run** — no results file `docs/crosscheck-curve.json`; no engine agreement along the curve is claimed."
        );
        return;
    };
    let _ = writeln!(
        md,
        "| case | engine | version | increments | to (mm) | worst rel. force | rel. displacement (last) | required | pass |"
    );
    let _ = writeln!(md, "|---|---|---|---|---|---|---|---|---|");
    for r in rows.as_array().map(Vec::as_slice).unwrap_or(&[]) {
        let g = |k: &str| r[k].as_f64().unwrap_or(f64::NAN);
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {} | {:.2e} | {:.2e} | {:e} | {} |",
            cell(r["case"].as_str().unwrap_or("?")),
            r["engine"].as_str().unwrap_or("?"),
            r["version"].as_str().unwrap_or("?"),
            r["points"],
            num(g("u_mm")),
            g("worst_rel_force"),
            g("rel_displacement"),
            g("tolerance"),
            if r["pass"].as_bool() == Some(true) {
                "yes"
            } else {
                "NO"
            }
        );
    }
}

/// Extension (issue 14): stage III of the canonical specimen and the
/// indirect tensile test, with the failure defaults (declared assumptions).
fn failure(md: &mut String, d: &ReportData) {
    let fs = &d.failure;
    let c = &d.scenario.failure;
    let _ = writeln!(md);
    let _ = writeln!(
        md,
        "## Beyond the paper: stage III and the indirect tensile test"
    );
    let _ = writeln!(md);
    let _ = writeln!(
        md,
        "Extension (issue 14), information, no paper verdict: the canonical specimen with element failure switched on \
         (`failure.law`; docs/model.md \"Failure\"). The strength parameters are declared assumptions, not measured and \
         not fitted: σ_t = {} Pa on the elements' Voronoi-consistent areas, G_f = {} J/m² (linear softening, {} teeth), \
         no strength scatter, stone-on-stone contacts {}. Figures: [failure_curves.svg](failure_curves.svg), \
         [crack_pattern.svg](crack_pattern.svg) (Marshall, brittle), [its_crack_pattern.svg](its_crack_pattern.svg) \
         (indirect tensile test, brittle).",
        num(c.tensile_strength_pa),
        num(c.fracture_energy_j_per_m2),
        c.teeth,
        if c.stone_contact {
            "on"
        } else {
            "off (the default: docs/limitations.md)"
        }
    );
    let _ = writeln!(md);
    let _ = writeln!(
        md,
        "| run | peak (kN) | stability (kN) | flow (mm) | quotient (kN/mm) | broken elements (at the peak) | curve ends at (mm) |"
    );
    let _ = writeln!(md, "|---|---|---|---|---|---|---|");
    for (label, s, _) in &fs.marshall {
        if let Some(f) = &s.failure {
            let _ = writeln!(
                md,
                "| Marshall, {label} | {} | {} | {} | {} | {} ({}) | {} |",
                num(f.peak_force_kn),
                num(f.stability_kn),
                num(f.flow_mm),
                num(f.quotient_kn_per_mm),
                f.broken_elements,
                f.broken_at_peak,
                num(f.end_displacement_mm)
            );
        }
    }
    let its = &fs.its.0;
    if let (Some(i), Some(f)) = (&its.its, &its.failure) {
        let _ = writeln!(
            md,
            "| indirect tensile test (EN 12697-23), brittle, {} °C, {} mm strips | {} | — | {} (at the peak) | — | {} ({}) | {} |",
            crate::numfmt::fmt_num(i.temperature_c),
            crate::numfmt::fmt_num(i.strip_width_mm),
            num(i.peak_force_kn),
            num(i.displacement_at_peak_mm),
            f.broken_elements,
            f.broken_at_peak,
            num(f.end_displacement_mm)
        );
        let _ = writeln!(md);
        let _ = writeln!(
            md,
            "Indirect tensile strength ITS = 2P/(π D h) = **{} MPa** (brittle).",
            num(i.its_mpa)
        );
    }
    let _ = writeln!(md);
    let _ = writeln!(
        md,
        "Brittle, {} seeds (specimen seeds {}–{}; `marshall --seeds`, and `its --seeds` for its_mpa): mean ± sd (95 % interval of the mean).",
        fs.ensemble.first().map_or(0, |s| s.values.len()),
        d.scenario.specimen.seed,
        d.scenario.specimen.seed + fs.ensemble.first().map_or(1, |s| s.values.len() as u64) - 1
    );
    let _ = writeln!(md);
    let _ = writeln!(md, "| value | mean | sd | 95 % interval |");
    let _ = writeln!(md, "|---|---|---|---|");
    for s in &fs.ensemble {
        let _ = writeln!(
            md,
            "| {} | {} | {} | [{}, {}] |",
            s.name,
            num(s.mean),
            num(s.sd),
            num(s.ci95_low),
            num(s.ci95_high)
        );
    }
    let _ = writeln!(md);
    let physical = d.scenario.marshall.physical_point;
    let stability = fs
        .ensemble
        .iter()
        .find(|s| s.name == "stability_kn")
        .map_or(f64::NAN, |s| s.mean);
    let _ = writeln!(
        md,
        "For comparison, the only published value for this mix at hand is the paper's own physical Marshall test (§6): \
         {} kN at {} mm — a force at the standard's flow limit, not a stability. With the assumed strengths the \
         virtual stability (brittle, seed mean) is {} of it: these strengths are not the bridges' real ones, and σ_t \
         would have to be fitted (a declared calibration) before any stability is claimed.",
        crate::numfmt::fmt_num(physical[1]),
        crate::numfmt::fmt_num(physical[0]),
        crate::numfmt::fmt_num((stability / physical[1] * 100.0).round() / 100.0)
    );
    let _ = writeln!(md);
    let pct = |a: usize, b: usize| {
        crate::numfmt::fmt_num((1000.0 * a as f64 / b.max(1) as f64).round() / 10.0)
    };
    // A run's broken elements in the band over the elements' own share there;
    // from 1.5 on the report calls them concentrated along the loaded diameter.
    let verdict = |b: &crate::report::compute::CrackBand| {
        let Some(r) = b.concentration() else {
            return "not located: no element broke".to_owned();
        };
        let r_txt = crate::numfmt::fmt_num((100.0 * r).round() / 100.0);
        if r >= 1.5 {
            format!(
                "concentrated along the loaded diameter ({r_txt} times the elements' own share)"
            )
        } else {
            format!(
                "spread over the face ({r_txt} times the elements' own share, below the 1.5 this report calls concentrated)"
            )
        }
    };
    let [m, i] = fs.bands;
    let _ = writeln!(
        md,
        "Where the cracks run (brittle, at the end of each curve; crack_pattern.svg, its_crack_pattern.svg): of the \
         broken elements, {} of {} ({} %) in the Marshall test and {} of {} ({} %) in the indirect tensile test have \
         their midpoint in the middle third of the loaded face (|x| < D/6, the loading along z at x = 0), which holds \
         {} % of all elements. The indirect tensile test's are {}; the Marshall test's are {}.",
        m.broken_in_band,
        m.broken,
        pct(m.broken_in_band, m.broken),
        i.broken_in_band,
        i.broken,
        pct(i.broken_in_band, i.broken),
        crate::numfmt::fmt_num((1000.0 * m.all_share).round() / 10.0),
        verdict(&i),
        verdict(&m)
    );
    let _ = writeln!(md);
}
