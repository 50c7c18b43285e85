use anyhow::{Context, Result, bail};
use clap::Args;
use dexgrasp::energy::EnergyModel;
use dexgrasp::object::parts;
use dexgrasp::output::{Timing, grasp_file, write_atomic};
use std::path::PathBuf;
use std::time::Instant;

#[derive(Args)]
pub struct GraspArgs {
    /// Object: mesh file, part folder or point cloud. Omitted: the embedded demo mug.
    pub object: Option<PathBuf>,
    /// Target part (repeatable).
    #[arg(long)]
    pub part: Vec<String>,
    /// Part to keep the hand off (repeatable).
    #[arg(long)]
    pub avoid: Vec<String>,
    /// Natural-language request, e.g. "grasp the mug by its handle".
    #[arg(long)]
    pub prompt: Option<String>,
    /// Number of grasps to return.
    #[arg(long, default_value_t = 32)]
    pub num: usize,
    /// Seed; the same seed gives the same bytes with any thread count.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Output JSON (schema dexgrasp.grasps/3).
    #[arg(long, default_value = "grasps.json")]
    pub out: PathBuf,
    /// Write each grasp's posed hand as PLY (object frame, metres) into this folder.
    #[arg(long)]
    pub export_meshes: Option<PathBuf>,
    /// JSON overriding any synthesis setting (`config::Config`: energy, weights, anneal,
    /// validity, stages; unknown keys rejected).
    #[arg(long)]
    pub config: Option<PathBuf>,
    #[command(flatten)]
    pub hand: super::HandArg,
    #[command(flatten)]
    pub scale: super::ScaleArg,
    #[command(flatten)]
    pub rerun: super::RerunArgs,
    /// Also log the optimizer trace of the first N candidates (with --rerun / --spawn).
    #[arg(long, default_value_t = 0)]
    pub trace: usize,
    /// Table plane nx,ny,nz,h in the object frame (hand stays where n·x > h).
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true)]
    pub table: Option<Vec<f64>>,
    /// Run the articulated hold test (DexGraspBench protocol, `dexgrasp::sim::hold`) on every
    /// grasp and keep only those that hold; the output records the yield.
    #[arg(long)]
    pub validate: bool,
    /// The mesh to hold-test against (needed for point clouds; default: the object itself).
    #[arg(long, requires = "validate")]
    pub validate_object: Option<PathBuf>,
    /// Segmenter checkpoint for an unlabelled cloud whose request names parts (default: the
    /// bundled `models/segmenter.safetensors`).
    #[cfg(feature = "learn")]
    #[arg(long)]
    pub segmenter: Option<PathBuf>,
    /// Initial poses: hull (geometric initialization), cvae or diffusion (the bundled
    /// checkpoints), or a checkpoint file written by `dexgrasp train`.
    #[arg(long, default_value = "hull")]
    pub proposer: String,
    /// Anneal each candidate for only the last N iterations of the schedule (refinement of
    /// proposals; default: the whole schedule). 0: the raw proposals, unrefined and
    /// unfiltered (for evaluating a proposer).
    #[arg(long)]
    pub refine_steps: Option<usize>,
    #[command(flatten)]
    pub depth: super::DepthArgs,
    /// The unseen side of a one-view cloud (a depth image, or a cloud with a camera sidecar
    /// `<stem>.camera.json`): mirror (each seen point reflected through the object's
    /// estimated centre, where the view allows) or open (nothing modelled behind it).
    #[arg(long, default_value = "mirror")]
    pub unseen: dexgrasp::object::unseen::Unseen,
}

