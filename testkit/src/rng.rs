//! One seeded random number generator for every test and benchmark.

use faer::c64;

/// Multiplier of Vigna's xorshift64* generator, used here to spread the seed.
const SEED_SPREAD: u64 = 0x2545_F491_4F6C_DD1D;
/// Bits of a uniform double: the top 53 bits of the state.
const MANTISSA_BITS: u32 = 53;

/// Marsaglia's xorshift64 generator (shifts 13, 7, 17): small, fast and deterministic,
/// good enough for test inputs (not for statistics).
#[derive(Clone, Debug)]
pub struct Rng(u64);

impl Rng {
    /// A generator whose stream depends only on `seed` (any value, 0 included).
    pub fn new(seed: u64) -> Rng {
        // the state must never be zero: the low bit is forced on
        Rng(seed.wrapping_mul(SEED_SPREAD) | 1)
    }

    /// The next 64 raw bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0
    }

    /// Uniform in `[0, 1)`.
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> (64 - MANTISSA_BITS)) as f64 / (1u64 << MANTISSA_BITS) as f64
    }

    /// Uniform in `[-1, 1)`.
    pub fn symmetric(&mut self) -> f64 {
        2.0 * self.uniform() - 1.0
    }

    /// A complex number with real and imaginary parts uniform in `[-1, 1)`.
    pub fn complex(&mut self) -> c64 {
        let re = self.symmetric();
        c64::new(re, self.symmetric())
    }

    /// `n` numbers uniform in `[-1, 1)`.
    pub fn symmetric_vec(&mut self, n: usize) -> Vec<f64> {
        (0..n).map(|_| self.symmetric()).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn streams_are_seeded_and_in_range() {
        let a: Vec<f64> = (0..1000).scan(Rng::new(7), |r, _| Some(r.symmetric())).collect();
        let b: Vec<f64> = (0..1000).scan(Rng::new(7), |r, _| Some(r.symmetric())).collect();
        let c: Vec<f64> = (0..1000).scan(Rng::new(8), |r, _| Some(r.symmetric())).collect();
        assert_eq!(a, b);
        assert_ne!(a, c);
        assert!(a.iter().all(|x| (-1.0..1.0).contains(x)));
        let mean = a.iter().sum::<f64>() / a.len() as f64;
        assert!(mean.abs() < 0.1, "mean {mean}");
        let mut zero = Rng::new(0);
        assert!((0..10).map(|_| zero.next_u64()).all(|x| x != 0));
    }
}
