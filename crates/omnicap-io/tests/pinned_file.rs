//! The paper's model is written byte for byte as before the extended model
//! (E1-E5): the database of the M = 20 preset, for both zero-step sets,
//! hashes to the value of a file written by the build before the extension
//! (FNV-1a 64 of `omnicap compute --grid 20 [--zero-step capsule]`).

#![allow(clippy::unwrap_used, clippy::expect_used)]

use omnicap_core::{Config, Problem, Solve, ZeroStep};
use omnicap_io::Database;

fn fnv(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325u64, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x100_0000_01b3)
    })
}

fn preset_file(zero_step: ZeroStep) -> Vec<u8> {
    let mut c = Config::nao_paper();
    c.analysis.zero_step = zero_step;
    let p = Problem::new(&c).unwrap();
    let basin = Solve::new(&p).run().unwrap();
    Database::new(c, basin).unwrap().to_bytes()
}

#[test]
fn paper_model_files_are_byte_identical_to_the_previous_build() {
    let disk = preset_file(ZeroStep::Disk);
    assert_eq!((disk.len(), fnv(&disk)), (196_228, 0x900f_ac35_2abe_e0f6));
    let capsule = preset_file(ZeroStep::Capsule);
    assert_eq!(
        (capsule.len(), fnv(&capsule)),
        (196_231, 0x4d3d_5b12_4554_daeb)
    );
}
