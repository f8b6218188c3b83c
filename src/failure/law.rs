//! The post-peak law of one connection element (extension beyond the paper,
//! issue 14), in the sequentially linear form of Rots, Belletti &
//! Invernizzi (2008), Eng. Fract. Mech. 75:590–614: the element is linear
//! between events; an event lowers its secant stiffness one tooth of a
//! saw-tooth that follows the softening envelope.
//!
//! ```text
//!   f                                 the envelope (linear softening):
//!   f_t ●                              f = f_t (δ_e − δ)/(δ_e − δ₀), δ₀ = f_t/k₀
//!       |╲●  teeth: secant k_i = s_i k₀,
//!       | ╲ ●       strength f_i on the envelope,
//!       |  ╲  ●     δ_i = δ₀ + i (δ_e − δ₀)/N, i = 0 … N−1
//!       |   ╲   ●
//!       +----+----+-----● δ_e   δ
//!            δ₀
//! ```
//!
//! * `brittle`: one tooth: at f_t the stiffness drops to the residual
//!   s_N = `residual_fraction`.
//! * `linear_softening`: N teeth; the envelope's end δ_e is chosen so that
//!   the saw-tooth dissipates exactly G_f A_e when the element is driven to
//!   failure at a fixed elongation rate (a single bar under displacement
//!   control, `tests/failure_closed_form.rs`), with
//!   D = Σ_i ½ δ_i² (k_i − k_{i+1}) (the area between consecutive secants).
//!   The length regularisation: the ultimate elongation of the matching
//!   envelope, δ_f = 2 G_f A_e / f_t, does not depend on the element length,
//!   so a crack crossing elements of total area A dissipates G_f A whatever
//!   the network's resolution.
//!
//! Damage ω = 1 − s_i is irreversible: the tooth index only grows.

/// The post-peak law.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Law {
    /// No failure: the elements stay linear (the paper's model).
    None,
    /// At the tensile limit the element breaks (its stiffness falls to the residual).
    Brittle,
    /// Linear softening regularised by the fracture energy G_f (saw-tooth of `teeth` teeth).
    LinearSoftening,
}

impl Law {
    /// The law's name as the scenario spells it (`failure.law`).
    pub fn name(self) -> &'static str {
        match self {
            Law::None => "none",
            Law::Brittle => "brittle",
            Law::LinearSoftening => "linear_softening",
        }
    }
}

/// Why no saw-tooth fits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Softening {
    /// δ_f ≤ δ₀ (or fewer than two teeth).
    SnapBack,
    /// x_f beyond `max_x_f`, the most these teeth and residual can dissipate.
    TooTough {
        /// The largest x_f that fits.
        max_x_f: f64,
    },
}

/// The saw-tooth of one element, in units of its own f_t and δ₀ = f_t/k₀:
/// tooth i has secant factor s_i and strength y_i f_t.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Teeth {
    /// Number of teeth N (1: brittle).
    pub n: u16,
    /// δ_e/δ₀ (the end of the envelope; 1 for brittle).
    pub x_end: f64,
    /// Residual secant factor after the last tooth.
    pub residual: f64,
}

impl Teeth {
    /// The brittle law: one tooth.
    pub fn brittle(residual: f64) -> Self {
        Self {
            n: 1,
            x_end: 1.0,
            residual,
        }
    }

