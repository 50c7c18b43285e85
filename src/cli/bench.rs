use anyhow::Result;
use clap::Args;
use std::path::PathBuf;

#[derive(Args)]
pub struct BenchArgs {
    /// Set file: one `<path> [part]` per line, relative to the file.
    #[arg(long)]
    pub set: PathBuf,
    /// Grasps requested per object.
    #[arg(long, default_value_t = 32)]
    pub num: usize,
    /// Seed of every object's synthesis.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Output folder (summary.json, per_object.csv, report.md, objects/, plots); a run
    /// there with the same settings resumes.
    #[arg(long)]
    pub out: PathBuf,
    /// JSON overriding any synthesis setting (`config::Config`, as `grasp --config`).
    #[arg(long)]
    pub config: Option<PathBuf>,
    #[command(flatten)]
    pub hand: super::HandArg,
    /// Skip the physics tests.
    #[arg(long)]
    pub no_physics: bool,
    #[command(flatten)]
    pub rerun: super::RerunArgs,
    /// JSON overriding evaluation settings (`eval::evaluate::EvalParams`: voxel pitch, Q1
    /// friction, hold test; unknown keys rejected).
    #[arg(long)]
    pub eval_config: Option<PathBuf>,
    /// Initial poses: hull, cvae, diffusion (bundled) or a checkpoint file (see `grasp`).
    #[arg(long, default_value = "hull")]
    pub proposer: String,
    /// Anneal only the last N iterations of the schedule; 0: raw starts, all evaluated.
    #[arg(long)]
    pub refine_steps: Option<usize>,
    /// Only this shard, K/N (objects with index % N == K − 1): writes their results to
    /// OUT/objects/ and no summary; a run with the same settings without --shard over the
    /// collected objects/ writes it (experiments/ray/ does this on a cluster).
    #[arg(long, default_value = "1/1", value_parser = super::parse_shard)]
    pub shard: (usize, usize),
}

pub fn run(a: BenchArgs) -> Result<()> {
    let cfg = super::load_config(a.config.as_deref())?;
    let hand = a.hand.load()?;
    let mut ev = super::load_eval_params(a.eval_config.as_deref())?;
    if a.no_physics {
        ev.physics = false;
    }
    let proposer = super::load_proposer(&a.proposer, &hand)?;
    let init = dexgrasp::eval::bench::Initializer {
        proposer: proposer.as_ref().map(|p| p.0.as_ref()),
        refine_steps: a.refine_steps,
    };
    let bar = super::Bar::new("bench", "objects");
    let progress = |d: usize, t: usize, n: &str| {
        bar.set(d, t);
        bar.message(n.to_string());
    };
    if a.shard != (1, 1) {
        let t0 = std::time::Instant::now();
        let r = dexgrasp::eval::bench::bench_objects(
            &a.set, &a.out, a.shard, a.num, a.seed, &cfg, &ev, &hand, &init, &progress,
        )?;
        drop(bar);
        eprintln!(
            "shard {}/{}: {} objects ({} failed) in {:.1} s -> {}",
            a.shard.0,
            a.shard.1,
            r.len(),
            r.iter().filter(|o| o.error.is_some()).count(),
            t0.elapsed().as_secs_f64(),
            a.out.join("objects").display()
        );
        return Ok(());
    }
    let s = dexgrasp::eval::bench::bench(&a.set, &a.out, a.num, a.seed, &cfg, &ev, &hand, &init, &progress)?;
    drop(bar);
    if let Some(mut v) = super::viz::open(a.rerun.file.as_deref(), a.rerun.spawn)? {
        let entries = dexgrasp::eval::set::read_set(&a.set)?;
        for (k, e) in entries.iter().enumerate() {
            let f = a.out.join("objects").join(format!("{k:04}.json"));
            let r: dexgrasp::eval::bench::ObjectResult = serde_json::from_str(&std::fs::read_to_string(&f)?)?;
            let obj = dexgrasp::object::Object::load(&e.path, 1.0)?;
            super::viz::log_bench_object(&mut v, k, &hand, &obj, &r.poses)?;
        }
    }
    let report = std::fs::read_to_string(a.out.join("report.md"))?;
    print!("{report}");
    if s.objects_failed > 0 {
        eprintln!("warning: {} objects failed (see per_object.csv)", s.objects_failed);
    }
    Ok(())
}
