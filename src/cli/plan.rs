use anyhow::{Context, Result};
use clap::Args;
use dexgrasp::output::write_atomic;
use dexgrasp::plan::bench::{ExecSelect, run_bench};
use dexgrasp::plan::execute::execute;
use dexgrasp::plan::models::ModelCache;
use dexgrasp::plan::planner::GraspLibrary;
use dexgrasp::plan::scene::Scene;
use dexgrasp::plan::world::{Mode, PlannerConfig, SceneState, plan_scene, read_observation};
use std::path::{Path, PathBuf};

#[derive(Args)]
pub struct PlanArgs {
    /// Scene folder (with scene.json, depth.png, instances.png).
    #[arg(long)]
    pub scene: PathBuf,
    /// Target: an instance id, or a name such as "the mug".
    #[arg(long)]
    pub target: String,
    /// Use the full 3D scene instead of the images.
    #[arg(long, conflicts_with = "model_free")]
    pub oracle: bool,
    /// Perceive without the object models' poses: depth steps and amodal completion only
    /// (default: each visible instance's model is fitted to its masked depth).
    #[arg(long)]
    pub model_free: bool,
    /// Simulate the plan in closed loop (grasp, lift, settle, look again, re-plan).
    #[arg(long)]
    pub execute: bool,
    /// Output plan (schema dexgrasp.plan/1); with --execute the run goes to execution.json beside it.
    #[arg(long, default_value = "plan.json")]
    pub out: PathBuf,
    /// JSON overriding planner settings (`plan::world::PlannerConfig`: perceive, fit, gt, plan, physics).
    #[arg(long)]
    pub config: Option<PathBuf>,
    #[command(flatten)]
    pub hand: super::HandArg,
    #[command(flatten)]
    pub rerun: super::RerunArgs,
}

#[derive(Args)]
pub struct PlanBenchArgs {
    /// Folder of scene folders (as written by `scene generate`).
    #[arg(long)]
    pub scenes: PathBuf,
    /// Output folder (UNOBench files, timing.csv, executions.jsonl, summary.json, report.md).
    #[arg(long)]
    pub out: PathBuf,
    /// Closed-loop executions per difficulty level (0: metrics only).
    #[arg(long, default_value_t = 0)]
    pub execute: usize,
    /// Execute exactly these queries instead: a JSON Lines file of `{"image_id", "query_object"}`
    /// (an earlier run's `executions.jsonl` or some of its lines, e.g. its failures).
    #[arg(long, value_name = "FILE.jsonl", conflicts_with = "execute")]
    pub execute_queries: Option<PathBuf>,
    /// JSON overriding planner settings (`plan::world::PlannerConfig`: perceive, fit, gt, plan, physics).
    #[arg(long)]
    pub config: Option<PathBuf>,
    #[command(flatten)]
    pub hand: super::HandArg,
}

fn planner_config(path: Option<&Path>) -> Result<PlannerConfig> {
    Ok(match path {
        Some(p) => {
            serde_json::from_str(&std::fs::read_to_string(p).with_context(|| format!("reading {}", p.display()))?)
                .with_context(|| format!("malformed planner config {}", p.display()))?
        }
        None => PlannerConfig::default(),
    })
}

fn library(hand: &super::HandArg, cfg: &PlannerConfig) -> Result<GraspLibrary> {
    Ok(GraspLibrary::new(
        hand.load()?,
        dexgrasp::config::Config::default(),
        cfg.plan.clone(),
    ))
}

pub fn run(a: PlanArgs) -> Result<()> {
    let cfg = planner_config(a.config.as_deref())?;
    let (scene, dir) = Scene::read(&a.scene)?;
    let target = scene.resolve_target(&a.target)?;
    let mode = if a.oracle {
        Mode::Oracle
    } else if a.model_free {
        Mode::ModelFree
    } else {
        Mode::Perception
    };
    let obs = if a.oracle {
        None
    } else {
        Some(read_observation(&scene, &dir)?)
    };
    let cache = ModelCache::default();
    let state = SceneState::load(scene, &dir, &cache)?;
    let lib = library(&a.hand, &cfg)?;
    let plan = plan_scene(
        &state,
        obs.as_ref().map(|(d, i)| (d.as_slice(), i.as_slice())),
        target,
        mode,
        Some(&lib),
        &cfg,
        false,
    )?;
    write_atomic(&a.out, serde_json::to_string_pretty(&plan)?.as_bytes())?;
    if let Some(v) = super::viz::open(a.rerun.file.as_deref(), a.rerun.spawn)? {
        let (depth, inst) = match &obs {
            Some((d, i)) => (d.clone(), i.clone()),
            None => {
                let r = state.render();
                (r.depth_mm, r.instances)
            }
        };
        super::viz::log_plan(&v, lib.hand(), &state, &depth, &inst, &plan)?;
    }
    let order: Vec<String> = plan
        .steps
        .iter()
        .map(|s| format!("{} ({})", s.object, s.name))
        .collect();
    eprintln!(
        "target {} ({}): {}; {} · top-level {:?} · {} path(s); order: {} -> {}",
        plan.target,
        plan.target_name,
        plan.status,
        plan.difficulty_name(),
        plan.top_objects,
        plan.paths.len(),
        order.join(", "),
        a.out.display()
    );
    if a.execute && !plan.target_visible {
        eprintln!("execution skipped: the target is not in view");
    }
    if a.execute && plan.target_visible {
        let n = state.objects.len();
        let ex = execute(state, target, mode, &lib, &cfg, n)?;
        let path = a.out.with_file_name("execution.json");
        write_atomic(&path, serde_json::to_string_pretty(&ex)?.as_bytes())?;
        let order: Vec<String> = ex.steps.iter().map(|s| format!("{} ({})", s.object, s.name)).collect();
        eprintln!(
            "execution: {} ({}) after {} removal(s): {} -> {}",
            if ex.success { "success" } else { "failure" },
            ex.outcome,
            ex.removals,
            order.join(", "),
            path.display()
        );
    }
    Ok(())
}

pub fn run_bench_cmd(a: PlanBenchArgs) -> Result<()> {
    let cfg = planner_config(a.config.as_deref())?;
    let lib = library(&a.hand, &cfg)?;
    let bar = super::Bar::new("plan-bench", "");
    let exec = match &a.execute_queries {
        Some(f) => ExecSelect::read_list(f)?,
        None => ExecSelect::PerLevel(a.execute),
    };
    let s = run_bench(&a.scenes, &a.out, &cfg, Some(&lib), &exec, &|stage, d, t| {
        bar.set(d, t);
        bar.message(stage.to_string());
    })?;
    drop(bar);
    print!("{}", dexgrasp::plan::bench::report(&s));
    Ok(())
}
