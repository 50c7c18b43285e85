//! Criterion benchmark of the learned proposers' inference: 1024 proposals (batched) for the
//! demo mug's handle from each bundled model, beside 1024 hull initializations (the baseline
//! in the same process). Proposals per second = 1024 / time.
use criterion::{Criterion, criterion_group, criterion_main};
use dexgrasp::hand::HandModel;
use dexgrasp::learn::Proposer;
use dexgrasp::learn::net::ModelKind;
use dexgrasp::learn::proposer::{LearnedProposer, bundled};
use dexgrasp::object::parts;
use dexgrasp::object::procedural::demo_object;
use dexgrasp::optim::init::{HullSampler, initial_pose};
use rand::{SeedableRng, rngs::StdRng};
use std::hint::black_box;

fn benches(c: &mut Criterion) {
    let hand = HandModel::default_hand();
    let obj = demo_object().unwrap();
    let req = parts::resolve(&obj, &["handle".into()], &[], None).unwrap();
    let p = dexgrasp::config::InitParams::default();
    let hull = HullSampler::new(&obj, &req, p.hull_inflation).unwrap();
    let mut g = c.benchmark_group("proposals_1024");
    g.sample_size(10);
    g.bench_function("hull", |b| {
        b.iter(|| {
            let mut rng = StdRng::seed_from_u64(1);
            black_box((0..1024).map(|_| initial_pose(&hand, &hull, &p, &mut rng)).count())
        })
    });
    for kind in [ModelKind::Cvae, ModelKind::Diffusion] {
        let Some(bytes) = bundled(kind) else { continue };
        let m = LearnedProposer::from_bytes(bytes, std::path::Path::new(kind.name())).unwrap();
        g.bench_function(kind.name(), |b| {
            b.iter(|| black_box(m.propose(&hand, &obj, &req, 1, 0, 1024).unwrap().len()))
        });
    }
    g.finish();
}

// No HTML plots (criterion's plotting needs system fonts; see benches/grasp.rs).
criterion_group! {
    name = learn;
    config = Criterion::default().without_plots();
    targets = benches
}
criterion_main!(learn);
