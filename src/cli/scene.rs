use anyhow::{Context, Result, bail};
use clap::{Args, Subcommand};
use dexgrasp::plan::generate::{GenParams, generate_or_resume, load_sources, run_key};
use dexgrasp::plan::models::ModelCache;
use rayon::prelude::*;
use std::path::PathBuf;

#[derive(Subcommand)]
pub enum SceneCmd {
    /// Drop objects into a bin, render depth / instances / amodal masks, write ground truth.
    Generate(GenerateArgs),
}

#[derive(Args)]
pub struct GenerateArgs {
    /// Set file: one object per line (`<path> [part]`, relative to the file; parts ignored).
    #[arg(long)]
    pub set: PathBuf,
    /// Scenes to generate.
    #[arg(long, default_value_t = 10)]
    pub num_scenes: usize,
    /// Objects per scene, `MIN-MAX` or one number.
    #[arg(long, default_value = "8-20")]
    pub count: String,
    /// Seed; scene k is seeded from it and its number alone (any thread count).
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Number of the first scene (folder names and UNOBench image ids are start, start+1, …).
    #[arg(long, default_value_t = 0)]
    pub start: u64,
    /// Output folder; scenes go to OUT/<number> (a scene already there from the same
    /// settings, seed, objects and program version is kept; one from others is an error).
    #[arg(long)]
    pub out: PathBuf,
    /// JSON overriding generation settings (`plan::generate::GenParams`: bin, camera, timing,
    /// ground-truth thresholds; unknown keys rejected).
    #[arg(long)]
    pub config: Option<PathBuf>,
}

fn parse_count(s: &str) -> Result<(usize, usize)> {
    let (a, b) = match s.split_once('-') {
        Some((a, b)) => (a.trim().parse()?, b.trim().parse()?),
        None => {
            let n = s.trim().parse()?;
            (n, n)
        }
    };
    if a == 0 || a > b || b > 60 {
        bail!("--count must be MIN-MAX with 1 ≤ MIN ≤ MAX ≤ 60");
    }
    Ok((a, b))
}

pub fn run(cmd: SceneCmd) -> Result<()> {
    let SceneCmd::Generate(a) = cmd;
    let mut p: GenParams = match &a.config {
        Some(c) => {
            serde_json::from_str(&std::fs::read_to_string(c).with_context(|| format!("reading {}", c.display()))?)
                .with_context(|| format!("malformed generation config {}", c.display()))?
        }
        None => GenParams::default(),
    };
    p.count = parse_count(&a.count).context("--count")?;
    if a.num_scenes == 0 {
        bail!("--num-scenes must be at least 1");
    }
    let cache = ModelCache::default();
    let sources = load_sources(&a.set, &cache)?;
    let run = run_key(&a.set, &p, a.seed)?;
    std::fs::create_dir_all(&a.out).with_context(|| format!("creating {}", a.out.display()))?;
    let done = std::sync::atomic::AtomicUsize::new(0);
    let bar = super::Bar::new("scene generate", "scenes");
    let levels = (0..a.num_scenes)
        .into_par_iter()
        .map(|k| -> Result<Vec<dexgrasp::plan::graph::Difficulty>> {
            let id = a.start + k as u64;
            let dir = a.out.join(format!("{id:05}"));
            let gt = generate_or_resume(&sources, &p, run, a.seed, id, &dir)?;
            let n = done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
            bar.set(n, a.num_scenes);
            Ok(gt.queries.iter().map(|q| q.difficulty).collect())
        })
        .collect::<Result<Vec<_>>>()?;
    drop(bar);
    let mut count = std::collections::BTreeMap::new();
    for l in levels.iter().flatten() {
        *count.entry(*l).or_insert(0usize) += 1;
    }
    let count: Vec<String> = count.iter().map(|(l, n)| format!("{l} {n}")).collect();
    eprintln!(
        "{} scenes in {}; queries per level: {}",
        a.num_scenes,
        a.out.display(),
        count.join(", ")
    );
    Ok(())
}
