use anyhow::Result;
use clap::Args;
use dexgrasp::eval::evaluate::Evaluator;
use dexgrasp::object::parts;
use dexgrasp::output::write_atomic;
use std::path::PathBuf;

#[derive(Args)]
pub struct EvalArgs {
    /// A grasps.json written by `dexgrasp grasp`.
    pub grasps: PathBuf,
    /// The object to evaluate against (a mesh for physics; for a cloud run, its mesh).
    /// Omitted: the object the grasps file names (`object.source`; the embedded demo mug for
    /// grasps made on it), checked against the file's bounding box.
    #[arg(long)]
    pub object: Option<PathBuf>,
    #[command(flatten)]
    pub scale: super::ScaleArg,
    /// Output (default: <grasps stem>.eval.json next to the input).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Skip the physics tests.
    #[arg(long)]
    pub no_physics: bool,
    /// JSON overriding evaluation settings (`eval::evaluate::EvalParams`: voxel pitch, Q1
    /// friction, hold test; unknown keys rejected).
    #[arg(long)]
    pub config: Option<PathBuf>,
    #[command(flatten)]
    pub hand: super::HandArg,
}

pub fn run(a: EvalArgs) -> Result<()> {
    let (text, file) = super::read_grasp_file(&a.grasps)?;
    let hand = a.hand.load()?;
    super::check_hand(&file, &hand, &a.grasps)?;
    let obj = match &a.object {
        Some(p) => super::load_object(Some(p), a.scale.value)?,
        None => super::object_of_file(&file, &a.grasps, a.scale.value)?,
    };
    let mut params = super::load_eval_params(a.config.as_deref())?;
    if a.no_physics {
        params.physics = false;
    }
    let req = parts::resolve(&obj, &file.request.target, &file.request.avoid, None)?;
    let ev = Evaluator::new(&hand, &obj, req, params.clone());
    if let Some(n) = &ev.sim_note {
        eprintln!("note: no physics: {n}");
    }
    let staged: Vec<_> = file.grasps.iter().map(|g| g.stage_poses(&hand)).collect();
    let (evals, summary) = ev.all(&staged);
    let mut v: serde_json::Value = serde_json::from_str(&text)?;
    if let Some(gs) = v.get_mut("grasps").and_then(|g| g.as_array_mut()) {
        for (g, e) in gs.iter_mut().zip(&evals) {
            g["eval"] = serde_json::to_value(e)?;
        }
    }
    v["eval_summary"] = serde_json::to_value(&summary)?;
    v["eval_params"] = serde_json::to_value(&params)?;
    v["eval_object"] = serde_json::Value::String(obj.source.display().to_string());
    let out = a.out.unwrap_or_else(|| {
        let stem = a
            .grasps
            .file_stem()
            .map(|s| s.to_string_lossy().to_string())
            .unwrap_or_default();
        a.grasps.with_file_name(format!("{stem}.eval.json"))
    });
    write_atomic(&out, serde_json::to_string_pretty(&v)?.as_bytes())?;
    println!("{}", serde_json::to_string_pretty(&summary)?);
    eprintln!("wrote {}", out.display());
    Ok(())
}
