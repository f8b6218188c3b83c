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

/// The scenario spelling of a unit enum variant (e.g. `rigid_heads`).
fn serde_plain<T: serde::Serialize>(v: &T) -> String {
    serde_json::to_value(v)
        .ok()
        .and_then(|j| j.as_str().map(str::to_owned))
        .unwrap_or_default()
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
    let _ = writeln!(md, "## Limitations");
    let _ = writeln!(md);
    let _ = writeln!(
        md,
        "No tangential interaction between particles, no plasticity or stage III, rigid heads without slip and in small strain only: [docs/limitations.md](../limitations.md)."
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
            serde_plain(&o.boundary),
            serde_plain(&o.geometry),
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
            g("ours_force"),
            g("engine_force"),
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
