//! Writes `include/omnicap.h` from this crate's source with cbindgen
//! (`cargo run -p omnicap-capi --example write_header`). The test
//! `tests/header.rs` fails while the committed header differs.

#![allow(clippy::print_stdout)]

use std::path::Path;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let crate_dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    let config = cbindgen::Config::from_file(crate_dir.join("cbindgen.toml"))?;
    let out = crate_dir.join("../../include/omnicap.h");
    let bindings = cbindgen::Builder::new()
        .with_crate(crate_dir)
        .with_config(config)
        .generate()?;
    bindings.write_to_file(&out);
    println!("wrote {}", out.display());
    Ok(())
}