    /// Linear softening with `n` teeth whose dissipated energy, in units of
    /// f_t δ₀, is x_f/2 (x_f = δ_f/δ₀ = 2 G_f A k₀ / f_t², > 1).
    ///
    /// # Errors
    ///
    /// [`Softening::SnapBack`] when x_f ≤ 1 (the element would snap back:
    /// brittle at best) or n < 2 (one tooth cannot dissipate more than the
    /// brittle triangle); [`Softening::TooTough`] when no saw-tooth of `n`
    /// teeth whose last secant stays above `residual` dissipates that much
    /// (more teeth or a smaller residual would).
    pub fn softening(n: u16, x_f: f64, residual: f64) -> Result<Self, Softening> {
        if !(x_f.is_finite() && x_f > 1.0) || n < 2 {
            return Err(Softening::SnapBack);
        }
        let target = 0.5 * x_f;
        let d = |x_end: f64| Self { n, x_end, residual }.dissipation();
        // The last secant s_{n−1} = 1/(n x_{n−1}) must stay above the
        // residual (else the last event would stiffen the element):
        // x_end < 1 + (1/(n r) − 1) n/(n − 1). Below that bound D grows with x_end.
        let nf = f64::from(n);
        let cap = 1.0 + (1.0 / (nf * residual) - 1.0) * nf / (nf - 1.0);
        let hi_max = 1.0 + (cap - 1.0) * (1.0 - 1e-9);
        let (mut lo, mut hi) = (1.0, (2.0 * x_f + 2.0).min(hi_max));
        while d(hi) < target {
            if hi >= hi_max {
                return Err(Softening::TooTough {
                    max_x_f: 2.0 * d(hi_max),
                });
            }
            hi = (2.0 * hi).min(hi_max);
        }
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if d(mid) < target {
                lo = mid;
            } else {
                hi = mid;
            }
            if hi - lo <= 1e-15 * hi {
                break;
            }
        }
        Ok(Self {
            n,
            x_end: 0.5 * (lo + hi),
            residual,
        })
    }

    /// Elongation δ_i/δ₀ and strength f_i/f_t of tooth i (< n).
    pub fn tooth(&self, i: u16) -> (f64, f64) {
        let x = 1.0 + f64::from(i) * (self.x_end - 1.0) / f64::from(self.n);
        let y = if self.x_end > 1.0 {
            (self.x_end - x) / (self.x_end - 1.0)
        } else {
            1.0
        };
        (x, y)
    }

    /// Secant factor s_i = k_i/k₀ of tooth i (i = n: the residual).
    pub fn factor(&self, i: u16) -> f64 {
        if i >= self.n {
            self.residual
        } else {
            let (x, y) = self.tooth(i);
            y / x
        }
    }

    /// Strength f_i/f_t of tooth i (`inf` once broken).
    pub fn strength(&self, i: u16) -> f64 {
        if i >= self.n {
            f64::INFINITY
        } else {
            self.tooth(i).1
        }
    }

    /// Energy the saw-tooth dissipates from intact to broken, in units of
    /// f_t δ₀: Σ_i ½ x_i² (s_i − s_{i+1}).
    pub fn dissipation(&self) -> f64 {
        (0..self.n)
            .map(|i| {
                let (x, _) = self.tooth(i);
                0.5 * x * x * (self.factor(i) - self.factor(i + 1))
            })
            .sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn brittle_dissipates_the_triangle() {
        let t = Teeth::brittle(0.0);
        assert!((t.dissipation() - 0.5).abs() < 1e-15);
        assert!(t.strength(1).is_infinite());
    }

    #[test]
    fn softening_teeth_dissipate_g_f_a() {
        for n in [2, 5, 10, 40] {
            for x_f in [1.5, 4.0, 30.0] {
                let t = Teeth::softening(n, x_f, 1e-6).unwrap();
                assert!(
                    (t.dissipation() - 0.5 * x_f).abs() < 1e-12 * x_f,
                    "{n} {x_f}"
                );
                // Teeth decrease in stiffness and strength.
                for i in 0..n {
                    assert!(t.factor(i + 1) < t.factor(i));
                    assert!(t.strength(i + 1) < t.strength(i) || i + 1 == n);
                }
            }
        }
        assert_eq!(Teeth::softening(10, 1.0, 0.0), Err(Softening::SnapBack));
        assert_eq!(Teeth::softening(1, 4.0, 0.0), Err(Softening::SnapBack));
        // Tough elements: every tooth stays above the residual, or an error.
        for (x_f, r) in [(100.0, 1e-3), (1e5, 1e-6), (20.0, 1e-2)] {
            match Teeth::softening(10, x_f, r) {
                Ok(t) => {
                    assert!(t.factor(9) > r, "{x_f} {r}");
                    assert!((t.dissipation() - 0.5 * x_f).abs() < 1e-9 * x_f);
                }
                Err(Softening::TooTough { max_x_f }) => assert!(max_x_f < x_f),
                Err(e) => panic!("{e:?}"),
            }
        }
    }
}