pub fn run(a: GraspArgs) -> Result<()> {
    if a.num == 0 {
        bail!("--num must be at least 1");
    }
    let t0 = Instant::now();
    let mut config = super::load_config(a.config.as_deref())?;
    if let Some(t) = &a.table {
        if t.len() != 4 || !t.iter().all(|x| x.is_finite()) {
            bail!("--table needs four numbers nx,ny,nz,h");
        }
        // the plane n·x = h with a unit normal (energy.table); a zero normal is no plane
        let n = (t[0] * t[0] + t[1] * t[1] + t[2] * t[2]).sqrt();
        if !(n > 1e-9 && n.is_finite()) {
            bail!(
                "--table {},{},{},{}: the normal nx,ny,nz must not be zero",
                t[0],
                t[1],
                t[2],
                t[3]
            );
        }
        config.energy.table = Some([t[0] / n, t[1] / n, t[2] / n, t[3] / n]);
    }
    let hand = a.hand.load()?;
    let obj = match a.depth.input(a.object.is_some())? {
        Some(d) => dexgrasp::object::Object::from_depth(&d, a.scale.value, a.unseen)?,
        None => super::load_object_with(a.object.as_deref(), a.scale.value, a.unseen)?,
    };
    for w in &obj.warnings {
        eprintln!("warning: {w}");
    }
    let mut part = a.part.clone();
    let demo = a.object.is_none() && a.depth.depth.is_none();
    if demo && part.is_empty() && a.avoid.is_empty() && a.prompt.is_none() {
        part.push("handle".into());
    }
    // an unlabelled cloud asked for parts: the segmenter labels it
    let names_parts = !part.is_empty() || !a.avoid.is_empty() || a.prompt.is_some();
    #[cfg(feature = "learn")]
    let (obj, predicted) = match obj.is_cloud() && obj.parts == ["object"] && names_parts {
        true => {
            let (o, p) = predict_parts(&obj, a.segmenter.as_deref())?;
            (o, Some(p))
        }
        false => (obj, None),
    };
    #[cfg(not(feature = "learn"))]
    let predicted: Option<dexgrasp::output::PredictedParts> = {
        if obj.is_cloud() && obj.parts == ["object"] && names_parts {
            eprintln!("warning: this build has no segmenter (feature `learn`): the cloud's parts are not predicted");
        }
        None
    };
    let req = parts::resolve(&obj, &part, &a.avoid, a.prompt.as_deref())?;
    if let Some(r) = &req.reading {
        eprintln!("prompt read as: {r}");
    }
    let load_s = t0.elapsed().as_secs_f64();
    let t1 = Instant::now();
    let model = EnergyModel::new(hand, &obj, &req, config)?;
    let grid_s = t1.elapsed().as_secs_f64();
    let t2 = Instant::now();
    let viz = super::viz::open(a.rerun.file.as_deref(), a.rerun.spawn)?;
    if let Some(v) = &viz {
        // logged before the optimization so rerun encodes and writes it in the background
        super::viz::log_object(v, &obj)?;
    }
    let trace = if viz.is_some() { a.trace } else { 0 };
    // --validate: the articulated hold test is the driver's acceptance test
    let vobj = match &a.validate_object {
        Some(p) => Some(super::load_object(Some(p), a.scale.value)?),
        None => None,
    };
    let vobj = vobj.as_ref().unwrap_or(&obj);
    let hold_params = dexgrasp::sim::hold::HoldParams::default();
    let sim = if a.validate {
        Some(
            dexgrasp::sim::hold::HoldObject::new(vobj, &hold_params)
                .with_context(|| format!("--validate against {}", vobj.source.display()))?,
        )
    } else {
        None
    };
    let proposer = super::load_proposer(&a.proposer, &model.hand)?;
    let opts = dexgrasp::optim::Options {
        trace_first: trace,
        proposer: proposer.as_ref().map(|p| p.0.as_ref()),
        refine_steps: a.refine_steps,
        ..dexgrasp::optim::Options::new(a.num, a.seed)
    };
    let bar = super::Bar::new("grasp", "candidates");
    // candidates done, at most the budget (synthesis stops early once it has its grasps)
    let progress = |done, total| bar.set(done, total);
    let (syn, held) = match &sim {
        Some(sim) => {
            let v = dexgrasp::eval::validate::synthesize_validated(
                &model,
                &obj,
                &req,
                vobj,
                sim,
                &hold_params,
                &opts,
                &progress,
            )?;
            (v.synthesis, v.results)
        }
        None => (
            dexgrasp::eval::validate::synthesize_settled(&model, &obj, &req, &opts, &progress)?,
            Default::default(),
        ),
    };
    drop(bar);
    let optimize_s = t2.elapsed().as_secs_f64();
    if syn.grasps.is_empty() {
        if a.validate {
            bail!(
                "no grasp held the hold test among {} candidates ({} valid; --validate); nothing written",
                syn.tried,
                syn.valid
            );
        }
        bail!(
            "no valid grasp among {} candidates (thresholds in config.validity); nothing written",
            syn.tried
        );
    }
    if syn.grasps.len() < a.num {
        eprintln!(
            "warning: only {} of {} requested grasps passed the validity thresholds{} ({} candidates tried)",
            syn.grasps.len(),
            a.num,
            if a.validate { " and the hold test" } else { "" },
            syn.tried
        );
    }
    let holding = syn.grasps.iter().filter(|g| g.metrics.holds).count();
    // what predicts holding, and the settings that decide it
    let (predictor, settings) = if syn.settle_checked && model.config.validity.hold_check {
        (
            "pass the load and settle checks and the hold test",
            "validity.max_load_residual_settled, max_settle_mm, max_settle_deg, hold_check",
        )
    } else if syn.settle_checked {
        (
            "pass the load and settle checks",
            "validity.max_load_residual_settled, max_settle_mm, max_settle_deg",
        )
    } else {
        ("pass the load check", "validity.max_load_residual")
    };
    if holding < syn.grasps.len() && !a.validate {
        eprintln!(
            "warning: {} of the {} grasps {predictor} ({settings}); the rest follow them",
            holding,
            syn.grasps.len()
        );
    }
    let total_s = t0.elapsed().as_secs_f64();
    let timing = Timing {
        total_s,
        load_s,
        grid_s,
        optimize_s,
        grasps_per_second: syn.grasps.len() as f64 / (grid_s + optimize_s),
        threads: rayon::current_num_threads(),
    };
    let mut file = grasp_file(&obj, &model, &req, a.seed, a.num, &syn, timing);
    file.object.predicted_parts = predicted;
    file.proposer = Some(match &proposer {
        Some((_, rec)) => dexgrasp::output::ProposerRecord {
            refine_steps: a.refine_steps,
            ..rec.clone()
        },
        None => dexgrasp::output::ProposerRecord {
            name: "hull".into(),
            source: None,
            refine_steps: a.refine_steps,
        },
    });
    if a.validate {
        let results = held;
        for (g, s) in file.grasps.iter_mut().zip(&syn.grasps) {
            g.hold = results.get(&s.candidate).cloned();
        }
        let v = dexgrasp::output::Validation {
            object: vobj.source.display().to_string(),
            tested: results.len(),
            held: results.values().filter(|r| r.held).count(),
            held_2cm: results.values().filter(|r| r.held_strict).count(),
            params: hold_params.clone(),
        };
        eprintln!(
            "validate: {} of {} valid candidates held the articulated hold test ({} at 2 cm)",
            v.held, v.tested, v.held_2cm
        );
        file.validation = Some(v);
    }
    if let Some(dir) = &a.export_meshes {
        std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
        for (rank, g) in file.grasps.iter().enumerate() {
            let hand = &model.hand;
            for (suffix, pose) in [
                ("", g.pose(hand)),
                ("_pregrasp", g.pregrasp.pose(hand)),
                ("_squeeze", g.squeeze.pose(hand)),
            ] {
                // a MANO hand's own skinned mesh; other hands their link shapes
                let mesh = hand
                    .mano_mesh(&pose)
                    .unwrap_or_else(|| hand.posed_mesh(&hand.fk(&pose), 4));
                dexgrasp::hand::mesh::write_ply(&dir.join(format!("grasp_{rank:03}{suffix}.ply")), &mesh)?;
            }
        }
    }
    let json = serde_json::to_string_pretty(&file)?;
    write_atomic(&a.out, json.as_bytes())?;
    if let Some(v) = &viz {
        super::viz::log_result(v, &model.hand, &obj, &file.grasps, &syn.traces)?;
    }
    let n = file.grasps.len() as f64;
    let mean = |f: &dyn Fn(&dexgrasp::output::GraspRecord) -> f64| file.grasps.iter().map(f).sum::<f64>() / n;
    eprintln!(
        "{} grasps ({} candidates tried, {} valid, {} {}{}) in {:.2} s ({:.1} grasps/s); mean max penetration {:.2} mm, \
         mean fingers in contact {:.2}, mean target share {:.2} -> {}",
        file.grasps.len(),
        syn.tried,
        syn.valid,
        syn.holding,
        if a.validate { "held the hold test" } else { predictor },
        match syn.children {
            0 => String::new(),
            c => format!(
                "; {c} children of holding grasps, {} of them holding",
                syn.children_holding
            ),
        },
        total_s,
        file.timing.grasps_per_second,
        mean(&|g| g.metrics.max_penetration_mm),
        mean(&|g| g.metrics.fingers_in_contact as f64),
        mean(&|g| g.metrics.target_share),
        a.out.display()
    );
    Ok(())
}

