//! `dexgrasp segment`: part labels for unlabelled clouds (`dexgrasp::learn::segment`).
use anyhow::{Context, Result, bail};
use clap::{Args, Subcommand};
use dexgrasp::learn::segment::{
    PART_CLASSES, SegmentParams, Segmenter, iou, part_classes, random_views, train_segmenter, training_cloud,
};
use dexgrasp::object::Object;
use rand::SeedableRng;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

#[derive(Args)]
#[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
pub struct SegmentArgs {
    #[command(subcommand)]
    pub cmd: Option<SegmentCmd>,
    /// Cloud to label (PLY, PCD, NPY, XYZ); its own labels, if any, are ignored.
    #[arg(required = true)]
    pub cloud: Option<PathBuf>,
    /// Labelled cloud to write (ASCII PLY with normals and `label`, plus the
    /// `<stem>.parts.json` sidecar naming the labels); each part's share and mean confidence
    /// are printed.
    #[arg(long, required = true)]
    pub out: Option<PathBuf>,
    /// Segmenter checkpoint (default: the bundled `models/segmenter.safetensors`).
    #[arg(long)]
    pub model: Option<PathBuf>,
    /// Seed of the inference subsets.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
}

#[derive(Subcommand)]
pub enum SegmentCmd {
    /// Train the segmenter on the labelled objects of a set file (development objects only:
    /// held-out objects of any `*_test.txt` beside it are refused).
    Train {
        /// Set file of the training objects (those whose parts are all in the vocabulary
        /// are used).
        #[arg(long)]
        set: PathBuf,
        /// Checkpoint to write (.safetensors); the log goes beside it (.log.json).
        #[arg(long)]
        out: PathBuf,
        /// Optimizer steps (default: `SegmentParams`' or the config's).
        #[arg(long)]
        steps: Option<usize>,
        /// Seed of initialization and of the training clouds (deterministic on CPU).
        #[arg(long)]
        seed: Option<u64>,
        /// JSON overriding any training setting (`learn::segment::SegmentParams`; unknown
        /// keys rejected).
        #[arg(long)]
        config: Option<PathBuf>,
    },
    /// Per-category mIoU (ShapeNet-part's: over each object's part classes, averaged per
    /// class over the clouds) and point accuracy on the labelled objects of a set file, on
    /// complete clouds and one-view partial clouds (σ 1 mm), seeded.
    Eval {
        /// Set file of the objects to evaluate on (meshes with labelled parts).
        #[arg(long)]
        set: PathBuf,
        /// Segmenter checkpoint (default: the bundled one).
        #[arg(long)]
        model: Option<PathBuf>,
        /// Clouds of each kind per object.
        #[arg(long, default_value_t = 4)]
        views: usize,
        /// Points per cloud.
        #[arg(long, default_value_t = 2048)]
        points: usize,
        /// Seed of the clouds and of the inference subsets.
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Report (JSON).
        #[arg(long)]
        out: PathBuf,
    },
}

/// The checkpoint of `--model`, or the bundled one.
pub fn load_segmenter(model: Option<&Path>) -> Result<Segmenter> {
    Ok(match model {
        Some(p) => {
            let bytes = std::fs::read(p).with_context(|| format!("reading {}", p.display()))?;
            Segmenter::load(&bytes, p)?
        }
        None => Segmenter::bundled()?,
    })
}

/// The labelled objects of a set file, with their classes.
fn labelled_objects(set: &Path) -> Result<Vec<(Object, Vec<i64>, String)>> {
    let entries = dexgrasp::eval::set::read_set(set)?;
    let mut out = Vec::new();
    for e in &entries {
        let obj = Object::load(&e.path, 1.0)?;
        if obj.is_cloud() {
            bail!(
                "{}: {} is a cloud; the segmenter is trained and evaluated on meshes",
                set.display(),
                e.name
            );
        }
        if let Some(c) = part_classes(&obj) {
            let cat = category(&obj.name);
            out.push((obj, c, cat));
        }
    }
    if out.is_empty() {
        bail!(
            "{}: no object whose parts are all among {:?}",
            set.display(),
            PART_CLASSES
        );
    }
    Ok(out)
}

