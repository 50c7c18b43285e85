use anyhow::{Context, Result, bail};
use clap::Args;
use dexgrasp::object::{Object, procedural};
use dexgrasp::output::GraspFile;
use std::path::PathBuf;

#[derive(Args)]
pub struct ViewArgs {
    /// A grasps.json written by `dexgrasp grasp`.
    pub grasps: PathBuf,
    /// The object (default: the file's recorded source, or the embedded demo mug).
    #[arg(long)]
    pub object: Option<PathBuf>,
    #[arg(long, default_value_t = 1.0)]
    pub scale: f64,
    /// Write a rerun file (.rrd).
    #[arg(long)]
    pub rerun: Option<PathBuf>,
    /// Stream to a rerun viewer.
    #[arg(long)]
    pub spawn: bool,
    #[arg(long)]
    pub hand: Option<PathBuf>,
}

pub fn run(a: ViewArgs) -> Result<()> {
    if a.rerun.is_none() && !a.spawn {
        bail!("say where to send it: --rerun FILE.rrd or --spawn");
    }
    let text = std::fs::read_to_string(&a.grasps).with_context(|| format!("reading {}", a.grasps.display()))?;
    let file: GraspFile =
        serde_json::from_str(&text).with_context(|| format!("{} is not a dexgrasp grasps file", a.grasps.display()))?;
    let hand = super::load_hand(a.hand.as_deref())?;
    let obj = match &a.object {
        Some(p) => Object::load(p, a.scale)?,
        None if file.object.source.starts_with('<') => procedural::demo_object()?,
        None => Object::load(std::path::Path::new(&file.object.source), a.scale)?,
    };
    let v = super::viz::open(a.rerun.as_deref(), a.spawn)?.context("no recording")?;
    super::viz::log_file(&v, &hand, &obj, &file.grasps)?;
    if let Some(f) = &a.rerun {
        eprintln!("wrote {}", f.display());
    }
    Ok(())
}
