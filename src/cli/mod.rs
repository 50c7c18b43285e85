//! Command-line definitions (clap) and the thin glue to the library.
mod bench;
mod dataset;
mod eval;
mod grasp;
mod hand;
mod objects;
mod plan;
mod scene;
#[cfg(feature = "learn")]
mod segment;
#[cfg(feature = "learn")]
mod train;
mod view;
mod viz;

use anyhow::Result;
use clap::{Args, Parser, Subcommand};
use std::path::PathBuf;

#[derive(Parser)]
#[command(
    name = "dexgrasp",
    version,
    about = "Dexterous grasp synthesis for a MANO-style hand"
)]
struct Cli {
    /// Worker threads (default: all cores). Results do not depend on it.
    #[arg(long, global = true)]
    threads: Option<usize>,
    #[command(subcommand)]
    cmd: Cmd,
}

#[derive(Subcommand)]
enum Cmd {
    /// Synthesize grasps for one object.
    Grasp(Box<grasp::GraspArgs>),
    /// Object tools: info, generate the procedural library, sample a labelled cloud.
    Objects {
        #[command(subcommand)]
        cmd: objects::ObjectsCmd,
    },
    /// Synthesis + metrics on every object of a set file; resumable.
    Bench(bench::BenchArgs),
    /// Add the field's metrics and physics results to a grasps.json.
    Eval(eval::EvalArgs),
    /// Log a grasps.json (and its object) to rerun.
    View(view::ViewArgs),
    /// Cluttered scenes: generate bins with ground truth.
    Scene {
        #[command(subcommand)]
        cmd: scene::SceneCmd,
    },
    /// What to remove first to reach a target in a cluttered bin.
    Plan(plan::PlanArgs),
    /// UNOBench metrics, execution and timing over a folder of scenes.
    PlanBench(plan::PlanBenchArgs),
    /// Hand tools: export to MuJoCo (MJCF) or URDF.
    Hand {
        #[command(subcommand)]
        cmd: hand::HandCmd,
    },
    /// Datasets of holding grasps for the learned proposers.
    Dataset {
        #[command(subcommand)]
        cmd: dataset::DatasetCmd,
    },
    /// Train a learned proposer (CVAE or diffusion) on a dataset.
    #[cfg(feature = "learn")]
    Train(train::TrainArgs),
    /// Label the parts of an unlabelled cloud (`segment CLOUD --out labelled.ply`); train
    /// and evaluate the segmenter (`segment train`, `segment eval`).
    #[cfg(feature = "learn")]
    Segment(segment::SegmentArgs),
}

pub fn run() -> Result<()> {
    let cli = Cli::parse();
    if let Some(n) = cli.threads {
        if n == 0 {
            anyhow::bail!("--threads must be at least 1");
        }
        rayon::ThreadPoolBuilder::new().num_threads(n).build_global()?;
    }
    match cli.cmd {
        Cmd::Grasp(a) => grasp::run(*a),
        Cmd::Objects { cmd } => objects::run(cmd),
        Cmd::Bench(a) => bench::run(a),
        Cmd::Eval(a) => eval::run(a),
        Cmd::View(a) => view::run(a),
        Cmd::Scene { cmd } => scene::run(cmd),
        Cmd::Plan(a) => plan::run(a),
        Cmd::PlanBench(a) => plan::run_bench_cmd(a),
        Cmd::Hand { cmd } => hand::run(cmd),
        Cmd::Dataset { cmd } => dataset::run(cmd),
        #[cfg(feature = "learn")]
        Cmd::Train(a) => train::run(a),
        #[cfg(feature = "learn")]
        Cmd::Segment(a) => segment::run(a),
    }
}

/// `--shard K/N` (1 ≤ K ≤ N): the items with index % N == K − 1.
pub fn parse_shard(s: &str) -> std::result::Result<(usize, usize), String> {
    let (k, n) = s.split_once('/').ok_or_else(|| format!("'{s}': expected K/N"))?;
    let k: usize = k.trim().parse().map_err(|_| format!("'{s}': K is not a number"))?;
    let n: usize = n.trim().parse().map_err(|_| format!("'{s}': N is not a number"))?;
    dexgrasp::eval::set::check_shard((k, n)).map_err(|e| format!("'{s}': {e}"))?;
    Ok((k, n))
}

