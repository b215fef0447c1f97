//! Choosing a robot on the command line: `--preset`, `--config` and
//! single-field overrides.

use std::path::PathBuf;

use anyhow::Result;
use clap::Args;
use omnicap_core::{Config, Problem, ZeroStep};

/// Which robot and analysis to use.
#[derive(Debug, Clone, Args)]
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
        Problem::new(&config)?;
        Ok(config)
    }
}

/// A short name for file names and reports: `<name>-m<M>-<zero_step>`.
pub fn slug(config: &Config) -> String {
    let name = config.name.as_deref().unwrap_or("robot");
    let clean: String = name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' {
                c
            } else {
                '_'
            }
        })
        .collect();
    format!(
        "{clean}-m{}-{}",
        config.analysis.grid,
        config.analysis.zero_step.as_str()
    )
}
