//! Seed ensembles: the same scenario on N specimens (seeds s, s+1, …),
//! with mean, sample standard deviation and a 95 % confidence interval of the
//! mean (Student t) of every summary value.

use super::{PipelineError, simulate};
use crate::scenario::Scenario;
use serde::Serialize;

/// Statistics of one value.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Stat {
    /// Name.
    pub name: &'static str,
    /// Mean.
    pub mean: f64,
    /// Sample standard deviation.
    pub sd: f64,
    /// 95 % interval of the mean, lower.
    pub ci95_low: f64,
    /// 95 % interval of the mean, upper.
    pub ci95_high: f64,
    /// Values per seed.
    pub values: Vec<f64>,
    /// The specimen seed of each value.
    pub seeds: Vec<u64>,
    /// With failure: did each member's force fall below
    /// `failure.stop_fraction` of its peak before its curve ended? Where
    /// not, its stability and flow are the largest force seen and its
    /// displacement: lower bounds.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub post_peak_drop: Option<Vec<bool>>,
}

/// Two-sided 95 % (upper 97.5 %) Student t quantiles for 1 … 30 degrees
/// of freedom, to 9 digits (checked against a numerical integration of the
/// density to 6 digits at 1, 2, 3, 10 and 30, and at 30 against the
/// expansion of [`t975`] to 1e-7).
const T975: [f64; 30] = [
    12.706_204_7,
    4.302_652_73,
    3.182_446_31,
    2.776_445_11,
    2.570_581_84,
    2.446_911_85,
    2.364_624_25,
    2.306_004_14,
    2.262_157_16,
    2.228_138_85,
    2.200_985_16,
    2.178_812_83,
    2.160_368_66,
    2.144_786_69,
    2.131_449_55,
    2.119_905_30,
    2.109_815_58,
    2.100_922_04,
    2.093_024_05,
    2.085_963_45,
    2.079_613_84,
    2.073_873_07,
    2.068_657_61,
    2.063_898_56,
    2.059_538_55,
    2.055_529_44,
    2.051_830_52,
    2.048_407_14,
    2.045_229_64,
    2.042_272_46,
];

/// The upper 97.5 % Student t quantile for `df` ≥ 1 degrees of freedom:
/// [`T975`] up to 30, beyond it the Cornish–Fisher expansion in 1/df about
/// the normal quantile z = 1.959963984540054 (the asymptotic expansion of
/// Abramowitz & Stegun §26.7; below 1e-7 from the quantile at df ≥ 30).
fn t975(df: usize) -> f64 {
    if let Some(t) = T975.get(df.wrapping_sub(1)) {
        return *t;
    }
    let z: f64 = 1.959_963_984_540_054;
    #[allow(
        clippy::cast_precision_loss,
        reason = "degrees of freedom of an ensemble, far below 2^52"
    )]
    let v = df as f64;
    let (z3, z5, z7, z9) = (z.powi(3), z.powi(5), z.powi(7), z.powi(9));
    z + (z3 + z) / (4.0 * v)
        + (5.0 * z5 + 16.0 * z3 + 3.0 * z) / (96.0 * v * v)
        + (3.0 * z7 + 19.0 * z5 + 17.0 * z3 - 15.0 * z) / (384.0 * v.powi(3))
        + (79.0 * z9 + 776.0 * z7 + 1482.0 * z5 - 1920.0 * z3 - 945.0 * z) / (92160.0 * v.powi(4))
}

