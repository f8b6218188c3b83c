//! Summary values of a Marshall curve (§5.1, Fig 8, Fig 13, Tables 3 and 4).

use super::run::Curve;
use serde::Serialize;

/// What `summary.json` holds.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Summary {
    /// Force at 3.8 mm, kN (Table 4; linear interpolation between steps);
    /// `null` when the curve ends before 3.8 mm.
    pub force_at_3_8mm_kn: Option<f64>,
    /// Least-squares slope of F(u) over the stage-II window, kN/mm.
    pub stage2_slope_kn_per_mm: f64,
    /// The window, mm.
    pub stage2_window_mm: [f64; 2],
    /// Tangential angle α = atan(slope in kN/mm), degrees (Table 3).
    pub tangent_angle_deg: f64,
    /// Secant stiffness F(3.8)/3.8, kN/mm (`null` with F(3.8 mm)).
    pub secant_kn_per_mm: Option<f64>,
    /// Peak force (Marshall stability), kN, where the curve has an interior maximum.
    pub peak_force_kn: Option<f64>,
    /// Displacement at the peak (flow), mm.
    pub flow_mm: Option<f64>,
    /// Largest |F_top − F_bottom| / F_top over the curve (equilibrium check).
    pub head_force_mismatch: f64,
    /// Steps.
    pub steps: usize,
    /// Nodes on the (upper, lower) head at the end of the curve.
    pub head_contacts: [usize; 2],
    /// The linear solves of the run: solver kind, unknowns, iterations and
    /// final relative residual (iterative), setups.
    pub solver: crate::solver::SolveStats,
}

/// Force (kN) at displacement `u_mm` by linear interpolation.
pub fn force_at(c: &Curve, u_mm: f64) -> Option<f64> {
    let u = u_mm * 1e-3;
    for k in 1..c.u.len() {
        if u <= c.u[k] * (1.0 + 1e-12) {
            let w = ((u - c.u[k - 1]) / (c.u[k] - c.u[k - 1])).clamp(0.0, 1.0);
            return Some(1e-3 * (c.f_top[k - 1] + w * (c.f_top[k] - c.f_top[k - 1])));
        }
    }
    None
}

/// Summarise a curve.
pub fn summarize(c: &Curve, window_mm: [f64; 2]) -> Summary {
    let f38 = force_at(c, 3.8);
    let (mut sx, mut sy, mut sxx, mut sxy, mut n) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for k in 0..c.u.len() {
        let x = c.u[k] * 1e3;
        if x >= window_mm[0] - 1e-12 && x <= window_mm[1] + 1e-12 {
            let y = c.f_top[k] * 1e-3;
            sx += x;
            sy += y;
            sxx += x * x;
            sxy += x * y;
            n += 1.0;
        }
    }
    let slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
    let mut peak = None;
    for k in 1..c.f_top.len().saturating_sub(1) {
        if c.f_top[k] > c.f_top[k - 1] && c.f_top[k] >= c.f_top[k + 1] {
            peak = Some(k);
            break;
        }
    }
    let mismatch = c
        .f_top
        .iter()
        .zip(&c.f_bottom)
        .skip(1)
        // Exactly equal (both zero before the heads touch): no mismatch.
        .map(|(a, b)| {
            #[allow(clippy::float_cmp, reason = "an exact tie, not a tolerance")]
            let same = a == b;
            if same { 0.0 } else { ((a - b) / a).abs() }
        })
        .fold(0.0, f64::max);
    Summary {
        force_at_3_8mm_kn: f38,
        stage2_slope_kn_per_mm: slope,
        stage2_window_mm: window_mm,
        tangent_angle_deg: libm::atan(slope).to_degrees(),
        secant_kn_per_mm: f38.map(|f| f / 3.8),
        peak_force_kn: peak.map(|k| c.f_top[k] * 1e-3),
        flow_mm: peak.map(|k| c.u[k] * 1e3),
        head_force_mismatch: mismatch,
        steps: c.u.len() - 1,
        head_contacts: c.contacts.last().copied().unwrap_or_default(),
        solver: c.solver.clone(),
    }
}
