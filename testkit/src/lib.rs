//! The deterministic random generator shared by legsight's tests and benchmarks.
//!
//! [`Lcg`] is the 64-bit linear congruential generator of Knuth's MMIX,
//! `x_{n+1} = a x_n + c (mod 2^64)` with `a = 6364136223846793005` and
//! `c = 1442695040888963407`; each draw returns the top 53 bits of the new state as a double,
//! `u = floor(x_{n+1} / 2^11) / 2^53`, which is uniform on the 2^53 grid points of `[0, 1)`.
//! It is not a statistical-quality generator (the low bits of the state have short periods, which
//! is why they are dropped), but it is tiny, has no dependencies, and a seed pins a test instance
//! exactly on every platform. Every test and benchmark of the workspace that needs reproducible
//! random instances draws them from here, so that one seed means the same instance everywhere.
//!
//! ```
//! use legsight_testkit::Lcg;
//!
//! let mut g = Lcg(42);
//! let u = g.next_f64();
//! assert!((0.0..1.0).contains(&u));
//! let x = g.range(-2.0, 2.0);
//! assert!((-2.0..2.0).contains(&x));
//! let pose_numbers: [f64; 6] = g.array();
//! assert!(pose_numbers.iter().all(|v| (0.0..1.0).contains(v)));
//! // The same seed gives the same sequence.
//! assert_eq!(Lcg(42).next_f64(), u);
//! ```
#![deny(missing_docs)]

/// The multiplier `a` of the recurrence `x_{n+1} = a x_n + c (mod 2^64)`.
const MULTIPLIER: u64 = 6364136223846793005;
/// The increment `c` of the recurrence `x_{n+1} = a x_n + c (mod 2^64)`.
const INCREMENT: u64 = 1442695040888963407;

/// A 64-bit linear congruential generator; the field is its state `x_n` (the seed at first).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Lcg(pub u64);

impl Lcg {
    /// Advances the state, `x <- a x + c (mod 2^64)`, and returns `floor(x / 2^11) / 2^53`,
    /// uniform in `[0, 1)`.
    pub fn next_f64(&mut self) -> f64 {
        self.0 = self.0.wrapping_mul(MULTIPLIER).wrapping_add(INCREMENT);
        ((self.0 >> 11) as f64) / ((1u64 << 53) as f64)
    }

    /// `a + (b - a) u` with `u` from [`Lcg::next_f64`]: uniform in `[a, b)` (up to rounding).
    pub fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.next_f64()
    }

    /// `N` successive draws of [`Lcg::next_f64`], each in `[0, 1)`.
    pub fn array<const N: usize>(&mut self) -> [f64; N] {
        std::array::from_fn(|_| self.next_f64())
    }
}

#[cfg(test)]
mod tests {
    use super::Lcg;

    /// The recurrence and the output map, checked against the constants written out.
    #[test]
    fn first_draw_follows_the_recurrence() {
        let mut g = Lcg(1);
        let u = g.next_f64();
        let x = 6364136223846793005u64.wrapping_add(1442695040888963407);
        assert_eq!(g.0, x);
        assert_eq!(u, (x >> 11) as f64 / 9007199254740992.0);
    }

    /// `range` and `array` are `next_f64` draws in order.
    #[test]
    fn range_and_array_consume_draws_in_order() {
        let (mut a, mut b) = (Lcg(7), Lcg(7));
        let arr: [f64; 3] = a.array();
        let r = a.range(-1.0, 3.0);
        let seq = [b.next_f64(), b.next_f64(), b.next_f64()];
        assert_eq!(arr, seq);
        assert_eq!(r, -1.0 + 4.0 * b.next_f64());
        assert!((-1.0..3.0).contains(&r));
    }

    /// Draws stay in `[0, 1)`, including from the extreme seeds, and spread over it.
    #[test]
    fn draws_are_in_the_unit_interval_and_spread() {
        for seed in [0, 1, u64::MAX] {
            let mut g = Lcg(seed);
            let draws: Vec<f64> = (0..10_000).map(|_| g.next_f64()).collect();
            assert!(draws.iter().all(|u| (0.0..1.0).contains(u)));
            let mean = draws.iter().sum::<f64>() / draws.len() as f64;
            assert!((mean - 0.5).abs() < 0.02, "seed {seed}: mean {mean}");
            let low = draws.iter().filter(|&&u| u < 0.1).count();
            assert!(
                (800..1200).contains(&low),
                "seed {seed}: {low} of 10000 below 0.1"
            );
        }
    }
}
