//! Named, portable random streams.
//!
//! Every noise source in squall (each white-noise input of each filter, each spectral
//! box, each gust train, the σ(t) modulator) draws from its **own** stream, derived from
//! the scenario's master seed and a stable stream name. Adding a new source therefore
//! never changes the numbers drawn by the existing ones, and runs are independent of the
//! order in which sources are created or of the thread count.
//!
//! ## Generator and mixing function (fixed; changing them is a breaking change)
//! * Generator: **ChaCha8** (`rand_chacha::ChaCha8Rng`), a portable generator whose output
//!   is specified by its algorithm (never `StdRng`/`SmallRng`, which may change).
//! * Key: the 32-byte ChaCha key is four successive outputs of **SplitMix64** (Steele,
//!   Lea & Flood, OOPSLA 2014; increment `0x9E3779B97F4A7C15`, finaliser constants
//!   `0xBF58476D1CE4E5B9`, `0x94D049BB133111EB`) started from the master seed, written
//!   little-endian.
//! * Stream: the ChaCha 64-bit stream (nonce) is the **FNV-1a 64** hash of the UTF-8 stream
//!   name (offset basis `0xcbf29ce484222325`, prime `0x100000001b3`).
//! * Child seeds (e.g. run *i* of a campaign) are `splitmix64(master ^ fnv1a64(name))`.
//! * Gaussian draws use `rand_distr::StandardNormal` (Ziggurat); a value-stability test
//!   pins the first draws so an upstream change is caught.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};

/// The generator every squall noise source uses.
pub type NoiseRng = ChaCha8Rng;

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

/// The ChaCha key derived from a master seed (four SplitMix64 outputs, little-endian).
pub fn key_from_master_seed(master_seed: u64) -> [u8; 32] {
    let mut state = master_seed;
    let mut key = [0u8; 32];
    for chunk in key.chunks_exact_mut(8) {
        chunk.copy_from_slice(&splitmix64(&mut state).to_le_bytes());
    }
    key
}

/// The stream named `name` under `master_seed`.
pub fn stream(master_seed: u64, name: &str) -> NoiseRng {
    let mut rng = ChaCha8Rng::from_seed(key_from_master_seed(master_seed));
    rng.set_stream(fnv1a64(name));
    rng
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
    // rand_chacha's own ChaCha test vectors.
    const PINNED_U64: [u64; 3] = [0xece54715adcae4b4, 0xc8235f9e14605ff1, 0x7a9779550ae45a42];
    const PINNED_NORMAL: [f64; 3] = [1.0064925231518502, 0.3476705056426105, -0.08481070589329141];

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