/// Label an unlabelled cloud with the segmenter (`dexgrasp::learn::segment`, seed 1): parts
/// predicted for at least 1 % of the points; the points of rarer classes take their nearest
/// point's label among those.
#[cfg(feature = "learn")]
fn predict_parts(
    obj: &dexgrasp::object::Object,
    model: Option<&std::path::Path>,
) -> Result<(dexgrasp::object::Object, dexgrasp::output::PredictedParts)> {
    let seg = super::segment::load_segmenter(model)?;
    let pts: Vec<dexgrasp::math::V3> = obj.samples.iter().map(|s| s.0).collect();
    let pred = seg.predict(&pts, 1)?;
    let found = pred.parts(0.01);
    let keep: Vec<usize> = found.iter().map(|p| p.0).collect();
    let kept: Vec<usize> = (0..pts.len()).filter(|&i| keep.contains(&pred.labels[i])).collect();
    let tree = dexgrasp::object::kdtree::KdTree::new(&kept.iter().map(|&i| pts[i]).collect::<Vec<_>>());
    let labels: Vec<usize> = (0..pts.len())
        .map(|i| match keep.contains(&pred.labels[i]) {
            true => pred.labels[i],
            false => pred.labels[kept[tree.nearest(&pts[i]).0]],
        })
        .collect();
    let relabelled = obj.relabel_cloud(&labels, &seg.config.classes)?;
    let mut parts = Vec::new();
    for (c, n, conf) in found {
        eprintln!(
            "part predicted by the segmenter: {} ({:.0} % of the points, mean confidence {:.2})",
            seg.config.classes[c],
            100.0 * n as f64 / pts.len() as f64,
            conf
        );
        parts.push(dexgrasp::output::PredictedPart {
            name: seg.config.classes[c].clone(),
            points: n,
            mean_confidence: conf,
        });
    }
    let model = model.map_or("bundled".to_string(), |p| p.display().to_string());
    Ok((relabelled, dexgrasp::output::PredictedParts { model, parts }))
}
