//! TOML configuration files (model.md section 2).

use std::path::Path;

use omnicap_core::{Config, Problem};

use crate::{IoError, Result};

/// Parses and validates a TOML configuration. `origin` names the source in
/// errors (a file name, `<preset>`, `<database>`).
pub fn parse_config(text: &str, origin: &str) -> Result<Config> {
    let config: Config = toml::from_str(text).map_err(|e| IoError::ConfigSyntax {
        origin: origin.to_string(),
        message: e.to_string().trim_end().to_string(),
    })?;
    Problem::new(&config).map_err(|source| IoError::ConfigInvalid {
        origin: origin.to_string(),
        source,
    })?;
    Ok(config)
}

/// Reads, parses and validates a configuration file. Reads only a regular
/// file of at most [`crate::MAX_TEXT_FILE_BYTES`] (what a database can
/// store; [`crate::read_text_file`]): a FIFO or device is refused
/// ([`IoError::NotRegular`]), as is a larger file ([`IoError::TooLarge`]),
/// before reading.
pub fn load_config(path: &Path) -> Result<Config> {
    let text = crate::fsutil::read_text_file(path, crate::fsutil::MAX_TEXT_FILE_BYTES)?;
    parse_config(&text, &path.display().to_string())
}

/// One TOML value as the `toml` serializer writes it (strings escaped as
/// TOML requires, floats with the digits that parse back to the same bits).
fn value(v: impl Into<toml::Value>) -> String {
    v.into().to_string()
}

/// One key of the `[robot]` table: its name, the comment above it in the
/// rendered TOML, and how to read and write it. [`ROBOT_FIELDS`] is the one
/// list of the robot's keys: the TOML template ([`render_config`]) and the
/// Python bindings' `config.robot.<key>` attributes are generated from it.
#[derive(Debug, Clone, Copy)]
pub struct RobotField {
    /// The TOML key (and Python attribute), unit in the name.
    pub key: &'static str,
    /// The comment lines above the key in [`render_config`] (without `# `;
    /// empty: none, the previous key's comment covers it).
    pub comment: &'static [&'static str],
    /// Written only when not 0 (an optional key of the extended model, or
    /// `foot_radius_m`, absent when `[robot.sole]` gives the foot).
    pub optional: bool,
    /// The value.
    pub get: fn(&omnicap_core::config::RobotConfig) -> f64,
    /// The value's place, to assign it.
    pub slot: fn(&mut omnicap_core::config::RobotConfig) -> &mut f64,
}

macro_rules! robot_fields {
    ($( $key:ident $(optional $opt:literal)? => [$($line:literal),* $(,)?] ),* $(,)?) => {
        /// The keys of the `[robot]` table in TOML order (see [`RobotField`]).
        pub const ROBOT_FIELDS: &[RobotField] = &[$(
            RobotField {
                key: stringify!($key),
                comment: &[$($line),*],
                optional: false $(|| $opt)?,
                get: |r| r.$key,
                slot: |r| &mut r.$key,
            }
        ),*];
    };
}

robot_fields! {
    foot_radius_m optional true => ["w: radius of the disk that approximates each foot [m]"],
    com_height_m => ["z0: constant height of the centre of mass [m]"],
    gravity_mps2 => ["g: gravitational acceleration [m/s^2]"],
    swing_speed_mps => ["v_max: swing foot speed; step duration tau = dist / v_max + dt_min (eq. 7) [m/s]"],
    min_step_duration_s => ["dt_min: minimum step duration (lift-off, acceleration, landing) [s]"],
    step_length_min_m => ["r_f,min: smallest landing distance from the support foot (self-collision) [m]"],
    step_length_max_m => ["r_f,max: largest landing distance from the support foot [m]"],
    theta_f_min_deg => [
        "theta_f,min / theta_f,max: landing directions, counter-clockwise from +x,",
        "in the support frame mirrored so that the swing foot is on the +y side [deg]",
    ],
    theta_f_max_deg => [],
    double_support_s optional true => [
        "T_ds: both feet stay down this long after each touchdown, the CoP at the",
        "double-support point nearest the ICP (extended model E2; optional, default 0;",
        "needs analysis.zero_step = \"capsule\") [s]",
    ],
}

/// One key of the `[robot.sole]` table (feet.md F1): its name and comment
/// in the rendered TOML, and how to read it; the table is written after
/// the `[robot]` keys of [`ROBOT_FIELDS`] when the configuration has a sole.
#[derive(Debug, Clone, Copy)]
pub struct SoleField {
    /// The TOML key under `[robot.sole]`, unit in the name.
    pub key: &'static str,
    /// The comment line above it.
    pub comment: &'static str,
    /// The value.
    pub get: fn(&omnicap_core::SoleConfig) -> f64,
}

