//! Every configuration that validates round-trips through
//! `render_config -> parse_config` and through `Database::save -> load`,
//! whatever characters its name holds (quotes, newlines, non-ASCII).
#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)]

use omnicap_core::{Config, Problem, Solve, ZeroStep};
use omnicap_io::{Database, parse_config, render_config};
use proptest::prelude::*;

/// Characters that once broke the rendering (`{:?}` escapes are not TOML):
/// combining accents, zero-width space, DEL, ESC, NUL, quotes, backslash,
/// newlines, astral plane.
const NASTY: &[char] = &[
    '\u{301}',
    '\u{200b}',
    '\u{7f}',
    '\u{1b}',
    '\0',
    '"',
    '\'',
    '\\',
    '\n',
    '\r',
    '\t',
    '\u{feff}',
    '\u{1f600}',
    '\u{85}',
    '\u{2028}',
    '#',
    '=',
    '[',
    ']',
    '$',
];

fn name() -> impl Strategy<Value = Option<String>> {
    let ch = prop_oneof![
        3 => proptest::sample::select(NASTY),
        2 => any::<char>(),
        1 => proptest::char::range('a', 'z'),
    ];
    proptest::option::of(proptest::collection::vec(ch, 0..24).prop_map(String::from_iter))
}

prop_compose! {
    fn config()(
        name in name(),
        w in 0.005f64..0.1,
        z0 in 0.1f64..1.5,
        g in 1.0f64..30.0,
        v in 0.2f64..5.0,
        dt in 0.0f64..0.5,
        rmin in 0.05f64..0.3,
        span in 1e-3f64..0.3,
        tmin in 1.0f64..90.0,
        tspan in 1.0f64..89.0,
        icp_extra in 1e-3f64..0.5,
        grid in 2u32..5,
        capsule in any::<bool>(),
        rings in 1u32..4,
        directions in 1u32..6,
        t_ds in prop_oneof![Just(0.0), 1e-6f64..0.5],
        sole in proptest::option::of((0.01f64..0.2, 0.01f64..0.2)),
    ) -> Config {
        let mut c = Config::nao_paper();
        c.name = name;
        c.robot.foot_radius_m = w;
        c.robot.com_height_m = z0;
        c.robot.gravity_mps2 = g;
        c.robot.swing_speed_mps = v;
        c.robot.min_step_duration_s = dt;
        c.robot.step_length_min_m = rmin;
        c.robot.step_length_max_m = rmin + span;
        c.robot.theta_f_min_deg = tmin;
        c.robot.theta_f_max_deg = tmin + tspan;
        c.analysis.icp_max_m = w + icp_extra;
        c.analysis.grid = grid;
        // the extended model's keys (double support needs the capsule)
        c.analysis.zero_step = if capsule || t_ds > 0.0 { ZeroStep::Capsule } else { ZeroStep::Disk };
        c.analysis.cop = omnicap_core::config::CopConfig { rings, directions };
        c.robot.double_support_s = t_ds;
        // a sole (format version 3), with every extended key above too
        if let Some((length_m, width_m)) = sole {
            c.robot.set_sole(length_m, width_m);
            c.analysis.icp_max_m = 0.5 * length_m.min(width_m) + icp_extra;
        }
        c
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn render_then_parse_gives_the_same_config(c in config()) {
        prop_assume!(Problem::new(&c).is_ok());
        let text = render_config(&c);
        let back = parse_config(&text, "<rendered>")
            .map_err(|e| TestCaseError::fail(format!("{e}\n{text}")))?;
        prop_assert_eq!(back, c);
    }

    #[test]
    fn save_then_load_gives_the_same_database(c in config()) {
        let Ok(problem) = Problem::new(&c) else { return Ok(()) };
        let basin = Solve::new(&problem).run().unwrap();
        let db = Database::new(c, basin).unwrap();
        let back = Database::from_bytes(&db.to_bytes())
            .map_err(|e| TestCaseError::fail(e.to_string()))?;
        prop_assert_eq!(back, db);
    }
}

#[test]
fn nasty_names_round_trip_through_a_file() {
    let dir = std::env::temp_dir().join(format!("omnicap-rt-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for &ch in NASTY {
        let mut c = Config::nao_paper();
        c.analysis.grid = 3;
        c.name = Some(format!("e\u{301}{ch}x"));
        let text = render_config(&c);
        assert_eq!(parse_config(&text, "<rendered>").unwrap(), c, "{text}");
        let p = Problem::new(&c).unwrap();
        let basin = Solve::new(&p).run().unwrap();
        let db = Database::new(c, basin).unwrap();
        let path = dir.join("n.ocdb");
        db.save(&path).unwrap();
        assert_eq!(Database::load(&path).unwrap(), db);
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