/// The hand from `--hand FILE`, or the embedded default.
/// `--hand`, shared by every command that builds or reads grasps.
#[derive(Args, Debug, Clone, Default)]
pub struct HandArg {
    /// Hand model JSON (the format of `hand_models/dexhand.json`, documented in
    /// `src/hand/model.rs`), a robot hand's `.urdf` (`src/hand/urdf.rs`) or MJCF `.xml`
    /// (`src/hand/mjcf.rs`; see `docs/hands.md`), or
    /// `mano:FILE[:betas=B1,B2,…]`: the user's MANO model
    /// (`MANO_RIGHT.pkl` / `MANO_LEFT.pkl` cleaned of chumpy, or an `.npz` of its arrays;
    /// see `src/hand/mano_model.rs`) with that shape; default: the embedded open MANO-style
    /// hand.
    #[arg(id = "hand", long = "hand", value_name = "FILE")]
    pub file: Option<PathBuf>,
}

impl HandArg {
    /// The hand: the file's, or the embedded one.
    pub fn load(&self) -> Result<dexgrasp::hand::HandModel> {
        load_hand(self.file.as_deref())
    }
}

/// `--scale`, shared by the commands that load an object.
#[derive(Args, Debug, Clone)]
pub struct ScaleArg {
    /// Multiply the object's coordinates by this (e.g. 0.001 for a file in millimetres);
    /// finite and > 0.
    #[arg(id = "scale", long = "scale", default_value_t = 1.0)]
    pub value: f64,
}

/// `--rerun --spawn`, shared by the commands that log to rerun.
#[derive(Args, Debug, Clone, Default)]
pub struct RerunArgs {
    /// Log what the command shows to this rerun recording (.rrd).
    #[arg(id = "rerun", long = "rerun", value_name = "FILE.rrd")]
    pub file: Option<PathBuf>,
    /// Stream to a rerun viewer (the `rerun` executable must be on PATH).
    #[arg(long)]
    pub spawn: bool,
}

pub fn load_hand(path: Option<&std::path::Path>) -> Result<dexgrasp::hand::HandModel> {
    let Some(p) = path else {
        return Ok(dexgrasp::hand::HandModel::default_hand());
    };
    match p.to_str().and_then(|s| s.strip_prefix("mano:")) {
        Some(spec) => {
            let (file, betas) = parse_mano_spec(spec)?;
            Ok(dexgrasp::hand::HandModel::load_mano(
                std::path::Path::new(file),
                &betas,
            )?)
        }
        None if p.extension().is_some_and(|e| e.eq_ignore_ascii_case("urdf")) => {
            Ok(dexgrasp::hand::HandModel::load_urdf(p)?)
        }
        None if p.extension().is_some_and(|e| e.eq_ignore_ascii_case("xml")) => {
            Ok(dexgrasp::hand::HandModel::load_mjcf(p)?)
        }
        None => Ok(dexgrasp::hand::HandModel::load(p)?),
    }
}

/// `FILE[:betas=B1,B2,…]` of `--hand mano:…`.
fn parse_mano_spec(spec: &str) -> Result<(&str, Vec<f64>)> {
    let (file, betas) = match spec.rsplit_once(":betas=") {
        Some((f, b)) => (f, Some(b)),
        None => (spec, None),
    };
    let betas = match betas {
        None => Vec::new(),
        Some(b) => b
            .split(',')
            .map(|x| {
                x.trim()
                    .parse::<f64>()
                    .ok()
                    .filter(|v| v.is_finite())
                    .ok_or_else(|| anyhow::anyhow!("--hand mano:{spec}: beta '{x}' is not a finite number"))
            })
            .collect::<Result<Vec<_>>>()?,
    };
    if file.is_empty() {
        anyhow::bail!("--hand mano:{spec}: no file");
    }
    Ok((file, betas))
}