/// The keys of the `[robot.sole]` table in TOML order.
pub const SOLE_FIELDS: &[SoleField] = &[
    SoleField {
        key: "length_m",
        comment: "L: along the foot, x of the support frame [m]",
        get: |s| s.length_m,
    },
    SoleField {
        key: "width_m",
        comment: "W: across the foot, y of the support frame [m]",
        get: |s| s.width_m,
    },
];

/// The optional `[robot.sole]` table (feet.md F1), from [`SOLE_FIELDS`];
/// empty for the disk foot, so that its files keep their bytes.
fn sole_text(sole: Option<&omnicap_core::SoleConfig>) -> String {
    let Some(s) = sole else {
        return String::new();
    };
    let mut out = String::from(
        "\n[robot.sole]\n\
         # each foot the rectangle length_m x width_m centred at the foot, its sides\n\
         # along the support frame's axes (instead of robot.foot_radius_m)\n",
    );
    for f in SOLE_FIELDS {
        out.push_str(&format!(
            "# {}\n{} = {}\n",
            f.comment,
            f.key,
            value((f.get)(s))
        ));
    }
    out
}

/// The `[robot]` table's lines, from [`ROBOT_FIELDS`].
fn robot_text(r: &omnicap_core::config::RobotConfig) -> String {
    let mut out = String::new();
    for f in ROBOT_FIELDS {
        let v = (f.get)(r);
        if f.optional && v == 0.0 {
            continue;
        }
        for line in f.comment {
            out.push_str("# ");
            out.push_str(line);
            out.push('\n');
        }
        out.push_str(&format!("{} = {}\n", f.key, value(v)));
    }
    out
}

/// Renders a configuration as a commented TOML file for users to start
/// from; [`parse_config`] reads it back to an equal [`Config`] (for every
/// configuration that validates, whatever characters its `name` holds:
/// every value is written by the `toml` serializer, only the comments and
/// the layout are fixed text). The `[robot]` keys come from [`ROBOT_FIELDS`].
pub fn render_config(c: &Config) -> String {
    let a = &c.analysis;
    let name = match &c.name {
        Some(n) => format!("name = {}\n\n", value(n.as_str())),
        None => String::new(),
    };
    format!(
        r#"# omnicap robot and analysis configuration.
# Symbols refer to the paper "Omni-directional Fall Avoidance of Bipedal
# Robots with Variable Stride Length and Step Duration" (Table I).
# Every key is required except `name` and `analysis.zero_step`.

{name}[robot]
{robot}{sole}
[analysis]
# r_cp,max: largest ICP distance from the support foot in the state domain
# (eq. 26); it must contain the whole capture basin [m]
icp_max_m = {icp}
# M: grid resolution, intervals per axis (eq. 27); (M+1)^4 states, (M+1)^2 inputs
grid = {m}
# zero-step set P0: "disk" (the paper's eq. 21, r_cp' < w) or "capsule"
# (ICP within w of the segment joining both feet, as the authors' code does)
zero_step = {zs}
{cop}"#,
        robot = robot_text(&c.robot),
        sole = sole_text(c.robot.sole.as_ref()),
        icp = value(a.icp_max_m),
        m = value(i64::from(a.grid)),
        zs = value(a.zero_step.as_str()),
        cop = cop_text(&a.cop),
    )
}

