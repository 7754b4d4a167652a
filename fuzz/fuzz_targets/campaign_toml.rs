//! A campaign file: `Campaign::load` (its scenarios resolve in the scratch directory, which
//! holds some of the repository's), then its size and fingerprint.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    // Device and process files are not campaign inputs a fuzzer should open.
    if data.windows(5).any(|w| w == b"/dev/" || w == b"/proc" || w == b"/sys/") {
        return;
    }
    let path = squall_fuzz::scratch_file("campaign.toml", data);
    let Ok(c) = squall_sim::campaign::Campaign::load(&path) else { return };
    std::hint::black_box((c.len(), c.is_empty(), c.fingerprint()));
});