/// Configuration from `--config FILE`, or the defaults.
pub fn load_config(path: Option<&std::path::Path>) -> Result<dexgrasp::config::Config> {
    Ok(match path {
        Some(p) => dexgrasp::config::Config::load(p)?,
        None => dexgrasp::config::Config::default(),
    })
}

/// A depth image as the object (`dexgrasp::object::depth`: 16-bit PNG, OpenCV intrinsics).
#[derive(clap::Args, Debug, Clone, Default)]
pub struct DepthArgs {
    /// Depth image (16-bit grey PNG, depth_scale m per unit, 0 = none) as the object, instead
    /// of OBJECT; needs --intrinsics.
    #[arg(long)]
    pub depth: Option<std::path::PathBuf>,
    /// OpenCV pinhole intrinsics JSON {width, height, fx, fy, cx, cy[, depth_scale (0.001)]}.
    #[arg(long)]
    pub intrinsics: Option<std::path::PathBuf>,
    /// Instance mask (8- or 16-bit grey PNG of the depth image's size): the object's pixels.
    #[arg(long)]
    pub mask: Option<std::path::PathBuf>,
    /// The mask value of the object (default: every non-zero pixel).
    #[arg(long)]
    pub mask_id: Option<u16>,
    /// Camera → object frame JSON {translation, rotation (row-major)}; default: the camera frame.
    #[arg(long)]
    pub camera_pose: Option<std::path::PathBuf>,
}

impl DepthArgs {
    /// The depth input, if --depth was given; errors for flags that need --depth or for
    /// --depth beside an OBJECT.
    pub fn input(&self, has_object: bool) -> Result<Option<dexgrasp::object::depth::DepthInput>> {
        let Some(depth) = &self.depth else {
            if self.intrinsics.is_some() || self.mask.is_some() || self.mask_id.is_some() || self.camera_pose.is_some()
            {
                anyhow::bail!("--intrinsics, --mask, --mask-id and --camera-pose need --depth");
            }
            return Ok(None);
        };
        if has_object {
            anyhow::bail!("give either OBJECT or --depth, not both");
        }
        if self.mask_id.is_some() && self.mask.is_none() {
            anyhow::bail!("--mask-id needs --mask");
        }
        let intrinsics = self
            .intrinsics
            .clone()
            .ok_or_else(|| anyhow::anyhow!("--depth needs --intrinsics (OpenCV pinhole JSON)"))?;
        Ok(Some(dexgrasp::object::depth::DepthInput {
            depth: depth.clone(),
            intrinsics,
            mask: self.mask.clone(),
            mask_id: self.mask_id,
            camera_pose: self.camera_pose.clone(),
        }))
    }
}

/// The object from a path (scaled), or the embedded demo mug.
pub fn load_object(path: Option<&std::path::Path>, scale: f64) -> Result<dexgrasp::object::Object> {
    load_object_with(path, scale, Default::default())
}

/// [`load_object`] with the unseen-side model of one-view clouds named.
pub fn load_object_with(
    path: Option<&std::path::Path>,
    scale: f64,
    unseen: dexgrasp::object::unseen::Unseen,
) -> Result<dexgrasp::object::Object> {
    Ok(match path {
        Some(p) => dexgrasp::object::Object::load_with(p, scale, unseen)?,
        None => {
            // the embedded mug is in metres: a scale for it is a mistake, not a no-op
            if scale != 1.0 {
                anyhow::bail!("--scale {scale} needs an object file (the embedded demo mug is in metres)");
            }
            dexgrasp::object::procedural::demo_object()?
        }
    })
}

