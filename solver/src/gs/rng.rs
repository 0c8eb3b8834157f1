//! A small deterministic generator (SplitMix64) for the random choices of the method (start
//! problem, gamma, charts): the same input always gives the same output.

use super::study::C;

/// SplitMix64 (Steele, Lea and Flood 2014).
#[derive(Debug, Clone)]
pub struct SplitMix(pub u64);

impl SplitMix {
    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// Uniform in `[0, 1)`.
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// A standard complex Gaussian `(N(0, 1) + i N(0, 1)) / sqrt(2)` (Box-Muller).
    pub fn complex_gaussian(&mut self) -> C {
        let u = 1.0 - self.uniform();
        let v = self.uniform();
        let r = (-u.ln()).sqrt();
        let t = std::f64::consts::TAU * v;
        C::new(r * t.cos(), r * t.sin())
    }

    /// A point on the complex unit circle.
    pub fn unit_complex(&mut self) -> C {
        let t = std::f64::consts::TAU * self.uniform();
        C::new(t.cos(), t.sin())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reproducible_and_spread() {
        let mut a = SplitMix(7);
        let mut b = SplitMix(7);
        assert_eq!(a.next_u64(), b.next_u64());
        let mean: f64 = (0..10_000).map(|_| a.uniform()).sum::<f64>() / 10_000.0;
        assert!((mean - 0.5).abs() < 0.02);
        let var: f64 = (0..10_000)
            .map(|_| a.complex_gaussian().norm_sqr())
            .sum::<f64>()
            / 10_000.0;
        assert!((var - 1.0).abs() < 0.05);
    }
}
