use anyhow::{Context, Result, bail};
use clap::Args;
use dexgrasp::learn::net::{ModelKind, save_checkpoint};
use dexgrasp::learn::train::{TrainData, TrainParams, plot_log, train};
use std::path::PathBuf;

#[derive(Args)]
pub struct TrainArgs {
    /// Dataset folder(s) written by `dataset generate` (repeatable).
    #[arg(long, required = true)]
    pub data: Vec<PathBuf>,
    /// cvae or diffusion.
    #[arg(long)]
    pub model: String,
    /// Checkpoint to write (.safetensors); the log (.log.json) and loss curve (.loss.png)
    /// go beside it.
    #[arg(long)]
    pub out: PathBuf,
    /// Epochs (default: `TrainParams`' or the config's).
    #[arg(long)]
    pub epochs: Option<usize>,
    /// Batch size (default: `TrainParams`' or the config's).
    #[arg(long)]
    pub batch: Option<usize>,
    /// Seed of initialization, batching and augmentation (deterministic on CPU).
    #[arg(long)]
    pub seed: Option<u64>,
    /// JSON overriding any training setting (`learn::train::TrainParams`; unknown keys
    /// rejected).
    #[arg(long)]
    pub config: Option<PathBuf>,
    /// cpu (default) or cuda.
    #[arg(long, default_value = "cpu")]
    pub device: String,
    #[command(flatten)]
    pub hand: super::HandArg,
}

pub fn run(a: TrainArgs) -> Result<()> {
    if a.device != "cpu" {
        bail!(
            "--device {}: this build trains on the CPU only (libtorch CPU build)",
            a.device
        );
    }
    let mut p: TrainParams = match &a.config {
        Some(path) => {
            let text = std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
            serde_json::from_str(&text).with_context(|| format!("{}: invalid training settings", path.display()))?
        }
        None => TrainParams::default(),
    };
    p.model = match a.model.as_str() {
        "cvae" => ModelKind::Cvae,
        "diffusion" => ModelKind::Diffusion,
        m => bail!("--model {m}: expected cvae or diffusion"),
    };
    if let Some(e) = a.epochs {
        p.epochs = e;
    }
    if let Some(b) = a.batch {
        p.batch = b;
    }
    if let Some(s) = a.seed {
        p.seed = s;
    }
    let hand = a.hand.load()?;
    let data = TrainData::load(&a.data)?;
    eprintln!(
        "training {} on {} grasps ({} units, {} objects)",
        p.model.name(),
        data.grasps.len(),
        data.units,
        data.objects.len()
    );
    let bar = super::Bar::new("train", "epochs");
    let (loaded, log) = train(&data, &hand, &p, &|e| {
        bar.set(e.epoch + 1, p.epochs);
        bar.message(format!("loss {:.4}", e.total));
        if let Some(s) = &e.sample {
            bar.line(format!(
                "epoch {}: loss {:.4}; samples: nearest grasp {:.2} cm, spread {:.2} cm, penetration {:.3} cm, contact {:.3} cm",
                e.epoch + 1,
                e.total,
                s.nearest_cm,
                s.spread_cm,
                s.penetration_cm,
                s.contact_cm
            ));
        }
    })?;
    drop(bar);
    let mut extra = std::collections::BTreeMap::new();
    extra.insert("train".into(), serde_json::to_string(&p)?);
    extra.insert("objects".into(), serde_json::to_string(&data.objects)?);
    extra.insert("grasps".into(), data.grasps.len().to_string());
    save_checkpoint(&a.out, &loaded.config, &loaded.vs, &extra)?;
    let stem = a.out.with_extension("");
    let log_path = PathBuf::from(format!("{}.log.json", stem.display()));
    let png_path = PathBuf::from(format!("{}.loss.png", stem.display()));
    dexgrasp::output::write_atomic(&log_path, serde_json::to_string_pretty(&log)?.as_bytes())?;
    plot_log(&log, &png_path)?;
    let last = log.epochs.last().map(|e| e.total).unwrap_or(f64::NAN);
    eprintln!(
        "{} epochs in {:.1} s, final loss {:.4} -> {} ({}, {})",
        log.epochs.len(),
        log.wall_s,
        last,
        a.out.display(),
        log_path.display(),
        png_path.display()
    );
    Ok(())
}