/// The object a grasps file was made for: `object.source` (a path as `grasp` was given it,
/// tried as is and then beside the grasps file; the embedded demo mug by its name), loaded
/// at `scale` and checked against the file's recorded bounding box, so that a moved, changed
/// or rescaled object is an error rather than a silent mismatch.
pub fn object_of_file(
    file: &dexgrasp::output::GraspFile,
    grasps: &std::path::Path,
    scale: f64,
) -> Result<dexgrasp::object::Object> {
    let rec = &file.object;
    let obj = if rec.source == dexgrasp::object::procedural::DEMO_SOURCE {
        load_object(None, scale)?
    } else {
        let given = std::path::PathBuf::from(&rec.source);
        let beside = grasps.parent().map(|d| d.join(&given));
        let path = match beside {
            Some(b) if !given.exists() && given.is_relative() && b.exists() => b,
            _ => given,
        };
        if !path.exists() {
            anyhow::bail!(
                "{}: its object {} is not found; pass --object",
                grasps.display(),
                rec.source
            );
        }
        // as it was made: the recorded unseen-side model (files without one: none modelled)
        let unseen = match &rec.unseen {
            Some(u) => u
                .model
                .parse()
                .map_err(|e: String| anyhow::anyhow!("{}: {e}", grasps.display()))?,
            None => dexgrasp::object::unseen::Unseen::Open,
        };
        load_object_with(Some(&path), scale, unseen)?
    };
    let (lo, hi) = obj.bbox;
    let size = (hi - lo).norm().max(1e-6);
    let off = (0..3)
        .map(|k| (lo[k] - rec.bbox_min[k]).abs().max((hi[k] - rec.bbox_max[k]).abs()))
        .fold(0.0f64, f64::max);
    if off > 1e-6 * size + 1e-9 {
        anyhow::bail!(
            "{}: the object at {} is not the one these grasps were made for (its bounding box is {:.1} mm off: changed, or loaded at another --scale?); pass --object and --scale",
            grasps.display(),
            obj.source.display(),
            off * 1e3
        );
    }
    Ok(obj)
}

/// A grasps file made with another hand (its name or DoFs differ) is an error: its joint
/// values would be read against the wrong DoFs.
pub fn check_hand(
    file: &dexgrasp::output::GraspFile,
    hand: &dexgrasp::hand::HandModel,
    grasps: &std::path::Path,
) -> Result<()> {
    let names: Vec<String> = hand.dofs.iter().map(|d| d.name.clone()).collect();
    if file.hand.name != hand.name || file.hand.dof_names != names {
        anyhow::bail!(
            "{} was made with the hand '{}' ({} DoFs), not '{}' ({} DoFs): pass that hand with --hand",
            grasps.display(),
            file.hand.name,
            file.hand.dof_names.len(),
            hand.name,
            names.len()
        );
    }
    Ok(())
}

/// A grasps.json: its text and the parsed file ([`dexgrasp::output::GraspFile::read`]).
pub fn read_grasp_file(path: &std::path::Path) -> Result<(String, dexgrasp::output::GraspFile)> {
    Ok(dexgrasp::output::GraspFile::read(path)?)
}

/// Evaluation settings from a JSON file, or the defaults.
pub fn load_eval_params(path: Option<&std::path::Path>) -> Result<dexgrasp::eval::evaluate::EvalParams> {
    use anyhow::Context;
    let params: dexgrasp::eval::evaluate::EvalParams = match path {
        Some(p) => {
            serde_json::from_str(&std::fs::read_to_string(p).with_context(|| format!("reading {}", p.display()))?)
                .with_context(|| format!("malformed eval config {}", p.display()))?
        }
        None => Default::default(),
    };
    if let Some(p) = path {
        params
            .hold
            .validate()
            .with_context(|| format!("invalid eval config {}", p.display()))?;
    }
    Ok(params)
}

/// A progress bar on stderr (indicatif), drawn only when stderr is a terminal; cleared when
/// finished or dropped, so the command's own summary line follows it.
pub struct Bar(indicatif::ProgressBar);

impl Bar {
    /// `label`: the command; `unit`: what `done / total` counts.
    pub fn new(label: &str, unit: &str) -> Bar {
        let b = indicatif::ProgressBar::with_draw_target(None, indicatif::ProgressDrawTarget::stderr());
        let template = format!("{{prefix}}: [{{bar:30}}] {{pos}}/{{len}} {unit} {{msg}} ({{elapsed}})");
        if let Ok(style) = indicatif::ProgressStyle::with_template(&template) {
            b.set_style(style.progress_chars("=> "));
        }
        b.set_prefix(label.to_string());
        Bar(b)
    }
    /// `done` of `total`.
    pub fn set(&self, done: usize, total: usize) {
        self.0.set_length(total as u64);
        self.0.set_position(done as u64);
    }
    /// Text after the counts (e.g. the current object).
    pub fn message(&self, m: String) {
        self.0.set_message(m);
    }
    /// A line on stderr above the bar (printed whether or not the bar is drawn).
    #[cfg(feature = "learn")]
    pub fn line(&self, m: String) {
        self.0.suspend(|| eprintln!("{m}"));
    }
}

