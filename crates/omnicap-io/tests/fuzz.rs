//! Mutation fuzzing of the database loader and the configuration parser
//! (never a panic, only an error), on stable Rust with proptest.
//!
//! * database: byte mutations of a valid file (bit flips, overwrites,
//!   insertions, deletions, truncation, appended bytes), each tried raw and
//!   "re-signed" (every checksum recomputed, so the edit reaches the
//!   structure and consistency checks behind the CRCs); the loader must
//!   never panic, must reject every unsigned change, and whatever it
//!   accepts must serialise back to an equal database;
//! * configuration: character and line edits and value replacements of a
//!   rendered configuration; the parser must never panic, and whatever it
//!   accepts must round-trip through `render_config`.
//!
//! CI runs `DEFAULT_CASES` cases per property. For a long run set
//! `OMNICAP_FUZZ_CASES`, e.g.
//! `OMNICAP_FUZZ_CASES=1000000 cargo test --release -p omnicap-io --test fuzz`.
#![allow(clippy::unwrap_used, missing_docs)]

use std::sync::OnceLock;

use omnicap_core::{Config, Problem, Solve};
use omnicap_io::{Database, parse_config, render_config};
use proptest::prelude::*;

const DEFAULT_CASES: u32 = 3000;

fn cases() -> u32 {
    std::env::var("OMNICAP_FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(DEFAULT_CASES)
}

fn valid() -> &'static (Database, Vec<u8>) {
    static DB: OnceLock<(Database, Vec<u8>)> = OnceLock::new();
    DB.get_or_init(|| {
        let mut c = Config::nao_paper();
        c.analysis.grid = 4;
        let p = Problem::new(&c).unwrap();
        let basin = Solve::new(&p).run().unwrap();
        let db = Database::new(c, basin).unwrap();
        let bytes = db.to_bytes();
        (db, bytes)
    })
}

/// Recomputes every checksum whose section is where the headers say.
fn resign(b: &mut [u8]) {
    if b.len() < 32 {
        return;
    }
    let count = u32::from_le_bytes([b[12], b[13], b[14], b[15]]) as usize;
    let mut at = 32usize;
    for _ in 0..count.min(16) {
        if b.len() < at + 24 {
            break;
        }
        let mut l = [0u8; 8];
        l.copy_from_slice(&b[at + 4..at + 12]);
        let len = u64::from_le_bytes(l);
        let start = at + 24;
        let Some(end) = usize::try_from(len).ok().and_then(|n| start.checked_add(n)) else {
            break;
        };
        if end > b.len() {
            break;
        }
        let crc = crc32fast::hash(&b[start..end]);
        b[at + 12..at + 16].copy_from_slice(&crc.to_le_bytes());
        at = end;
    }
    let crc = crc32fast::hash(&b[..28]);
    b[28..32].copy_from_slice(&crc.to_le_bytes());
}

#[derive(Debug, Clone)]
enum Edit {
    Flip {
        at: usize,
        bit: u8,
    },
    Set {
        at: usize,
        value: u8,
    },
    Insert {
        at: usize,
        bytes: Vec<u8>,
    },
    Delete {
        at: usize,
        len: usize,
    },
    Truncate {
        at: usize,
    },
    Append {
        bytes: Vec<u8>,
    },
    /// Overwrite a little-endian u32/u64 field with an extreme value.
    Word {
        at: usize,
        value: u64,
        wide: bool,
    },
}

fn edit() -> impl Strategy<Value = Edit> {
    let at = any::<usize>();
    prop_oneof![
        (at, 0u8..8).prop_map(|(at, bit)| Edit::Flip { at, bit }),
        (at, any::<u8>()).prop_map(|(at, value)| Edit::Set { at, value }),
        (at, proptest::collection::vec(any::<u8>(), 1..16))
            .prop_map(|(at, bytes)| Edit::Insert { at, bytes }),
        (at, 1usize..64).prop_map(|(at, len)| Edit::Delete { at, len }),
        at.prop_map(|at| Edit::Truncate { at }),
        proptest::collection::vec(any::<u8>(), 1..16).prop_map(|bytes| Edit::Append { bytes }),
        (
            at,
            prop_oneof![
                Just(0u64),
                Just(u64::MAX),
                Just(u32::MAX as u64),
                any::<u64>()
            ],
            any::<bool>()
        )
            .prop_map(|(at, value, wide)| Edit::Word { at, value, wide }),
    ]
}