/// Mean, sd and 95 % interval of `v`, the values of `seeds`.
pub fn stat(name: &'static str, v: Vec<f64>, seeds: &[u64]) -> Stat {
    let n = v.len() as f64;
    let mean = v.iter().sum::<f64>() / n;
    let sd = if v.len() > 1 {
        (v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt()
    } else {
        0.0
    };
    let t = if v.len() > 1 { t975(v.len() - 1) } else { 0.0 };
    let h = t * sd / n.sqrt();
    Stat {
        name,
        mean,
        sd,
        ci95_low: mean - h,
        ci95_high: mean + h,
        values: v,
        seeds: seeds.to_vec(),
        post_peak_drop: None,
    }
}

/// Run `n` seeds starting at the scenario's seed; `progress(k)` is called after each.
///
/// # Errors
///
/// `PipelineError` when the specimen, the network or the Marshall run fails, the run cannot fit in memory, or an iteration does not converge.
pub fn ensemble(
    sc: &Scenario,
    n: usize,
    mut progress: impl FnMut(usize),
) -> Result<Vec<Stat>, PipelineError> {
    let mut f38 = Vec::new();
    let mut slope = Vec::new();
    let mut angle = Vec::new();
    // With failure: stability, flow, quotient, elements broken.
    let mut stage3: [Vec<f64>; 4] = Default::default();
    let mut drops = Vec::new();
    let seeds = members(sc, n, |k, s| {
        let o = simulate(s)?;
        if let Some(f) = o.summary.force_at_3_8mm_kn {
            f38.push(f);
        }
        slope.push(o.summary.stage2_slope_kn_per_mm);
        angle.push(o.summary.tangent_angle_deg);
        if let Some(f) = &o.summary.failure {
            for (v, x) in stage3.iter_mut().zip([
                f.stability_kn,
                f.flow_mm,
                f.quotient_kn_per_mm,
                f64::from(f.broken_elements),
            ]) {
                v.push(x);
            }
            drops.push(f.post_peak_drop);
        }
        progress(k + 1);
        Ok(())
    })?;
    let mut out = Vec::new();
    // F(3.8 mm) only where every curve reaches 3.8 mm.
    if f38.len() == n {
        out.push(stat("force_at_3_8mm_kn", f38, &seeds));
    }
    out.push(stat("stage2_slope_kn_per_mm", slope, &seeds));
    out.push(stat("tangent_angle_deg", angle, &seeds));
    if stage3[0].len() == n {
        let [a, b, c, d] = stage3;
        for (name, v) in [
            ("stability_kn", a),
            ("flow_mm", b),
            ("quotient_kn_per_mm", c),
            ("broken_elements", d),
        ] {
            out.push(Stat {
                post_peak_drop: Some(drops.clone()),
                ..stat(name, v, &seeds)
            });
        }
    }
    Ok(out)
}

/// The indirect tensile test ([`super::simulate_its`]) on `n` specimens
/// (seeds s, s+1, …; EN 12697-23 tests a set of specimens): the ITS, its peak
/// force and the displacement at it, each member's `post_peak_drop`.
///
/// # Errors
///
/// `PipelineError` when failure is off, a member's run fails, or the seeds wrap.
pub fn its_ensemble(
    sc: &Scenario,
    n: usize,
    mut progress: impl FnMut(usize),
) -> Result<Vec<Stat>, PipelineError> {
    super::its_needs_failure(sc)?;
    let mut v: [Vec<f64>; 3] = Default::default();
    let mut drops = Vec::new();
    let seeds = members(sc, n, |k, s| {
        let (_, o) = super::simulate_its(s)?;
        if let Some(i) = &o.summary.its {
            for (v, x) in v
                .iter_mut()
                .zip([i.its_mpa, i.peak_force_kn, i.displacement_at_peak_mm])
            {
                v.push(x);
            }
            drops.push(i.post_peak_drop);
        }
        progress(k + 1);
        Ok(())
    })?;
    let [a, b, c] = v;
    Ok([
        ("its_mpa", a),
        ("peak_force_kn", b),
        ("displacement_at_peak_mm", c),
    ]
    .into_iter()
    .map(|(name, v)| Stat {
        post_peak_drop: Some(drops.clone()),
        ..stat(name, v, &seeds)
    })
    .collect())
}

/// Run `member(k, scenario)` for the seeds s, s+1, … of `n` members (an
/// error names its seed); returns the seeds.
fn members(
    sc: &Scenario,
    n: usize,
    mut member: impl FnMut(usize, &Scenario) -> Result<(), PipelineError>,
) -> Result<Vec<u64>, PipelineError> {
    let first = sc.specimen.seed;
    let seeds: Vec<u64> = match (n as u64)
        .checked_sub(1)
        .and_then(|last| first.checked_add(last))
    {
        Some(_) => (0..n as u64).map(|k| first + k).collect(),
        None => {
            return Err(PipelineError::Marshall(
                crate::material::RangeError::choice(
                    "specimen.seed",
                    &first.to_string(),
                    format!(
                        "[0, {}] with --seeds {n} (the seeds s, s+1, ... must not wrap past {})",
                        u64::MAX - (n as u64).saturating_sub(1),
                        u64::MAX
                    ),
                )
                .into(),
            ));
        }
    };
    for (k, &seed) in seeds.iter().enumerate() {
        let mut s = sc.clone();
        s.specimen.seed = seed;
        member(k, &s).map_err(|e| PipelineError::Member {
            seed,
            member: k + 1,
            of: n,
            source: Box::new(e),
        })?;
    }
    Ok(seeds)
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_t_quantiles_join_their_expansion() {
        // A&S Table 26.10 at 40, 60, 120 degrees of freedom, and one past
        // the table's last row, against the expansion.
        for (df, t) in [(40, 2.021_075_39), (60, 2.000_297_82), (120, 1.979_930_41)] {
            assert!(
                (super::t975(df) - t).abs() < 1e-7,
                "{df}: {}",
                super::t975(df)
            );
        }
        assert!((super::t975(31) - 2.039_513_45).abs() < 1e-7);
        assert!((super::t975(2) - 4.302_652_73).abs() < 1e-15);
    }
}
