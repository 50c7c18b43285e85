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
    #[command(flatten)]
    pub scale: super::ScaleArg,
    #[command(flatten)]
    pub rerun: super::RerunArgs,
    #[command(flatten)]
    pub hand: super::HandArg,
}

pub fn run(a: ViewArgs) -> Result<()> {
    if a.rerun.file.is_none() && !a.rerun.spawn {
        bail!("say where to send it: --rerun FILE.rrd or --spawn");
    }
    let (_, file) = super::read_grasp_file(&a.grasps)?;
    let hand = a.hand.load()?;
    super::check_hand(&file, &hand, &a.grasps)?;
    // without --object: the file's recorded source, checked against its bounding box
    let obj = match &a.object {
        Some(p) => super::load_object(Some(p), a.scale.value)?,
        None => super::object_of_file(&file, &a.grasps, a.scale.value)?,
    };
    let v = super::viz::open(a.rerun.file.as_deref(), a.rerun.spawn)?.context("no recording")?;
    super::viz::log_file(&v, &hand, &obj, &file.grasps)?;
    if let Some(f) = &a.rerun.file {
        eprintln!("wrote {}", f.display());
    }
    Ok(())
}
