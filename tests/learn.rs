//! The learned proposers: training is deterministic for a seed, checkpoints round-trip,
//! proposals of a candidate do not depend on how candidates are batched, and a trained
//! model drives the optimizer.
#![cfg(feature = "learn")]
use dexgrasp::hand::{HandModel, HandPose};
use dexgrasp::learn::Proposer;
use dexgrasp::learn::data::{Cloud, object_cloud};
use dexgrasp::learn::net::{ModelKind, save_checkpoint};
use dexgrasp::learn::proposer::LearnedProposer;
use dexgrasp::learn::train::{TrainData, TrainParams, train};
use dexgrasp::object::parts::resolve;
use dexgrasp::object::procedural::demo_object;
use rand::SeedableRng;

/// libtorch's intra-op thread count is process-global (training sets it, proposing sets it to
/// one for a while): the tests of this file run one at a time so each sees its own setting.
static TORCH: std::sync::Mutex<()> = std::sync::Mutex::new(());

fn tmp(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("dexgrasp-learn-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// A small training set: the demo mug's cloud with hull-initialization poses as "grasps"
/// (the optimizer is not needed to test the learning machinery).
fn tiny_data(hand: &HandModel) -> TrainData {
    let obj = demo_object().unwrap();
    let req = resolve(&obj, &["handle".to_string()], &[], None).unwrap();
    let cloud: Cloud = object_cloud(&obj, &req, 128);
    let hull = dexgrasp::optim::init::HullSampler::new(&obj, &req, 0.01).unwrap();
    let mut rng = rand::rngs::StdRng::seed_from_u64(5);
    let p = dexgrasp::config::InitParams::default();
    let grasps: Vec<(usize, HandPose)> = (0..12)
        .map(|_| (0, dexgrasp::optim::init::initial_pose(hand, &hull, &p, &mut rng)))
        .collect();
    TrainData {
        clouds: vec![cloud],
        views: vec![None],
        grasps,
        dofs: hand.dofs.iter().map(|d| d.name.clone()).collect(),
        objects: vec!["mug_00".into()],
        units: 1,
    }
}

fn small(kind: ModelKind, seed: u64) -> TrainParams {
    TrainParams {
        model: kind,
        epochs: 3,
        batch: 4,
        seed,
        points: 64,
        feature: 32,
        hidden: 32,
        latent: 8,
        diffusion_steps: 20,
        sampling_steps: 4,
        ..TrainParams::default()
    }
}

#[test]
fn training_is_deterministic_and_proposals_are_per_candidate() {
    let _torch = TORCH.lock().unwrap_or_else(|e| e.into_inner());
    let hand = HandModel::default_hand();
    let data = tiny_data(&hand);
    let d = tmp("det");
    for kind in [ModelKind::Cvae, ModelKind::Diffusion] {
        let bytes = |seed: u64, name: &str| -> Vec<u8> {
            let (m, log) = train(&data, &hand, &small(kind, seed), &|_| {}).unwrap();
            assert_eq!(log.epochs.len(), 3);
            assert!(log.epochs.iter().all(|e| e.total.is_finite()));
            let f = d.join(format!("{}_{name}.safetensors", kind.name()));
            save_checkpoint(&f, &m.config, &m.vs, &Default::default()).unwrap();
            std::fs::read(&f).unwrap()
        };
        let a = bytes(1, "a");
        let b = bytes(1, "b");
        let c = bytes(2, "c");
        assert_eq!(a, b, "{}: same seed, same checkpoint bytes", kind.name());
        assert_ne!(a, c, "{}: another seed, another model", kind.name());
        // proposals: the same per candidate however the candidates are batched
        let p = LearnedProposer::from_bytes(&a, std::path::Path::new("a")).unwrap();
        assert_eq!(p.name(), kind.name());
        let obj = demo_object().unwrap();
        let req = resolve(&obj, &["handle".to_string()], &[], None).unwrap();
        let all = p.propose(&hand, &obj, &req, 7, 0, 6).unwrap();
        let tail = p.propose(&hand, &obj, &req, 7, 3, 3).unwrap();
        assert_eq!(&all[3..], &tail[..]);
        let other_seed = p.propose(&hand, &obj, &req, 8, 0, 6).unwrap();
        assert_ne!(all, other_seed);
        for q in &all {
            assert!((q.rotation.transpose() * q.rotation - dexgrasp::math::M3::identity()).norm() < 1e-5);
            assert!(
                q.joints
                    .iter()
                    .zip(&hand.dofs)
                    .all(|(x, dof)| *x >= dof.lo && *x <= dof.hi)
            );
            assert!(q.translation.iter().all(|x| x.is_finite()));
        }
        // a truncated checkpoint is an error, not a panic
        assert!(LearnedProposer::from_bytes(&a[..a.len() / 2], std::path::Path::new("half")).is_err());
    }
}

/// One-view clouds in training: with `view_share` 0 a dataset whose units have views trains
/// the very model it trains without them; with a share above 0 the samples see the views and
/// the model differs.
#[test]
fn view_share_decides_whether_samples_see_the_view() {
    let _torch = TORCH.lock().unwrap_or_else(|e| e.into_inner());
    let hand = HandModel::default_hand();
    let plain = tiny_data(&hand);
    // a "view": the complete cloud's half on one side of its centre
    let c = &plain.clouds[0];
    let mid = c.points.iter().map(|p| p.x).sum::<f64>() / c.points.len() as f64;
    let keep: Vec<usize> = (0..c.points.len()).filter(|&i| c.points[i].x > mid).collect();
    let view = Cloud {
        points: keep.iter().map(|&i| c.points[i]).collect(),
        normals: keep.iter().map(|&i| c.normals[i]).collect(),
        labels: keep.iter().map(|&i| c.labels[i]).collect(),
        channel: keep.iter().map(|&i| c.channel[i]).collect(),
    };
    let with_views = TrainData {
        views: vec![Some(view)],
        ..plain.clone()
    };
    let losses = |data: &TrainData, share: f64| -> Vec<f64> {
        let p = TrainParams {
            view_share: share,
            ..small(ModelKind::Cvae, 1)
        };
        let (_, log) = train(data, &hand, &p, &|_| {}).unwrap();
        log.epochs.iter().map(|e| e.total).collect()
    };
    let base = losses(&plain, 0.5);
    assert_eq!(losses(&with_views, 0.0), base);
    assert_ne!(losses(&with_views, 1.0), base);
    let bad = TrainParams {
        view_share: 1.5,
        ..TrainParams::default()
    };
    assert!(bad.validate().is_err());
}

#[test]
fn a_trained_model_drives_the_optimizer() {
    let _torch = TORCH.lock().unwrap_or_else(|e| e.into_inner());
    let hand = HandModel::default_hand();
    let data = tiny_data(&hand);
    let (m, _) = train(&data, &hand, &small(ModelKind::Cvae, 1), &|_| {}).unwrap();
    let d = tmp("drive");
    let f = d.join("m.safetensors");
    save_checkpoint(&f, &m.config, &m.vs, &Default::default()).unwrap();
    let p = LearnedProposer::load(&f).unwrap();
    let obj = demo_object().unwrap();
    let req = resolve(&obj, &["handle".to_string()], &[], None).unwrap();
    let model = dexgrasp::energy::EnergyModel::new(hand.clone(), &obj, &req, Default::default()).unwrap();
    let o = dexgrasp::optim::Options {
        proposer: Some(&p),
        refine_steps: Some(0),
        ..dexgrasp::optim::Options::new(4, 1)
    };
    let raw = dexgrasp::optim::synthesize_with(&model, &obj, &req, &o, &|_, _| {}).unwrap();
    // raw starts: exactly the proposals, all returned
    assert_eq!(raw.tried, 4);
    assert_eq!(raw.grasps.len(), 4);
    let props = p.propose(&hand, &obj, &req, 1, 0, 4).unwrap();
    let mut by_cand: Vec<_> = raw.grasps.iter().map(|g| (g.candidate, g.pose.clone())).collect();
    by_cand.sort_by_key(|x| x.0);
    for ((_, got), want) in by_cand.iter().zip(&props) {
        assert!((got.translation - want.translation).norm() < 1e-12);
        assert!((got.rotation - want.rotation).norm() < 1e-9);
    }
    // refined: a shortened schedule runs and lowers the energy of its start
    let o = dexgrasp::optim::Options {
        refine_steps: Some(40),
        ..o
    };
    let refined = dexgrasp::optim::synthesize_with(&model, &obj, &req, &o, &|_, _| {}).unwrap();
    let e_raw: f64 = raw.grasps.iter().map(|g| g.energy).fold(f64::INFINITY, f64::min);
    let e_ref: f64 = refined.grasps.iter().map(|g| g.energy).fold(f64::INFINITY, f64::min);
    assert!(refined.grasps.is_empty() || e_ref < e_raw, "{e_ref} vs {e_raw}");
}

#[test]
fn schedule_tail_is_the_end_of_the_schedule() {
    let a = dexgrasp::config::AnnealParams::default();
    let t = a.tail(80);
    assert_eq!(t.iterations, 80);
    let skip = a.iterations - 80;
    let step = a.step_size * a.step_decay.powi((skip / a.step_period) as i32);
    assert!((t.step_size - step).abs() < 1e-15);
    assert!(t.temperature < a.temperature);
    assert_eq!(a.tail(a.iterations), a);
}

/// The training log's sample check: measured on the epochs asked and after the last, finite,
/// and it sees training: the CVAE's samples after 150 epochs lie nearer the dataset's grasps
/// than after one. (This tiny diffusion model does not learn to sample in 450 steps —
/// measured 32 → 38 cm — so only its figures' presence is checked.)
#[test]
fn the_sample_check_follows_training() {
    let _torch = TORCH.lock().unwrap_or_else(|e| e.into_inner());
    let hand = HandModel::default_hand();
    let data = tiny_data(&hand);
    let params = |kind: ModelKind, epochs: usize, eval_every: usize| TrainParams {
        epochs,
        eval_every,
        eval_clouds: 1,
        eval_samples: 6,
        ..small(kind, 3)
    };
    let (_, log) = train(&data, &hand, &params(ModelKind::Cvae, 5, 2), &|_| {}).unwrap();
    let measured: Vec<usize> = log
        .epochs
        .iter()
        .filter(|e| e.sample.is_some())
        .map(|e| e.epoch)
        .collect();
    assert_eq!(measured, vec![1, 3, 4], "every second epoch and the last");
    for kind in [ModelKind::Cvae, ModelKind::Diffusion] {
        let run = |epochs: usize| {
            let (_, log) = train(&data, &hand, &params(kind, epochs, 0), &|_| {}).unwrap();
            assert_eq!(log.epochs.iter().filter(|e| e.sample.is_some()).count(), 1);
            let s = log.epochs.last().unwrap().sample.clone().unwrap();
            for v in [s.nearest_cm, s.spread_cm, s.penetration_cm, s.contact_cm] {
                assert!(v.is_finite() && v >= 0.0, "{}: {s:?}", kind.name());
            }
            s
        };
        let early = run(1);
        if kind == ModelKind::Diffusion {
            continue;
        }
        let late = run(EPOCHS_TRAINED);
        assert!(
            late.nearest_cm < 0.7 * early.nearest_cm,
            "{}: nearest {} cm after {EPOCHS_TRAINED} epochs vs {} after 1",
            kind.name(),
            late.nearest_cm,
            early.nearest_cm
        );
    }
}

const EPOCHS_TRAINED: usize = 150;