fn apply(b: &mut Vec<u8>, e: &Edit) {
    let n = b.len().max(1);
    match e {
        Edit::Flip { at, bit } => {
            let i = at % n;
            if i < b.len() {
                b[i] ^= 1 << bit;
            }
        }
        Edit::Set { at, value } => {
            let i = at % n;
            if i < b.len() {
                b[i] = *value;
            }
        }
        Edit::Insert { at, bytes } => {
            let i = at % (b.len() + 1);
            b.splice(i..i, bytes.iter().copied());
        }
        Edit::Delete { at, len } => {
            let i = at % n;
            let j = (i + len).min(b.len());
            if i < j {
                b.drain(i..j);
            }
        }
        Edit::Truncate { at } => b.truncate(at % n),
        Edit::Append { bytes } => b.extend_from_slice(bytes),
        Edit::Word { at, value, wide } => {
            let w = if *wide { 8 } else { 4 };
            if b.len() >= w {
                let i = at % (b.len() - w + 1);
                b[i..i + w].copy_from_slice(&value.to_le_bytes()[..w]);
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: cases(), failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn mutated_databases_are_rejected_or_consistent(
        edits in proptest::collection::vec(edit(), 1..4),
        signed in any::<bool>(),
    ) {
        let (db, original) = valid();
        let mut b = original.clone();
        for e in &edits {
            apply(&mut b, e);
        }
        if signed {
            resign(&mut b);
        }
        match Database::from_bytes(&b) {
            Ok(back) => {
                if !signed {
                    // no unsigned change gets past the checksums
                    prop_assert_eq!(&b, original);
                    prop_assert_eq!(&back, db);
                }
                let again = Database::from_bytes(&back.to_bytes()).unwrap();
                prop_assert_eq!(again, back);
            }
            Err(e) => {
                // every rejection explains itself
                prop_assert!(!e.to_string().is_empty());
            }
        }
    }

    #[test]
    fn mutated_configurations_are_rejected_or_round_trip(
        ops in proptest::collection::vec((0u8..6, any::<usize>(), any::<char>(), "[ -~]{0,12}"), 1..5),
    ) {
        let text = render_config(&Config::nao_paper());
        let mut lines: Vec<String> = text.lines().map(String::from).collect();
        for (op, at, ch, token) in &ops {
            let n = lines.len().max(1);
            let li = at % n;
            match op {
                0 if !lines.is_empty() => { lines.remove(li); }
                1 if !lines.is_empty() => { let l = lines[li].clone(); lines.insert(li, l); }
                2 if !lines.is_empty() => {
                    // replace the value of a `key = value` line
                    if let Some((k, _)) = lines[li].split_once(" = ") {
                        lines[li] = format!("{k} = {token}");
                    }
                }
                3 if !lines.is_empty() => {
                    let l = &mut lines[li];
                    let cut = (at / n) % (l.len() + 1);
                    if l.is_char_boundary(cut) {
                        l.insert(cut, *ch);
                    }
                }
                4 => lines.insert(li.min(lines.len()), token.clone()),
                _ if !lines.is_empty() => {
                    let l = &mut lines[li];
                    let cut = (at / n) % (l.len() + 1);
                    if l.is_char_boundary(cut) {
                        l.truncate(cut);
                    }
                }
                _ => {}
            }
        }
        let mutated = lines.join("\n");
        if let Ok(c) = parse_config(&mutated, "<fuzz>") {
            let back = parse_config(&render_config(&c), "<rendered>").unwrap();
            prop_assert_eq!(back, c);
        }
    }
}
