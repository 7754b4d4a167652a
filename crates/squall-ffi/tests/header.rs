//! The committed `include/squall.h` is what cbindgen generates from the sources now: CI
//! fails on a stale header. `SQUALL_BLESS_HEADER=1 cargo test -p squall-ffi --test header`
//! rewrites it.

use std::path::Path;

#[test]
fn committed_header_is_fresh() {
    let crate_dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    let config = cbindgen::Config::from_file(crate_dir.join("cbindgen.toml")).expect("cbindgen.toml");
    let bindings = cbindgen::Builder::new()
        .with_crate(crate_dir)
        .with_config(config)
        .generate()
        .expect("cbindgen generates the header");
    let mut fresh = Vec::new();
    bindings.write(&mut fresh);
    let fresh = String::from_utf8(fresh).expect("UTF-8 header");
    let path = crate_dir.join("include/squall.h");
    if std::env::var_os("SQUALL_BLESS_HEADER").is_some() {
        std::fs::write(&path, &fresh).expect("write include/squall.h");
        return;
    }
    let committed = std::fs::read_to_string(&path).unwrap_or_default();
    assert!(
        committed == fresh,
        "include/squall.h is stale: regenerate it with `SQUALL_BLESS_HEADER=1 cargo test -p squall-ffi --test header` \
         and commit it"
    );
    for name in
        ["squall_atmosphere_new", "squall_atmosphere_step", "squall_atmosphere_sample_field", "SquallKinematics"]
    {
        assert!(fresh.contains(name), "{name} missing from the header");
    }
}
