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

/// Two-sided 97.5 % Student t quantiles for 1 … 30 degrees of freedom.
const T975: [f64; 30] = [
    12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228, 2.201, 2.179, 2.160,
    2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064, 2.060, 2.056,
    2.052, 2.048, 2.045, 2.042,
];

/// Mean, sd and 95 % interval of `v`, the values of `seeds`.
pub fn stat(name: &'static str, v: Vec<f64>, seeds: &[u64]) -> Stat {
    let n = v.len() as f64;
    let mean = v.iter().sum::<f64>() / n;
    let sd = if v.len() > 1 {
        (v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt()
    } else {
        0.0
    };
    let t = if v.len() > 1 {
        T975.get(v.len() - 2).copied().unwrap_or(1.960)
    } else {
        0.0
    };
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