/// The optional `[analysis.cop]` table (extended model E1), empty for the
/// paper's single CoP.
fn cop_text(cop: &omnicap_core::config::CopConfig) -> String {
    if cop.is_paper() {
        return String::new();
    }
    format!(
        "\n[analysis.cop]\n\
         # CoP held during each step at w i / R (i = 1..R) from the foot centre, in the\n\
         # directions theta_cp + 2 pi j / K (j = 0..K-1): R K inputs per landing\n\
         # (extended model E1; optional, default R = K = 1, the paper's CoP)\n\
         rings = {}\n\
         directions = {}\n",
        value(i64::from(cop.rings)),
        value(i64::from(cop.directions))
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The table-generated TOML is, byte for byte, the text pinned in
    /// `tests/data/` (written by the hand-made renderer that
    /// [`ROBOT_FIELDS`] replaced): it is the database's CONF section and
    /// the cache key, so a reordered key or an edited comment fails here.
    /// The paper's model (with its name) and every optional key set.
    #[test]
    fn the_generated_template_is_the_pinned_text() {
        let mut c = Config::nao_paper();
        assert_eq!(
            render_config(&c),
            include_str!("../tests/data/render-nao-paper.toml")
        );
        c.name = None;
        c.robot.double_support_s = 0.05;
        c.analysis.zero_step = omnicap_core::ZeroStep::Capsule;
        c.analysis.cop.rings = 2;
        c.analysis.cop.directions = 3;
        c.robot.swing_speed_mps = 0.123456789;
        assert_eq!(
            render_config(&c),
            include_str!("../tests/data/render-extended.toml")
        );
    }

    /// Every key of the Rust struct is in the table, in the serializer's
    /// order: a key added to `RobotConfig` and not to `ROBOT_FIELDS` fails.
    #[test]
    fn the_field_table_lists_every_robot_key() {
        let mut c = Config::nao_paper();
        c.robot.double_support_s = 0.05;
        let v = toml::Value::try_from(&c.robot).unwrap();
        let keys: Vec<&str> = v.as_table().unwrap().keys().map(String::as_str).collect();
        let mut table: Vec<&str> = ROBOT_FIELDS.iter().map(|f| f.key).collect();
        let mut sorted = keys.clone();
        sorted.sort_unstable();
        table.sort_unstable();
        assert_eq!(table, sorted);
        // get and slot address the same field
        for (i, f) in ROBOT_FIELDS.iter().enumerate() {
            let mut r = c.robot.clone();
            *(f.slot)(&mut r) = 1000.0 + i as f64;
            assert_eq!((f.get)(&r), 1000.0 + i as f64, "{}", f.key);
            for g in ROBOT_FIELDS.iter().filter(|g| g.key != f.key) {
                assert_eq!((g.get)(&r), (g.get)(&c.robot), "{} moved {}", f.key, g.key);
            }
        }
    }

    /// The message with its causes, as the CLI prints it.
    fn chain(e: &IoError) -> String {
        let mut s = e.to_string();
        let mut cause = std::error::Error::source(e);
        while let Some(c) = cause {
            s.push_str(": ");
            s.push_str(&c.to_string());
            cause = c.source();
        }
        s
    }

    /// A fresh directory for one test.
    fn dir(tag: &str) -> std::path::PathBuf {
        let d = std::env::temp_dir().join(format!("omnicap-io-cfg-{tag}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    /// `load_config` reads regular files only, as
    /// `Database::load` does: a FIFO used to block the reader forever,
    /// /dev/zero to read until memory ran out. The check runs on another
    /// thread so that a regression fails instead of hanging.
    #[cfg(unix)]
    #[test]
    fn only_regular_files_are_read_as_configurations() {
        let d = dir("fifo");
        let fifo = d.join("robot.toml");
        assert!(
            std::process::Command::new("mkfifo")
                .arg(&fifo)
                .status()
                .unwrap()
                .success()
        );
        let (tx, rx) = std::sync::mpsc::channel();
        let p = fifo.clone();
        std::thread::spawn(move || {
            // the receiver may have given up: nothing to report then
            let _ = tx.send(load_config(&p).map(|_| ()).map_err(|e| e.to_string()));
        });
        let got = rx.recv_timeout(std::time::Duration::from_secs(10));
        if got.is_err() {
            // unblock the reader before failing
            drop(std::fs::OpenOptions::new().write(true).open(&fifo));
        }
        let e = got.expect("load_config blocked on a FIFO").unwrap_err();
        assert!(
            e.contains("robot.toml") && e.contains("is not a regular file (it is a FIFO)"),
            "{e}"
        );
        for dev in ["/dev/zero", "/dev/urandom"] {
            let e = load_config(Path::new(dev)).unwrap_err();
            assert!(
                matches!(
                    e,
                    IoError::NotRegular {
                        kind: "a character device",
                        ..
                    }
                ),
                "{e:?}"
            );
        }
        let e = load_config(&d).unwrap_err();
        assert!(
            matches!(
                e,
                IoError::NotRegular {
                    kind: "a directory",
                    ..
                }
            ),
            "{e:?}"
        );
        std::fs::remove_dir_all(&d).unwrap();
    }

    /// A configuration larger than a database can store
    /// (`MAX_CONF_BYTES`) is refused before it is read, naming the file.
    #[test]
    fn an_oversized_configuration_is_refused_unread() {
        let d = dir("big");
        let big = d.join("big.toml");
        let f = std::fs::File::create(&big).unwrap();
        f.set_len(crate::db::MAX_CONF_BYTES as u64 + 1).unwrap();
        let e = load_config(&big).unwrap_err();
        assert!(matches!(e, IoError::TooLarge { .. }), "{e:?}");
        assert!(e.to_string().contains("big.toml"), "{e}");
        // one byte less is read (and fails to parse: it is all NUL bytes)
        f.set_len(crate::db::MAX_CONF_BYTES as u64).unwrap();
        let e = load_config(&big).unwrap_err();
        assert!(matches!(e, IoError::ConfigSyntax { .. }), "{e:?}");
        std::fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn preset_renders_and_parses_back() {
        let c = Config::nao_paper();
        let text = render_config(&c);
        assert!(text.contains("foot_radius_m = 0.04"));
        assert!(text.contains("theta_f_max_deg = 160.0"));
        assert_eq!(parse_config(&text, "<preset>").unwrap(), c);
    }

    #[test]
    fn extended_model_keys_render_and_parse_back() {
        let mut c = Config::nao_paper();
        c.analysis.zero_step = omnicap_core::ZeroStep::Capsule;
        c.analysis.cop = omnicap_core::config::CopConfig {
            rings: 2,
            directions: 8,
        };
        c.robot.double_support_s = 0.05;
        let text = render_config(&c);
        assert!(text.contains("double_support_s = 0.05"), "{text}");
        assert!(text.contains("[analysis.cop]\n"), "{text}");
        assert_eq!(parse_config(&text, "t").unwrap(), c);
        // the paper's model renders without them
        let paper = render_config(&Config::nao_paper());
        assert!(
            !paper.contains("double_support") && !paper.contains("cop"),
            "{paper}"
        );
        // unknown keys inside [analysis.cop] are named
        let bad = text.replace("directions = 8", "directions = 8\nspokes = 3");
        let msg = chain(&parse_config(&bad, "t").unwrap_err());
        assert!(msg.contains("spokes"), "{msg}");
    }

    /// `[robot.sole]` renders (without `foot_radius_m`) and parses back;
    /// the disk renders without it; the errors name the table's fields, an
    /// unknown key in it, and both ways to give the foot.
    #[test]
    fn sole_renders_and_parses_back() {
        let mut c = Config::nao_paper();
        c.robot.set_sole(0.127, 0.078);
        let text = render_config(&c);
        assert!(
            text.contains("\n[robot.sole]\n") && text.contains("length_m = 0.127\n"),
            "{text}"
        );
        assert!(
            text.contains("width_m = 0.078\n[analysis]")
                || text.contains("width_m = 0.078\n\n[analysis]"),
            "{text}"
        );
        assert!(!text.contains("foot_radius_m ="), "{text}");
        assert_eq!(parse_config(&text, "t").unwrap(), c);
        let disk = render_config(&Config::nao_paper());
        assert!(
            !disk.contains("sole") && disk.contains("foot_radius_m = 0.04"),
            "{disk}"
        );
        // the table's own fields and keys
        let bad = text.replace("width_m = 0.078", "width_m = -0.078");
        let msg = chain(&parse_config(&bad, "s.toml").unwrap_err());
        assert!(
            msg.contains("s.toml") && msg.contains("robot.sole.width_m"),
            "{msg}"
        );
        let bad = text.replace("width_m = 0.078", "width_m = 0.078\nheight_m = 0.01");
        let msg = chain(&parse_config(&bad, "s.toml").unwrap_err());
        assert!(msg.contains("height_m"), "{msg}");
        let bad = text.replace("width_m = 0.078\n", "");
        let msg = chain(&parse_config(&bad, "s.toml").unwrap_err());
        assert!(msg.contains("width_m"), "{msg}");
        // the sole and the disk radius both: both named
        let both = text.replace("[robot]\n", "[robot]\nfoot_radius_m = 0.04\n");
        let msg = chain(&parse_config(&both, "s.toml").unwrap_err());
        assert!(
            msg.contains("robot.sole") && msg.contains("robot.foot_radius_m"),
            "{msg}"
        );
    }

    #[test]
    fn unknown_key_is_named() {
        let text = render_config(&Config::nao_paper()).replace("grid = 20", "grid = 20\nfoo = 1");
        let e = parse_config(&text, "robot.toml").unwrap_err();
        let msg = e.to_string();
        assert!(msg.contains("robot.toml") && msg.contains("foo"), "{msg}");
    }

    #[test]
    fn missing_key_is_named() {
        let text = render_config(&Config::nao_paper()).replace("com_height_m = 0.3\n", "");
        let msg = parse_config(&text, "r.toml").unwrap_err().to_string();
        assert!(msg.contains("com_height_m"), "{msg}");
    }

    #[test]
    fn invalid_value_is_named() {
        let text = render_config(&Config::nao_paper())
            .replace("step_length_min_m = 0.09", "step_length_min_m = 0.5");
        let msg = chain(&parse_config(&text, "r.toml").unwrap_err());
        assert!(
            msg.contains("r.toml") && msg.contains("robot.step_length_min_m"),
            "{msg}"
        );
        let text = render_config(&Config::nao_paper())
            .replace("zero_step = \"disk\"", "zero_step = \"square\"");
        let msg = chain(&parse_config(&text, "r.toml").unwrap_err());
        assert!(msg.contains("zero_step"), "{msg}");
    }

    #[test]
    fn integers_for_floats_are_accepted() {
        let text = render_config(&Config::nao_paper())
            .replace("theta_f_max_deg = 160.0", "theta_f_max_deg = 160");
        let c = parse_config(&text, "r.toml").unwrap();
        assert_eq!(c.robot.theta_f_max_deg, 160.0);
    }
}