impl Drop for Bar {
    fn drop(&mut self) {
        self.0.finish_and_clear();
    }
}

/// A proposer by name: `hull` (None: the geometric initialization), `cvae` / `diffusion`
/// (the checkpoint built into the binary), or a checkpoint file (.safetensors).
pub fn load_proposer(
    name: &str,
    hand: &dexgrasp::hand::HandModel,
) -> Result<Option<(Box<dyn dexgrasp::learn::Proposer>, dexgrasp::output::ProposerRecord)>> {
    if name == "hull" {
        return Ok(None);
    }
    #[cfg(feature = "learn")]
    {
        use dexgrasp::learn::net::ModelKind;
        use dexgrasp::learn::proposer::{LearnedProposer, bundled};
        let (p, source) = match name {
            "cvae" | "diffusion" => {
                let kind = if name == "cvae" {
                    ModelKind::Cvae
                } else {
                    ModelKind::Diffusion
                };
                let Some(bytes) = bundled(kind) else {
                    anyhow::bail!("--proposer {name}: this build bundles no {name} checkpoint; give a checkpoint file");
                };
                let src = format!("bundled:{name}");
                (LearnedProposer::from_bytes(bytes, std::path::Path::new(&src))?, src)
            }
            path => (LearnedProposer::load(std::path::Path::new(path))?, path.to_string()),
        };
        p.check_hand(hand)?;
        let rec = dexgrasp::output::ProposerRecord {
            name: dexgrasp::learn::Proposer::name(&p),
            source: Some(source),
            refine_steps: None,
        };
        Ok(Some((Box::new(p), rec)))
    }
    #[cfg(not(feature = "learn"))]
    {
        let _ = hand;
        anyhow::bail!("--proposer {name}: this build has no learned proposers (feature `learn` off); use hull")
    }
}

#[cfg(test)]
mod tests {
    use super::{Cli, Cmd};
    use clap::Parser;
    use std::path::PathBuf;

    /// The shared flags land in their own fields whichever other flags are given (two
    /// flattened fields of one name once shared an id: `--rerun X` was read as `--hand X`;
    /// clap's own duplicate check runs only in debug builds).
    #[test]
    fn shared_flags_do_not_collide() {
        let p = |args: &[&str]| Cli::try_parse_from([&["dexgrasp"], args].concat()).unwrap().cmd;
        let some = |s: &str| Some(PathBuf::from(s));
        let Cmd::Grasp(g) = p(&["grasp", "--rerun", "r.rrd", "--hand", "h.json", "--scale", "0.5"]) else {
            panic!()
        };
        assert_eq!(
            (g.rerun.file, g.hand.file, g.scale.value),
            (some("r.rrd"), some("h.json"), 0.5)
        );
        let Cmd::Grasp(g) = p(&["grasp", "--rerun", "r.rrd"]) else {
            panic!()
        };
        assert_eq!((g.rerun.file, g.hand.file), (some("r.rrd"), None));
        let Cmd::View(v) = p(&["view", "g.json", "--rerun", "r.rrd"]) else {
            panic!()
        };
        assert_eq!((v.rerun.file, v.hand.file), (some("r.rrd"), None));
        let Cmd::Plan(v) = p(&["plan", "--scene", "s", "--target", "1", "--hand", "h.json"]) else {
            panic!()
        };
        assert_eq!((v.rerun.file, v.hand.file), (None, some("h.json")));
        let Cmd::Bench(b) = p(&["bench", "--set", "s.txt", "--out", "o", "--rerun", "r.rrd"]) else {
            panic!()
        };
        assert_eq!((b.rerun.file, b.hand.file), (some("r.rrd"), None));
    }
}
