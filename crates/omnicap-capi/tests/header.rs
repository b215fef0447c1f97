//! The committed `include/omnicap.h` is what cbindgen generates from the
//! source today (CI fails on a stale header).

use std::path::Path;

#[test]
fn committed_header_is_current() -> Result<(), Box<dyn std::error::Error>> {
    let crate_dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    let config = cbindgen::Config::from_file(crate_dir.join("cbindgen.toml"))?;
    let bindings = cbindgen::Builder::new()
        .with_crate(crate_dir)
        .with_config(config)
        .generate()?;
    let mut fresh = Vec::new();
    bindings.write(&mut fresh);
    let path = crate_dir.join("../../include/omnicap.h");
    let committed = std::fs::read(&path).map_err(|e| format!("{}: {e}", path.display()))?;
    assert!(
        committed == fresh,
        "include/omnicap.h is stale: regenerate it with \
         `cargo run -p omnicap-capi --example write_header` and commit it"
    );
    Ok(())
}