/// Category of an object name: a procedural instance's name without its `_NN` suffix, a YCB
/// name without its number prefix.
fn category(name: &str) -> String {
    let n = match name.rsplit_once('_') {
        Some((a, b)) if b.chars().all(|c| c.is_ascii_digit()) => a,
        _ => name,
    };
    match n.split_once('_') {
        Some((a, b)) if a.chars().all(|c| c.is_ascii_digit()) => b.to_string(),
        _ => n.to_string(),
    }
}

pub fn run(a: SegmentArgs) -> Result<()> {
    match a.cmd {
        Some(SegmentCmd::Train {
            set,
            out,
            steps,
            seed,
            config,
        }) => train(&set, &out, steps, seed, config.as_deref()),
        Some(SegmentCmd::Eval {
            set,
            model,
            views,
            points,
            seed,
            out,
        }) => eval(&set, model.as_deref(), views, points, seed, &out),
        None => {
            let (Some(cloud), Some(out)) = (a.cloud, a.out) else {
                bail!("segment: give CLOUD and --out");
            };
            predict(&cloud, &out, a.model.as_deref(), a.seed)
        }
    }
}

fn train(set: &Path, out: &Path, steps: Option<usize>, seed: Option<u64>, config: Option<&Path>) -> Result<()> {
    let mut p: SegmentParams = match config {
        Some(path) => {
            let text = std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
            serde_json::from_str(&text).with_context(|| format!("{}: invalid segmenter settings", path.display()))?
        }
        None => SegmentParams::default(),
    };
    if let Some(s) = steps {
        p.steps = s;
    }
    if let Some(s) = seed {
        p.seed = s;
    }
    p.validate()?;
    let entries = dexgrasp::eval::set::read_set(set)?;
    let dir = set.parent().unwrap_or(Path::new("."));
    dexgrasp::dataset::HeldOut::beside(dir)?.check(&entries, set)?;
    let objs: Vec<(Object, Vec<i64>)> = labelled_objects(set)?.into_iter().map(|(o, c, _)| (o, c)).collect();
    eprintln!(
        "training the segmenter on {} labelled objects, {} steps of {} clouds",
        objs.len(),
        p.steps,
        p.batch
    );
    let bar = super::Bar::new("segmenter", "steps");
    let (seg, log) = train_segmenter(&objs, &p, &|s| bar.set(s, p.steps))?;
    drop(bar);
    let mut extra = BTreeMap::new();
    extra.insert("train".into(), serde_json::to_string(&p)?);
    extra.insert("objects".into(), serde_json::to_string(&log.objects)?);
    seg.save(out, &extra)?;
    let log_path = PathBuf::from(format!("{}.log.json", out.with_extension("").display()));
    dexgrasp::output::write_atomic(&log_path, serde_json::to_string_pretty(&log)?.as_bytes())?;
    let last = log.log.last();
    eprintln!(
        "{} steps in {:.1} s, final loss {:.4}, accuracy {:.3} -> {} ({})",
        p.steps,
        log.wall_s,
        last.map_or(f64::NAN, |e| e.loss),
        last.map_or(f64::NAN, |e| e.accuracy),
        out.display(),
        log_path.display()
    );
    Ok(())
}

