//! Seeded random streams: one Pcg64 stream per purpose, so adding draws to
//! one purpose never shifts another's numbers. Uniform variates are made here
//! from raw 64-bit outputs (no distribution code of another crate), so the
//! numbers depend only on the seed and this file.

use rand_core::Rng;
use rand_pcg::Pcg64;

/// The purposes that draw random numbers.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u8)]
pub enum Stream {
    /// Choice of lattice sites for the initial mean-size packing.
    LatticeChoice = 1,
    /// Monte Carlo displacement moves of the mean-size packing.
    MonteCarlo = 2,
    /// Particle sizes of the polydisperse packing.
    Sizes = 3,
    /// Trial positions of the polydisperse packing.
    Placement = 4,
    /// Strength scatter of the connection elements (`failure`, issue 14).
    Strength = 5,
}

/// A seeded stream.
pub struct Random(Pcg64);

impl Random {
    /// The stream `s` of seed `seed`.
    pub fn new(seed: u64, s: Stream) -> Self {
        // State from the seed (spread by a fixed odd multiplier), stream id from the purpose.
        let state = (u128::from(seed) << 64 | u128::from(seed ^ 0x9E37_79B9_7F4A_7C15))
            .wrapping_mul(0x2360_ED05_1FC6_5DA4_4385_DF64_9FCC_F645);
        Self(Pcg64::new(state, s as u128))
    }

    /// Uniform in [0, 1) with 53 random bits.
    pub fn unit(&mut self) -> f64 {
        (self.0.next_u64() >> 11) as f64 * (1.0 / 9007199254740992.0)
    }

    /// Uniform in [a, b).
    pub fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.unit()
    }

    /// Uniform integer in [0, n) (n > 0), by rejection (no modulo bias).
    pub fn below(&mut self, n: u64) -> u64 {
        let zone = u64::MAX - u64::MAX % n;
        loop {
            let x = self.0.next_u64();
            if x < zone {
                return x % n;
            }
        }
    }
}
