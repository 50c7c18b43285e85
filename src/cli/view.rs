use anyhow::{Context, Result, bail};
use clap::Args;
use std::path::PathBuf;

#[derive(Args)]
pub struct ViewArgs {
    /// A grasps.json written by `dexgrasp grasp`.
    pub grasps: PathBuf,
    /// The object (default: the file's recorded source, or the embedded demo mug, checked
    /// against the file's bounding box).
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
    let (_, file) = super::read_grasp_file(&a.grasps)?;
    let hand = super::load_hand(a.hand.as_deref())?;
    super::check_hand(&file, &hand, &a.grasps)?;
    // without --object: the file's recorded source, checked against its bounding box
    let obj = match &a.object {
        Some(p) => super::load_object(Some(p), a.scale)?,
        None => super::object_of_file(&file, &a.grasps, a.scale)?,
    };
    let v = super::viz::open(a.rerun.as_deref(), a.spawn)?.context("no recording")?;
    super::viz::log_file(&v, &hand, &obj, &file.grasps)?;
    if let Some(f) = &a.rerun {
        eprintln!("wrote {}", f.display());
    }
    Ok(())
}
