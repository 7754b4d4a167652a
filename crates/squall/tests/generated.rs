//! Committed generated files are what their generators make now.
//!
//! `src/ladder_table.rs` (the accurate von Kármán filters' coefficients) is made by
//! `tools/design_vk_ladders.py`, a fit that needs numpy and scipy and about 80 s; its first
//! line records the CRC-32 of the script that made it. Regenerating it is README's
//! "ladder table" command; this test only catches a script that changed without the table
//! being made again. (`include/squall.h` of squall-ffi has its own test against cbindgen.)

use std::path::Path;

#[test]
fn the_ladder_table_was_made_by_the_current_design_script() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let script = std::fs::read(root.join("../../tools/design_vk_ladders.py")).unwrap();
    let table = std::fs::read_to_string(root.join("src/ladder_table.rs")).unwrap();
    let first = table.lines().next().unwrap_or_default();
    let recorded = first
        .split("CRC-32 of the script 0x")
        .nth(1)
        .and_then(|r| r.get(..8))
        .and_then(|h| u32::from_str_radix(h, 16).ok())
        .unwrap_or_else(|| panic!("src/ladder_table.rs's first line records no CRC-32: {first}"));
    let now = crc32fast::hash(&script);
    assert_eq!(
        now, recorded,
        "tools/design_vk_ladders.py (CRC-32 0x{now:08x}) is not the script that made src/ladder_table.rs \
         (0x{recorded:08x}): make the table again (README, \"the von Kármán ladder table\")"
    );
}
