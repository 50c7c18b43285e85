use anyhow::Result;
use clap::Args;
use dexgrasp::config::Config;
use dexgrasp::hand::HandModel;
use std::io::IsTerminal;
use std::path::PathBuf;

#[derive(Args)]
pub struct BenchArgs {
    /// Set file: one `<path> [part]` per line, relative to the file.
    #[arg(long)]
    pub set: PathBuf,
    #[arg(long, default_value_t = 32)]
    pub num: usize,
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    #[arg(long)]
    pub out: PathBuf,
    #[arg(long)]
    pub config: Option<PathBuf>,
    #[arg(long)]
    pub hand: Option<PathBuf>,
    /// Skip the physics tests.
    #[arg(long)]
    pub no_physics: bool,
    /// JSON overriding evaluation settings (voxel pitch, Q1 friction, physics constants).
    #[arg(long)]
    pub eval_config: Option<PathBuf>,
}

pub fn run(a: BenchArgs) -> Result<()> {
    let cfg = match &a.config {
        Some(p) => Config::load(p)?,
        None => Config::default(),
    };
    let hand = match &a.hand {
        Some(p) => HandModel::load(p)?,
        None => HandModel::default_hand(),
    };
    let tty = std::io::stderr().is_terminal();
    let mut ev: dexgrasp::eval::evaluate::EvalParams = match &a.eval_config {
        Some(p) => serde_json::from_str(&std::fs::read_to_string(p)?)?,
        None => Default::default(),
    };
    if a.no_physics {
        ev.physics = false;
    }
    let s = dexgrasp::eval::bench::bench(&a.set, &a.out, a.num, a.seed, &cfg, &ev, &hand, &|d, t, n| {
        if tty {
            eprint!("\rbench: {d}/{t} {n:<40}");
            if d == t {
                eprintln!();
            }
        }
    })?;
    let report = std::fs::read_to_string(a.out.join("report.md"))?;
    print!("{report}");
    if s.objects_failed > 0 {
        eprintln!("warning: {} objects failed (see per_object.csv)", s.objects_failed);
    }
    Ok(())
}
