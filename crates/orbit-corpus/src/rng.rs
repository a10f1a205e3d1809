//! The corpus' own seeded random generator: SplitMix64, with the few draws the families need.

use core::f64::consts::TAU;

/// SplitMix64 state: a 64-bit counter advanced by the golden-ratio increment and hashed.
#[derive(Debug, Clone)]
pub(crate) struct Rng {
    state: u64,
}

/// The SplitMix64 output hash of one 64-bit word.
pub(crate) fn scramble(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// Golden-ratio increment of SplitMix64.
const STEP: u64 = 0x9E37_79B9_7F4A_7C15;

/// A seed derived from two words (a base seed and an index, or a seed and a salt), well mixed
/// so that neighbouring inputs give unrelated streams.
pub(crate) fn derive_seed(a: u64, b: u64) -> u64 {
    scramble(scramble(a ^ 0x5851_F42D_4C95_7F2D).wrapping_add(b.wrapping_mul(STEP)))
}

impl Rng {
    /// A generator started from `seed`.
    pub(crate) fn new(seed: u64) -> Rng {
        Rng { state: seed }
    }

    /// The next 64 random bits.
    pub(crate) fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(STEP);
        scramble(self.state)
    }

    /// Uniform in the open interval (0, 1).
    pub(crate) fn uniform(&mut self) -> f64 {
        ((self.next_u64() >> 11) as f64 + 0.5) * (1.0 / (1u64 << 53) as f64)
    }

    /// Uniform in (lo, hi).
    pub(crate) fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.uniform()
    }

    /// Log-uniform in (lo, hi), both > 0.
    pub(crate) fn log_range(&mut self, lo: f64, hi: f64) -> f64 {
        (lo.ln() + (hi.ln() - lo.ln()) * self.uniform()).exp()
    }

    /// An angle uniform in (0, 2π) rad.
    pub(crate) fn angle(&mut self) -> f64 {
        TAU * self.uniform()
    }

    /// True with probability `p`.
    pub(crate) fn chance(&mut self, p: f64) -> bool {
        self.uniform() < p
    }

    /// +1 or −1 with equal probability.
    pub(crate) fn sign(&mut self) -> f64 {
        if self.chance(0.5) { 1.0 } else { -1.0 }
    }

    /// A standard normal deviate (Box–Muller, one of the pair).
    pub(crate) fn gaussian(&mut self) -> f64 {
        let (u, v) = (self.uniform(), self.uniform());
        (-2.0 * u.ln()).sqrt() * (TAU * v).cos()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn draws_stay_in_their_ranges_and_repeat() {
        let mut a = Rng::new(3);
        let mut b = Rng::new(3);
        for _ in 0..1000 {
            let u = a.range(2.0, 5.0);
            assert!((2.0..5.0).contains(&u));
            let l = a.log_range(1e-4, 1e-3);
            assert!((1e-4..1e-3).contains(&l));
            assert_eq!(u, b.range(2.0, 5.0));
            assert_eq!(l, b.log_range(1e-4, 1e-3));
        }
        assert_ne!(derive_seed(1, 0), derive_seed(1, 1));
        assert_ne!(derive_seed(0, 1), derive_seed(1, 0));
    }
}
