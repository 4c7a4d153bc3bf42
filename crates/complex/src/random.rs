//! The workspace's one source of reproducible pseudo-random numbers: [`SplitMix64`] for
//! random inputs (start vectors, noise, random forms, test meshes) and [`Lcg64`] for the
//! streams that were defined by a linear congruential generator and must stay bit-stable.
//! Small, fast and deterministic on every machine; not cryptographic.

/// The SplitMix64 generator (Steele, Lea and Flood, "Fast splittable pseudorandom number
/// generators", 2014): a 64-bit counter advanced by the golden-ratio increment
/// 0x9E3779B97F4A7C15, then mixed by two xor-shift-multiply rounds.
///
/// ```
/// use stokes_complex::random::SplitMix64;
/// let mut a = SplitMix64::new(7);
/// let mut b = SplitMix64::new(7);
/// assert_eq!(a.next_u64(), b.next_u64());
/// let x = a.next_f64();
/// assert!((-1.0..1.0).contains(&x));
/// ```
#[derive(Clone, Debug)]
pub struct SplitMix64 {
    state: u64,
}

impl SplitMix64 {
    /// The generator seeded with `seed`.
    pub fn new(seed: u64) -> Self {
        SplitMix64 { state: seed }
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1): the top 53 bits over 2⁵³.
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform in [−1, 1): 2 · [`uniform`](Self::uniform) − 1 (53 random bits).
    pub fn next_f64(&mut self) -> f64 {
        self.uniform() * 2.0 - 1.0
    }

    /// Standard normal, by Box–Muller from two uniforms: √(−2 ln u₁) cos(2π u₂) with
    /// u₁ ∈ (0, 1].
    pub fn normal(&mut self) -> f64 {
        let u1 = 1.0 - self.uniform();
        let u2 = self.uniform();
        (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
    }

    /// Uniform in {0, …, n − 1} (`next_u64() mod n`, with the small modulo bias of that;
    /// n ≥ 1).
    pub fn below(&mut self, n: usize) -> usize {
        (self.next_u64() % n.max(1) as u64) as usize
    }

    /// Shuffles `x` in place (Fisher–Yates with [`below`](Self::below)).
    pub fn shuffle<T>(&mut self, x: &mut [T]) {
        for i in (1..x.len()).rev() {
            x.swap(i, self.below(i + 1));
        }
    }
}

/// The 64-bit linear congruential generator with Knuth's MMIX constants: xₖ₊₁ = a xₖ + c mod
/// 2⁶⁴, a = 6364136223846793005, c = 1442695040888963407; [`next_u64`](Self::next_u64)
/// returns the new state. Its low bits are weak: use the top bits ([`uniform`](Self::uniform)).
#[derive(Clone, Debug)]
pub struct Lcg64 {
    state: u64,
}

impl Lcg64 {
    /// The generator started at `state`.
    pub fn new(state: u64) -> Self {
        Lcg64 { state }
    }

    /// The next state.
    pub fn next_u64(&mut self) -> u64 {
        self.state = self
            .state
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        self.state
    }

    /// Uniform in [0, 1): the top 53 bits of the next state over 2⁵³.
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn splitmix_matches_the_reference_stream() {
        // the reference outputs of Vigna's splitmix64.c (seed 1234567) and of seed 0
        let mut r = SplitMix64::new(1234567);
        let first: Vec<u64> = (0..3).map(|_| r.next_u64()).collect();
        assert_eq!(
            first,
            [
                6457827717110365317,
                3203168211198807973,
                9817491932198370423
            ]
        );
        let mut r = SplitMix64::new(0);
        assert_eq!(r.next_u64(), 0xe220_a839_7b1d_cdaf);
        assert_eq!(r.next_u64(), 0x6e78_9e6a_a1b9_65f4);
        // the floats are the top 53 bits
        let mut r = SplitMix64::new(0);
        let u = r.uniform();
        assert_eq!(u, (0xe220_a839_7b1d_cdafu64 >> 11) as f64 / 2f64.powi(53));
        let mut r = SplitMix64::new(0);
        assert_eq!(r.next_f64(), 2.0 * u - 1.0);
    }

    #[test]
    fn lcg_matches_the_mmix_recurrence() {
        let mut r = Lcg64::new(0x9E37_79B9_7F4A_7C15);
        assert_eq!(r.next_u64(), 0x2cea_ee21_bf46_bc00);
        assert_eq!(r.next_u64(), 0xaa80_754d_1a1a_8d4f);
        assert_eq!(r.next_u64(), 0xb3c4_904a_6d27_8932);
    }

    #[test]
    fn normal_has_mean_zero_and_unit_variance_and_shuffle_permutes() {
        let mut r = SplitMix64::new(3);
        let n = 20_000;
        let xs: Vec<f64> = (0..n).map(|_| r.normal()).collect();
        let mean = xs.iter().sum::<f64>() / n as f64;
        let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n as f64;
        assert!(
            mean.abs() < 0.03 && (var - 1.0).abs() < 0.05,
            "{mean} {var}"
        );
        let mut v: Vec<usize> = (0..50).collect();
        r.shuffle(&mut v);
        assert_ne!(v, (0..50).collect::<Vec<_>>());
        v.sort_unstable();
        assert_eq!(v, (0..50).collect::<Vec<_>>());
        assert!((0..100).all(|_| r.below(7) < 7));
    }
}
