//! A small, documented, platform-independent pseudo-random generator for the random phases of
//! irregular-wave realisations (MODEL.md §4, the phases `α_i ∈ (0, 2π)` of (3.61)–(3.62)).
//!
//! The generator is **xoshiro256\*\*** (Blackman & Vigna, "Scrambled linear pseudorandom number
//! generators", ACM TOMS 2021) whose 256-bit state is filled from a `u64` seed by
//! **SplitMix64** (Steele, Lea & Flood 2014), as recommended by the authors. Only wrapping
//! integer arithmetic, shifts and rotations are used, so the same seed gives bit-identical
//! numbers on every platform and compiler. The tests check both against the published
//! reference outputs.

/// One step of SplitMix64: advances `state` by the golden-ratio increment and returns the
/// mixed output.
pub fn splitmix64(state: &mut u64) -> u64 {
    *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The xoshiro256\*\* generator (period 2²⁵⁶ − 1).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Xoshiro256StarStar {
    s: [u64; 4],
}

impl Xoshiro256StarStar {
    /// Seeds the state with four successive SplitMix64 outputs of `seed` (never all zero).
    pub fn seed_from_u64(seed: u64) -> Self {
        let mut sm = seed;
        let s = [
            splitmix64(&mut sm),
            splitmix64(&mut sm),
            splitmix64(&mut sm),
            splitmix64(&mut sm),
        ];
        Self::from_state(s)
    }

    /// Uses `state` directly. The all-zero state (a fixed point of the generator) is replaced
    /// by the state seeded from 0, so that this never yields a constant stream.
    pub fn from_state(state: [u64; 4]) -> Self {
        if state == [0; 4] {
            return Self::seed_from_u64(0);
        }
        Self { s: state }
    }

    /// The current 256-bit state.
    pub fn state(&self) -> [u64; 4] {
        self.s
    }

    /// Next 64-bit output: `rotl(s1 · 5, 7) · 9`, then the xoshiro256 state transition.
    pub fn next_u64(&mut self) -> u64 {
        let s = &mut self.s;
        let result = s[1].wrapping_mul(5).rotate_left(7).wrapping_mul(9);
        let t = s[1] << 17;
        s[2] ^= s[0];
        s[3] ^= s[1];
        s[1] ^= s[2];
        s[0] ^= s[3];
        s[2] ^= t;
        s[3] = s[3].rotate_left(45);
        result
    }

    /// Uniform `f64` in `[0, 1)`: the top 53 bits of [`next_u64`](Self::next_u64) times 2⁻⁵³
    /// (every value is a multiple of 2⁻⁵³, exact in binary64).
    pub fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Uniform phase in `[0, 2π)` rad: `2π · next_f64()`, rounded down to the largest `f64`
    /// below 2π in the (rounding) case where the product would equal 2π.
    pub fn next_phase(&mut self) -> f64 {
        phase_from_unit(self.next_f64())
    }
}

/// Maps `u ∈ [0, 1)` to `2π u ∈ [0, 2π)`, keeping the result strictly below 2π although
/// `2π (1 − 2⁻⁵³)` rounds to 2π in binary64.
fn phase_from_unit(u: f64) -> f64 {
    let two_pi = std::f64::consts::TAU;
    let p = two_pi * u;
    if p >= two_pi {
        f64::from_bits(two_pi.to_bits() - 1)
    } else {
        p
    }
}

/// `count` random phases in `[0, 2π)` rad from the generator seeded with `seed`
/// (the phases `α_i` of (3.61)–(3.62)); the same seed gives the same phases everywhere.
pub fn random_phases(seed: u64, count: usize) -> Vec<f64> {
    let mut rng = Xoshiro256StarStar::seed_from_u64(seed);
    (0..count).map(|_| rng.next_phase()).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// SplitMix64 from state 0: the published first outputs of the reference splitmix64.c.
    #[test]
    fn splitmix64_reference_vector() {
        let mut s = 0u64;
        let expected = [
            0xE220_A839_7B1D_CDAF,
            0x6E78_9E6A_A1B9_65F4,
            0x06C4_5D18_8009_454F,
            0xF88B_B8A8_724C_81EC,
        ];
        for e in expected {
            assert_eq!(splitmix64(&mut s), e);
        }
    }

    /// xoshiro256** from state {1, 2, 3, 4}: outputs of the reference xoshiro256starstar.c.
    #[test]
    fn xoshiro256starstar_reference_vector() {
        let mut r = Xoshiro256StarStar::from_state([1, 2, 3, 4]);
        let expected: [u64; 10] = [
            11520,
            0,
            1509978240,
            1215971899390074240,
            1216172134540287360,
            607988272756665600,
            16172922978634559625,
            8476171486693032832,
            10595114339597558777,
            2904607092377533576,
        ];
        for e in expected {
            assert_eq!(r.next_u64(), e);
        }
    }

    #[test]
    fn zero_state_is_not_a_fixed_point() {
        let mut r = Xoshiro256StarStar::from_state([0; 4]);
        assert_ne!(r.next_u64(), r.next_u64());
    }

    #[test]
    fn unit_floats_in_range_and_uniform() {
        let mut r = Xoshiro256StarStar::seed_from_u64(7);
        let n = 200_000;
        let mut sum = 0.0;
        let mut bins = [0usize; 10];
        for _ in 0..n {
            let u = r.next_f64();
            assert!((0.0..1.0).contains(&u));
            sum += u;
            bins[(u * 10.0) as usize] += 1;
        }
        // Mean 1/2 with standard error 1/√(12 n) ≈ 6.5e-4: allow 5σ.
        assert!((sum / n as f64 - 0.5).abs() < 5.0 * (1.0 / (12.0 * n as f64)).sqrt());
        // Each bin count ~ Binomial(n, 0.1): σ = √(n·0.09) ≈ 134; allow 5σ.
        for b in bins {
            assert!((b as f64 - 0.1 * n as f64).abs() < 5.0 * (0.09 * n as f64).sqrt());
        }
    }

    #[test]
    fn largest_unit_float_maps_below_two_pi() {
        // The largest output 1 − 2⁻⁵³ times 2π rounds to 2π in binary64; it must stay below.
        let u = 1.0 - f64::EPSILON / 2.0;
        assert!(u < 1.0);
        let p = phase_from_unit(u);
        assert!(p < std::f64::consts::TAU);
        assert!(std::f64::consts::TAU - p < 1e-15);
        assert_eq!(phase_from_unit(0.0), 0.0);
        assert_eq!(phase_from_unit(0.5), std::f64::consts::PI);
    }
}
