//! Named, portable random streams.
//!
//! Every noise source in squall (each white-noise input of each filter, each spectral
//! box, each gust train, the σ(t) modulator) draws from its **own** stream, derived from
//! the scenario's master seed and a stable stream name. Adding a new source therefore
//! never changes the numbers drawn by the existing ones, and runs are independent of the
//! order in which sources are created or of the thread count.
//!
//! ## Generator and mixing function (fixed; changing them is a breaking change)
//! * Generator: **Xoshiro256++** (Blackman & Vigna, "Scrambled linear pseudorandom number
//!   generators", ACM TOMS 47(4), 2021; `rand_xoshiro::Xoshiro256PlusPlus`), a portable
//!   generator whose output is specified by its algorithm (never `StdRng`/`SmallRng`,
//!   which may change). Chosen over ChaCha8 for speed in the frame loop (0.9 ns against
//!   2.2 ns per u64 here, BENCHMARKS.md); period 2²⁵⁶ − 1.
//! * Stream seed: `z = splitmix64(master) ⊕ fnv1a64(name)` — one **SplitMix64** step
//!   (Steele, Lea & Flood, OOPSLA 2014; increment `0x9E3779B97F4A7C15`, finaliser
//!   constants `0xBF58476D1CE4E5B9`, `0x94D049BB133111EB`) of the master seed, XOR the
//!   **FNV-1a 64** hash of the UTF-8 stream name (offset basis `0xcbf29ce484222325`, prime
//!   `0x100000001b3`).
//! * State: the four 64-bit words of the Xoshiro state are the next four SplitMix64
//!   outputs from `z` (the seeding Vigna recommends), little-endian.
//! * Child seeds (e.g. run *i* of a campaign) are `splitmix64(master ^ fnv1a64(name))`.
//! * Gaussian draws use `rand_distr::StandardNormal` (Ziggurat); a value-stability test
//!   pins the first draws so an upstream change is caught.

use rand::SeedableRng;
use rand_distr::{Distribution, StandardNormal};
use rand_xoshiro::Xoshiro256PlusPlus;

/// The generator every squall noise source uses.
pub type NoiseRng = Xoshiro256PlusPlus;

/// FNV-1a 64-bit hash of a stream name (the ChaCha stream number).
pub const fn fnv1a64(name: &str) -> u64 {
    let bytes = name.as_bytes();
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    let mut i = 0;
    while i < bytes.len() {
        h ^= bytes[i] as u64;
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
        i += 1;
    }
    h
}

/// One SplitMix64 step: advances `state` and returns the next output.
pub fn splitmix64(state: &mut u64) -> u64 {
    *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The 32-byte generator seed of stream `name` under `master_seed` (module docs).
pub fn stream_seed(master_seed: u64, name: &str) -> [u8; 32] {
    let mut m = master_seed;
    let mut state = splitmix64(&mut m) ^ fnv1a64(name);
    let mut seed = [0u8; 32];
    for chunk in seed.chunks_exact_mut(8) {
        chunk.copy_from_slice(&splitmix64(&mut state).to_le_bytes());
    }
    seed
}

/// The stream named `name` under `master_seed`.
pub fn stream(master_seed: u64, name: &str) -> NoiseRng {
    Xoshiro256PlusPlus::from_seed(stream_seed(master_seed, name))
}

/// A child master seed, e.g. for run `name = "run/17"` of a campaign.
pub fn child_seed(master_seed: u64, name: &str) -> u64 {
    let mut state = master_seed ^ fnv1a64(name);
    splitmix64(&mut state)
}

/// One standard normal draw N(0, 1).
#[inline]
pub fn standard_normal(rng: &mut NoiseRng) -> f64 {
    StandardNormal.sample(rng)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::Rng;

    #[test]
    fn fnv_reference_values() {
        // Published FNV-1a 64 test vectors (Fowler/Noll/Vo): "" and "a".
        assert_eq!(fnv1a64(""), 0xcbf29ce484222325);
        assert_eq!(fnv1a64("a"), 0xaf63dc4c8601ec8c);
        assert_eq!(fnv1a64("foobar"), 0x85944171f73967e8);
    }

    #[test]
    fn splitmix_reference_values() {
        // SplitMix64 from state 0: the widely published first outputs.
        let mut s = 0u64;
        assert_eq!(splitmix64(&mut s), 0xe220a8397b1dcdaf);
        assert_eq!(splitmix64(&mut s), 0x6e789e6aa1b965f4);
    }

    #[test]
    fn value_stability_of_a_named_stream() {
        // Pins the generator, the key derivation, the stream mapping and the Gaussian
        // sampler. If this fails, every seeded result of squall has changed.
        let mut r = stream(42, "m1/u-r1");
        let u: Vec<u64> = (0..3).map(|_| r.next_u64()).collect();
        let mut r = stream(42, "m1/u-r1");
        let g: Vec<f64> = (0..3).map(|_| standard_normal(&mut r)).collect();
        assert_eq!(u, PINNED_U64, "raw draws changed: {u:#x?}");
        assert_eq!(g, PINNED_NORMAL, "gaussian draws changed: {g:?}");
    }

    // Recorded from this implementation when the contract was fixed (2026-12-12); the
    // independent checks of its parts are the FNV-1a and SplitMix64 vectors above and
    // the Xoshiro256++ reference vector below.
    const PINNED_U64: [u64; 3] = [0x85ce2707e4648b96, 0x81a64078297bcac7, 0x0c35c82520580ced];
    const PINNED_NORMAL: [f64; 3] = [0.06293851312256298, 0.013438199563800272, -0.6101584140924353];

    /// Xoshiro256++ from the state (1, 2, 3, 4): first output rotl(1 + 4, 23) + 1 = 41943041
    /// (Vigna's reference implementation, by hand).
    #[test]
    fn xoshiro_reference_value() {
        let mut seed = [0u8; 32];
        for (i, c) in seed.chunks_exact_mut(8).enumerate() {
            c.copy_from_slice(&(i as u64 + 1).to_le_bytes());
        }
        let mut r = Xoshiro256PlusPlus::from_seed(seed);
        assert_eq!(r.next_u64(), 41_943_041);
    }

    #[test]
    fn streams_are_distinct_and_repeatable() {
        let a: Vec<u64> = {
            let mut r = stream(7, "a");
            (0..4).map(|_| r.next_u64()).collect()
        };
        let a2: Vec<u64> = {
            let mut r = stream(7, "a");
            (0..4).map(|_| r.next_u64()).collect()
        };
        let b: Vec<u64> = {
            let mut r = stream(7, "b");
            (0..4).map(|_| r.next_u64()).collect()
        };
        let c: Vec<u64> = {
            let mut r = stream(8, "a");
            (0..4).map(|_| r.next_u64()).collect()
        };
        assert_eq!(a, a2);
        assert_ne!(a, b);
        assert_ne!(a, c);
        assert_ne!(child_seed(7, "run/0"), child_seed(7, "run/1"));
    }
}