fn eval(set: &Path, model: Option<&Path>, views: usize, points: usize, seed: u64, out: &Path) -> Result<()> {
    if views == 0 || points < 16 {
        bail!("--views must be ≥ 1 and --points ≥ 16");
    }
    let seg = load_segmenter(model)?;
    let objs = labelled_objects(set)?;
    let nc = seg.config.classes.len();
    // per category and kind: IoU sums and counts per class, points right and in all
    type Sums = (Vec<f64>, Vec<usize>, usize, usize);
    let mut rows: BTreeMap<(String, &str), Sums> = BTreeMap::new();
    let mut per_object = Vec::new();
    for (i, (obj, classes, cat)) in objs.iter().enumerate() {
        // the object's part classes (ShapeNet-part's mIoU is over them)
        let mut parts: Vec<usize> = classes.iter().map(|&c| c as usize).collect();
        parts.sort();
        parts.dedup();
        for (kind, share) in [("complete", 0.0), ("partial", 1.0)] {
            let p = SegmentParams {
                points,
                partial_share: share,
                noise_mm: 1.0,
                ..SegmentParams::default()
            };
            let mut rng = rand::rngs::StdRng::seed_from_u64(dexgrasp::math::candidate_seed(seed, i));
            let mut mious = Vec::new();
            let vs = match share > 0.0 {
                true => random_views(obj, views, dexgrasp::math::candidate_seed(seed ^ 0x5e9, i)),
                false => Vec::new(),
            };
            for v in 0..views {
                let one = vs.get(v).cloned().into_iter().collect::<Vec<_>>();
                let (pts, truth) = training_cloud(obj, classes, &one, &p, &mut rng);
                let pred = seg.predict(&pts, seed + v as u64)?;
                let truth: Vec<usize> = truth.iter().map(|&t| t as usize).collect();
                let (per, miou) = iou(&truth, &pred.labels, &parts);
                mious.push(miou);
                let e = rows
                    .entry((cat.clone(), kind))
                    .or_insert_with(|| (vec![0.0; nc], vec![0; nc], 0, 0));
                for (&c, x) in parts.iter().zip(&per) {
                    e.0[c] += x;
                    e.1[c] += 1;
                }
                e.2 += truth.iter().zip(&pred.labels).filter(|(t, l)| t == l).count();
                e.3 += truth.len();
            }
            per_object.push(serde_json::json!({
                "object": obj.name, "category": cat, "kind": kind,
                "miou": mious.iter().sum::<f64>() / mious.len() as f64,
            }));
        }
    }
    println!("| category | kind | mIoU | point accuracy |\n|---|---|---|---|");
    let mut table = Vec::new();
    for ((cat, kind), (sum, n, right, total)) in &rows {
        let per: Vec<f64> = sum
            .iter()
            .zip(n)
            .filter(|(_, n)| **n > 0)
            .map(|(s, n)| s / *n as f64)
            .collect();
        let miou = per.iter().sum::<f64>() / per.len().max(1) as f64;
        let acc = *right as f64 / (*total).max(1) as f64;
        println!("| {cat} | {kind} | {:.1} % | {:.1} % |", 100.0 * miou, 100.0 * acc);
        table.push(serde_json::json!({"category": cat, "kind": kind, "miou": miou, "accuracy": acc}));
    }
    let report = serde_json::json!({
        "set": set.display().to_string(), "views": views, "points": points, "seed": seed,
        "noise_mm": 1.0, "classes": seg.config.classes, "categories": table, "objects": per_object,
    });
    dexgrasp::output::write_atomic(out, serde_json::to_string_pretty(&report)?.as_bytes())?;
    eprintln!("-> {}", out.display());
    Ok(())
}

fn predict(cloud: &Path, out: &Path, model: Option<&Path>, seed: u64) -> Result<()> {
    let obj = Object::load(cloud, 1.0)?;
    if !obj.is_cloud() {
        bail!("{}: not a point cloud (the segmenter labels clouds)", cloud.display());
    }
    let seg = load_segmenter(model)?;
    let pts: Vec<dexgrasp::math::V3> = obj.samples.iter().map(|s| s.0).collect();
    let pred = seg.predict(&pts, seed)?;
    let names: Vec<String> = seg.config.classes.clone();
    let labels: Vec<i64> = pred.labels.iter().map(|&l| l as i64).collect();
    let nrm: Vec<dexgrasp::math::V3> = obj.samples.iter().map(|s| s.1).collect();
    dexgrasp::object::write_labelled_cloud(&names, out, &pts, Some(&nrm), &labels)?;
    for (c, k, conf) in pred.parts(0.0) {
        eprintln!(
            "{}: {} points ({:.1} %), mean confidence {:.2}",
            names[c],
            k,
            100.0 * k as f64 / pts.len() as f64,
            conf
        );
    }
    eprintln!("-> {}", out.display());
    Ok(())
}
