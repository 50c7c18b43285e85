use anyhow::Result;
use clap::{Args, Subcommand};
use dexgrasp::dataset::{GenerateParams, HeldOut, generate};
use std::path::PathBuf;

#[derive(Subcommand)]
pub enum DatasetCmd {
    /// Synthesize, hold-test and keep holding grasps (three stages) with the clouds the
    /// learned proposers see, over random rotations and scales; sharded and resumable.
    Generate(GenerateArgs),
}

#[derive(Args)]
pub struct GenerateArgs {
    /// Set file of development objects (experiments/sets/*.txt format).
    #[arg(long)]
    pub set: PathBuf,
    /// Holding grasps per object (over all its variants).
    #[arg(long, default_value_t = 16)]
    pub per_object: usize,
    /// Random rotations / scales / requests per object.
    #[arg(long, default_value_t = 4)]
    pub variants: usize,
    /// Cloud points per unit.
    #[arg(long, default_value_t = 1024)]
    pub points: usize,
    /// Seed; each unit's draw and synthesis depend on it and the unit's index alone.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Output folder (units/, manifest*.json).
    #[arg(long)]
    pub out: PathBuf,
    /// Candidate budget per unit, × the grasps it asks for.
    #[arg(long, default_value_t = 12)]
    pub candidates_factor: usize,
    /// This shard, K/N (units with index % N == K − 1).
    #[arg(long, default_value = "1/1", value_parser = super::parse_shard)]
    pub shard: (usize, usize),
    /// Held-out set file whose objects must not appear (repeatable; every *_test.txt beside
    /// the set file is always included).
    #[arg(long)]
    pub held_out: Vec<PathBuf>,
    /// Complete clouds only: no one-view cloud per unit (`dataset::ViewParams`).
    #[arg(long)]
    pub no_views: bool,
    /// JSON overriding any synthesis setting (`config::Config`, as `grasp --config`).
    #[arg(long)]
    pub config: Option<PathBuf>,
    #[command(flatten)]
    pub hand: super::HandArg,
}

pub fn run(cmd: DatasetCmd) -> Result<()> {
    match cmd {
        DatasetCmd::Generate(a) => {
            let config = super::load_config(a.config.as_deref())?;
            let hand = a.hand.load()?;
            let p = GenerateParams {
                per_object: a.per_object,
                variants: a.variants,
                points: a.points,
                seed: a.seed,
                shard: a.shard,
                candidates_factor: a.candidates_factor,
                ..GenerateParams::default()
            };
            let p = match a.no_views {
                true => GenerateParams { views: None, ..p },
                false => p,
            };
            let dir = match a.set.parent() {
                Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
                _ => PathBuf::from("."),
            };
            let mut files = HeldOut::test_sets_in(&dir)?;
            files.extend(a.held_out.iter().cloned());
            let held = HeldOut::from_files(&files)?;
            let bar = super::Bar::new("dataset", "units");
            let g = generate(&a.set, &a.out, &hand, &config, &p, &held, &|d, t| bar.set(d, t))?;
            drop(bar);
            let m = &g.manifest;
            for (u, why) in &m.failed {
                eprintln!("warning: unit {u} failed: {why}");
            }
            let earlier = m.units.len() - g.generated_now;
            eprintln!(
                "{} units ({} generated now, {} from an earlier run, {} failed; {} with a one-view cloud), {} holding grasps in {:.1} s -> {}",
                m.units.len(),
                g.generated_now,
                earlier,
                m.failed.len(),
                m.total_views,
                m.total_grasps,
                g.wall_s,
                a.out.display()
            );
            Ok(())
        }
    }
}
