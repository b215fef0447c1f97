//! Choosing a robot on the command line: `--preset`, `--config` and
//! single-field overrides.

use std::path::PathBuf;

use anyhow::Result;
use clap::Args;
use omnicap_core::{Config, Problem, ZeroStep};

/// Which robot and analysis to use.
#[derive(Debug, Clone, Default, Args)]
pub struct RobotArgs {
    /// Built-in preset (default: nao-paper, the paper's Table I).
    #[arg(long, value_name = "NAME", conflicts_with = "config")]
    pub preset: Option<String>,
    /// TOML configuration file (see `omnicap config`).
    #[arg(long, value_name = "FILE")]
    pub config: Option<PathBuf>,
    /// Override the grid resolution M (intervals per axis).
    #[arg(long, value_name = "M")]
    pub grid: Option<u32>,
    /// Override the zero-step set P0.
    #[arg(long, value_name = "SET", value_parser = parse_zero_step)]
    pub zero_step: Option<ZeroStep>,
    /// Override the CoP rings R of the extended model (E1: the CoP may be
    /// held at w i / R, i = 1..R; default 1, the paper's).
    #[arg(long, value_name = "R")]
    pub cop_rings: Option<u32>,
    /// Override the CoP directions K per ring of the extended model (E1;
    /// default 1, the paper's).
    #[arg(long, value_name = "K")]
    pub cop_directions: Option<u32>,
    /// Override the double-support time T_ds after each touchdown, s
    /// (extended model E2; default 0, the paper's; needs --zero-step capsule).
    #[arg(long, value_name = "SECONDS", allow_negative_numbers = true)]
    pub double_support: Option<f64>,
}

fn parse_zero_step(s: &str) -> Result<ZeroStep, String> {
    s.parse()
        .map_err(|e: omnicap_core::CoreError| e.to_string())
}

impl RobotArgs {
    /// The configuration these arguments select, validated.
    pub fn config(&self) -> Result<Config> {
        let mut config = match (&self.config, &self.preset) {
            (Some(path), _) => omnicap_io::load_config(path)?,
            (None, Some(name)) => Config::preset(name)?,
            (None, None) => Config::nao_paper(),
        };
        if let Some(m) = self.grid {
            config.analysis.grid = m;
        }
        if let Some(zs) = self.zero_step {
            config.analysis.zero_step = zs;
        }
        if let Some(r) = self.cop_rings {
            config.analysis.cop.rings = r;
        }
        if let Some(k) = self.cop_directions {
            config.analysis.cop.directions = k;
        }
        if let Some(t) = self.double_support {
            config.robot.double_support_s = t;
        }
        Problem::new(&config)?;
        Ok(config)
    }

    /// The override flags given, by name (what `--db` cannot be combined with).
    pub fn given_flags(&self) -> Vec<&'static str> {
        [
            ("--preset", self.preset.is_some()),
            ("--config", self.config.is_some()),
            ("--grid", self.grid.is_some()),
            ("--zero-step", self.zero_step.is_some()),
            ("--cop-rings", self.cop_rings.is_some()),
            ("--cop-directions", self.cop_directions.is_some()),
            ("--double-support", self.double_support.is_some()),
        ]
        .into_iter()
        .filter_map(|(flag, set)| set.then_some(flag))
        .collect()
    }
}

/// A short name for file names and reports: `<name>-m<M>-<zero_step>`, and
/// for the extended model `-cop<R>x<K>` and `-ds<T_ds in ms>` after it
/// (`omnicap_io::cache::slug`, which also names the cache files).
pub fn slug(config: &Config) -> String {
    omnicap_io::cache::slug(config)
}
