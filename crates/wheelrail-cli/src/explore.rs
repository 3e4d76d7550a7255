//! `wheelrail explore`: serves the browser explorer (crate `wheelrail-explore`) on
//! 127.0.0.1 and prints its URL, with the session token, on stderr.

use crate::config::{ModelArgs, RunArgs, resolve};
use anyhow::{Result, bail};
use std::time::Duration;
use wheelrail_explore::{Explorer, Options};

/// Options of `wheelrail explore`.
#[derive(Debug, Clone, clap::Args)]
pub struct ExploreArgs {
    #[command(flatten)]
    pub model: ModelArgs,
    /// Port on 127.0.0.1 (the only address it listens on); 0 picks a free one.
    #[arg(long, default_value_t = 0)]
    pub port: u16,
    /// Do not open the page in a browser; only print its URL.
    #[arg(long = "no-open")]
    pub no_open: bool,
    /// Stop after this many minutes without a request.
    #[arg(long = "idle-exit", value_name = "MINUTES", allow_hyphen_values = true)]
    pub idle_exit: Option<f64>,
}

/// The model options as they were given, for the page's "copy the CLI command".
fn model_args(m: &ModelArgs) -> Vec<String> {
    let mut out = Vec::new();
    let mut push = |flag: &str, value: &str| {
        out.push(flag.to_string());
        out.push(value.to_string());
    };
    if let Some(p) = &m.preset {
        push("--preset", p);
    }
    if let Some(c) = &m.config {
        push("--config", &c.display().to_string());
    }
    if let Some(c) = &m.contact {
        push("--contact", c);
    }
    for s in &m.set {
        push("--set", s);
    }
    if let Some(v) = m.speed {
        push("--speed", &wheelrail::error::format_number(v));
    }
    if let Some(s) = &m.speed_map {
        push("--speed-map", s);
    }
    out
}

pub fn run(args: &ExploreArgs) -> Result<()> {
    let idle_exit = match args.idle_exit {
        None => None,
        Some(m) if m.is_finite() && m > 0.0 && m <= 1e6 => Some(Duration::from_secs_f64(m * 60.0)),
        Some(m) => {
            bail!("invalid value {m} for `--idle-exit`: must be > 0 and at most 1e6 minutes")
        }
    };
    let resolved = resolve(&args.model, &RunArgs::default())?;
    let explorer = Explorer::bind(Options {
        base: resolved.spec,
        preset: resolved.preset,
        model_args: model_args(&args.model),
        port: args.port,
        idle_exit,
    })?;
    let url = explorer.url();
    eprintln!("wheelrail explore: open {url}");
    eprintln!("  (Ctrl-C stops it; the token in the URL is this session's key: do not share it)");
    if !args.no_open {
        let opener = if cfg!(target_os = "macos") {
            "open"
        } else {
            "xdg-open"
        };
        if let Err(e) = std::process::Command::new(opener)
            .arg(&url)
            .stdout(std::process::Stdio::null())
            .stderr(std::process::Stdio::null())
            .spawn()
        {
            eprintln!("  (could not start `{opener}`: {e}; open the URL by hand)");
        }
    }
    explorer.serve()?;
    Ok(())
}
