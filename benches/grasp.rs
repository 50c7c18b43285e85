//! Criterion benchmarks: one energy + gradient evaluation (2000 object points; default weights,
//! and without the friction-cone term as the baseline) and one
//! full grasp (initialization, annealing, polish, metrics) on the demo mug's handle.
use criterion::{Criterion, criterion_group, criterion_main};
use dexgrasp::config::Config;
use dexgrasp::energy::EnergyModel;
use dexgrasp::hand::{GradAcc, HandModel};
use dexgrasp::object::parts;
use dexgrasp::object::procedural::demo_object;
use dexgrasp::optim::driver::run_candidate;
use dexgrasp::optim::init::{ContactSlots, HullSampler, initial_pose};
use dexgrasp::validity::MetricContext;
use rand::{SeedableRng, rngs::StdRng};
use std::hint::black_box;

fn benches(c: &mut Criterion) {
    let obj = demo_object().unwrap();
    let req = parts::resolve(&obj, &["handle".into()], &[], None).unwrap();
    let cfg = Config::default();
    assert_eq!(cfg.energy.object_points, 2000);
    let m = EnergyModel::new(HandModel::default_hand(), &obj, &req, cfg).unwrap();
    let hull = HullSampler::new(&obj, &req, m.config.init.hull_inflation).unwrap();
    let slots = ContactSlots::new(&m.hand);
    let mut rng = StdRng::seed_from_u64(1);
    // a pose in contact with the handle: the result of one optimization
    let mctx = MetricContext::new(&m.hand, &obj);
    let done = run_candidate(&m, &obj, &req, &hull, &slots, &mctx, 1, 0, false);
    let q = done.pose.to_params();
    let r = done.pose.rotation;
    let contacts = done.selected.clone();
    let mut g = vec![0.0; q.len()];
    let mut acc = GradAcc::new(&m.hand);
    c.bench_function("energy_and_gradient_2000_points", |b| {
        b.iter(|| black_box(m.evaluate(black_box(&q), &r, &contacts, Some((&mut g, &mut acc)))))
    });
    // the same without the friction-cone term (six NNLS solves): its cost is the ratio
    let mut mc = m.clone();
    mc.config.weights.cone = 0.0;
    c.bench_function("energy_and_gradient_without_cone_term", |b| {
        b.iter(|| black_box(mc.evaluate(black_box(&q), &r, &contacts, Some((&mut g, &mut acc)))))
    });
    c.bench_function("energy_only_2000_points", |b| {
        b.iter(|| black_box(m.evaluate(black_box(&q), &r, &contacts, None)))
    });
    let _ = initial_pose(&m.hand, &hull, &m.config.init, &mut rng);
    let mut group = c.benchmark_group("full_grasp");
    group.sample_size(20);
    let mut i = 0;
    group.bench_function("one_candidate_single_thread", |b| {
        b.iter(|| {
            i += 1;
            black_box(run_candidate(&m, &obj, &req, &hull, &slots, &mctx, 1, i, false))
        })
    });
    group.finish();
}

// No HTML plots: criterion's plotting needs system fonts through plotters' `ttf` feature, which
// this crate's own plotters dependency (embedded font, `ab_glyph`) leaves off.
criterion_group! {
    name = grasp;
    config = Criterion::default().without_plots();
    targets = benches
}
criterion_main!(grasp);
