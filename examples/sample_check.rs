//! The training log's sample check ([`dexgrasp::learn::train::check_samples`]) of checkpoints
//! on a dataset: how near their noise-to-grasp samples come to the dataset's grasps.
//!   cargo run --release --example sample_check -- DATA_DIR CHECKPOINT [CHECKPOINT …]
//! `SAMPLING_STEPS=N` samples a diffusion checkpoint with N DDIM steps instead of its own.
use dexgrasp::hand::HandModel;
use dexgrasp::learn::net::load_checkpoint;
use dexgrasp::learn::train::{TrainData, TrainParams, check_samples};
use std::path::{Path, PathBuf};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let a: Vec<String> = std::env::args().collect();
    if a.len() < 3 {
        return Err("usage: sample_check DATA_DIR CHECKPOINT [CHECKPOINT …]".into());
    }
    let data = TrainData::load(&[PathBuf::from(&a[1])])?;
    let hand = HandModel::default_hand();
    let p = TrainParams::default();
    for c in &a[2..] {
        let (mut loaded, _) = load_checkpoint(&std::fs::read(c)?, Path::new(c), tch::Device::Cpu)?;
        if let (Ok(n), dexgrasp::learn::net::Model::Diffusion(m)) = (std::env::var("SAMPLING_STEPS"), &mut loaded.model)
        {
            m.sampling_steps = n.parse()?;
        }
        let s = check_samples(&loaded, &hand, &data, &p)?;
        println!(
            "{c}: nearest {:.2} cm, spread {:.2} cm, penetration {:.3} cm, contact {:.3} cm",
            s.nearest_cm, s.spread_cm, s.penetration_cm, s.contact_cm
        );
    }
    Ok(())
}
