//! `plan-bench`: UNOBench metrics over a folder of generated scenes in the three modes —
//! perception (model-based: pose fitting), model-free perception and the oracle — planning
//! time, and closed-loop execution on a sample of queries.
//!
//! Every query of every scene's `gt.json` is one sample; `image_id` is the scene folder's
//! number (folders are visited in name order; a name that is not a number gets its index).
use crate::error::{Error, Result};
use crate::plan::execute::{Execution, execute};
use crate::plan::generate::read_gt;
use crate::plan::graph::{Graph, LEVELS};
use crate::plan::models::ModelCache;
use crate::plan::planner::GraspLibrary;
use crate::plan::scene::Scene;
use crate::plan::unobench::{GtRecord, PredRecord, Report, evaluate, model_output};
use crate::plan::world::{Mode, PlannerConfig, SceneState, infer_graph, plan_scene, read_observation};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Timing of one scene (ms).
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct SceneTiming {
    pub image_id: u64,
    pub objects: usize,
    /// Model-based perception graph from the images (pose fitting and the fitted render).
    pub graph_ms: f64,
    /// Model-free perception graph from the images.
    pub graph_model_free_ms: f64,
    /// A full model-free plan (graph + paths + order, grasp checks excluded) for the scene's
    /// first query.
    pub plan_ms: f64,
}

/// One execution record.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct ExecRecord {
    pub image_id: u64,
    pub query_object: u16,
    pub difficulty: String,
    pub execution: Execution,
}

/// Which queries `plan-bench` executes in closed loop.
#[derive(Debug, Clone, PartialEq)]
pub enum ExecSelect {
    /// The first `n` queries of each level in scene order (0: none).
    PerLevel(usize),
    /// These (image id, query object) pairs, e.g. the failures of an earlier run, and the
    /// file they came from ([`ExecSelect::read_list`]); every one must be a query of the scenes.
    Listed(BTreeSet<(u64, u16)>, PathBuf),
}

impl ExecSelect {
    /// A list of queries from a JSON Lines file: one object per line with `image_id` and
    /// `query_object` — the layout of `executions.jsonl` (its `difficulty` and `execution`
    /// are allowed and ignored, any other key is an error), so an earlier run's lines can be
    /// passed back, e.g. `grep '"success":false' executions.jsonl`. Blank lines are skipped.
    pub fn read_list(path: &Path) -> Result<ExecSelect> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
        let bad = |line: usize, msg: String| Error::Malformed {
            what: "query list",
            path: path.to_path_buf(),
            msg: format!("line {line}: {msg}"),
        };
        let mut set = BTreeSet::new();
        for (i, l) in text.lines().enumerate().filter(|(_, l)| !l.trim().is_empty()) {
            let v: serde_json::Map<String, serde_json::Value> =
                serde_json::from_str(l).map_err(|e| bad(i + 1, e.to_string()))?;
            if let Some(k) = v
                .keys()
                .find(|k| !["image_id", "query_object", "difficulty", "execution"].contains(&k.as_str()))
            {
                return Err(bad(i + 1, format!("unknown key '{k}'")));
            }
            let num = |k: &str| {
                v.get(k)
                    .and_then(serde_json::Value::as_u64)
                    .ok_or_else(|| bad(i + 1, format!("'{k}' must be a non-negative integer")))
            };
            let q =
                u16::try_from(num("query_object")?).map_err(|_| bad(i + 1, "'query_object' is too large".into()))?;
            set.insert((num("image_id")?, q));
        }
        Ok(ExecSelect::Listed(set, path.to_path_buf()))
    }

    /// The picked queries (scene index, query) of the scenes' queries (`scenes[i]`: scene
    /// `i`'s), levels in report order for `PerLevel`, scene order for `Listed`.
    pub fn pick<'a>(&self, scenes: &[&'a [GtRecord]]) -> Result<Vec<(usize, &'a GtRecord)>> {
        let mut picked = Vec::new();
        let all = || {
            scenes
                .iter()
                .enumerate()
                .flat_map(|(si, r)| r.iter().map(move |g| (si, g)))
        };
        match self {
            ExecSelect::PerLevel(n) => {
                for lvl in LEVELS {
                    picked.extend(all().filter(|(_, g)| g.new_difficulty == lvl).take(*n));
                }
            }
            ExecSelect::Listed(set, from) => {
                picked.extend(all().filter(|(_, g)| set.contains(&(g.image_id, g.query_object))));
                if picked.len() < set.len() {
                    let have: BTreeSet<(u64, u16)> = picked.iter().map(|(_, g)| (g.image_id, g.query_object)).collect();
                    let (i, q) = set.difference(&have).next().copied().unwrap_or_default();
                    return Err(Error::Scene(format!(
                        "{}: listed query (image {i}, object {q}) is not a query of these scenes",
                        from.display()
                    )));
                }
            }
        }
        Ok(picked)
    }
}

/// `summary.json`.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct BenchSummary {
    pub scenes: usize,
    pub queries: usize,
    pub queries_per_level: BTreeMap<String, usize>,
    /// Model-based perception (pose fitting).
    pub perception: Report,
    pub model_free: Report,
    pub oracle: Report,
    /// Execution success rate per level (perception mode) and the number of runs.
    pub execution: BTreeMap<String, (f64, usize)>,
    /// Median and max model-free planning time (ms) over scenes with ≥ 18 objects, and over
    /// all.
    pub plan_ms_large: (f64, f64),
    pub plan_ms_all: (f64, f64),
    /// Median and max model-based perception time (ms: pose fitting and render) over scenes
    /// with ≥ 18 objects.
    pub graph_ms_large: (f64, f64),
    pub config: PlannerConfig,
}

fn image_id(dir: &Path, index: usize) -> u64 {
    dir.file_name()
        .and_then(|n| n.to_str())
        .and_then(|n| n.parse().ok())
        .unwrap_or(index as u64)
}

/// Scene folders (those holding a `scene.json`) under `dir`, in name order.
pub fn scene_dirs(dir: &Path) -> Result<Vec<PathBuf>> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir)
        .map_err(|e| Error::io(dir, e))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.join("scene.json").is_file())
        .collect();
    v.sort();
    if v.is_empty() {
        return Err(Error::Scene(format!(
            "{}: no scene folders (with scene.json)",
            dir.display()
        )));
    }
    Ok(v)
}

struct SceneOut {
    gts: Vec<GtRecord>,
    perception: Vec<PredRecord>,
    model_free: Vec<PredRecord>,
    oracle: Vec<PredRecord>,
    timing: SceneTiming,
}

fn preds(graph: &Graph, id: u64, queries: &[u16]) -> Vec<PredRecord> {
    queries
        .iter()
        .map(|&t| {
            let model_output = if graph.nodes.contains(&t) {
                let q = graph.query(t);
                model_output(&q.paths, &q.top_objects)
            } else {
                // not seen: no answer
                "<think></think><answer>[]</answer>".into()
            };
            PredRecord {
                image_id: id,
                query_object: t,
                model_output,
            }
        })
        .collect()
}

fn run_scene(dir: &Path, index: usize, cache: &ModelCache, cfg: &PlannerConfig) -> Result<SceneOut> {
    let id = image_id(dir, index);
    let (scene, sdir) = Scene::read(dir)?;
    let gt = read_gt(dir)?;
    let (depth, inst) = read_observation(&scene, &sdir)?;
    let state = SceneState::load(scene, &sdir, cache)?;
    let t0 = Instant::now();
    let pg = infer_graph(&state, Some((&depth, &inst)), Mode::Perception, cfg)?;
    let graph_ms = t0.elapsed().as_secs_f64() * 1e3;
    let t0 = Instant::now();
    let fg = infer_graph(&state, Some((&depth, &inst)), Mode::ModelFree, cfg)?;
    let graph_model_free_ms = t0.elapsed().as_secs_f64() * 1e3;
    let og = infer_graph(&state, None, Mode::Oracle, cfg)?;
    let queries: Vec<u16> = gt.queries.iter().map(|q| q.target).collect();
    let gts = gt
        .queries
        .iter()
        .map(|q| GtRecord {
            image_id: id,
            query_object: q.target,
            occlusion_paths: q.paths.clone(),
            top_objects: q.top_objects.clone(),
            new_difficulty: q.difficulty.name().into(),
        })
        .collect();
    let plan_ms = match queries.first() {
        Some(&t) => {
            let t1 = Instant::now();
            plan_scene(&state, Some((&depth, &inst)), t, Mode::ModelFree, None, cfg, false)?;
            t1.elapsed().as_secs_f64() * 1e3
        }
        None => 0.0,
    };
    Ok(SceneOut {
        gts,
        perception: preds(&pg, id, &queries),
        model_free: preds(&fg, id, &queries),
        oracle: preds(&og, id, &queries),
        timing: SceneTiming {
            image_id: id,
            objects: state.objects.len(),
            graph_ms,
            graph_model_free_ms,
            plan_ms,
        },
    })
}

fn median_max(mut v: Vec<f64>) -> (f64, f64) {
    if v.is_empty() {
        return (0.0, 0.0);
    }
    v.sort_by(f64::total_cmp);
    (v[v.len() / 2], v[v.len() - 1])
}

fn write_json<T: Serialize>(path: &Path, v: &T) -> Result<()> {
    let s = serde_json::to_string_pretty(v).map_err(|e| Error::Scene(format!("json: {e}")))?;
    crate::output::write_atomic(path, s.as_bytes())
}

fn jsonl<T: Serialize>(v: &[T]) -> Result<String> {
    let mut s = String::new();
    for r in v {
        s += &serde_json::to_string(r).map_err(|e| Error::Scene(format!("json: {e}")))?;
        s.push('\n');
    }
    Ok(s)
}

/// Run the benchmark; writes `unobench_gt.json`, `unobench_pred.jsonl` (model-based
/// perception), `unobench_pred_model_free.jsonl`, `unobench_pred_oracle.jsonl`, `timing.csv`,
/// `executions.jsonl`, `summary.json` and `report.md` into `out`. The queries `exec` picks
/// are executed in closed loop when `lib` is given. `progress(stage, done, total)` after each
/// scene (stage `metrics`) and each execution (`execution`).
pub fn run_bench(
    scenes: &Path,
    out: &Path,
    cfg: &PlannerConfig,
    lib: Option<&GraspLibrary>,
    exec: &ExecSelect,
    progress: &(dyn Fn(&str, usize, usize) + Sync),
) -> Result<BenchSummary> {
    let dirs = scene_dirs(scenes)?;
    std::fs::create_dir_all(out).map_err(|e| Error::io(out, e))?;
    let cache = ModelCache::default();
    let done = std::sync::atomic::AtomicUsize::new(0);
    let results: Vec<SceneOut> = dirs
        .par_iter()
        .enumerate()
        .map(|(i, d)| {
            let r = run_scene(d, i, &cache, cfg).map_err(|e| Error::Scene(format!("{}: {e}", d.display())));
            let n = done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
            progress("metrics", n, dirs.len());
            r
        })
        .collect::<Result<Vec<_>>>()?;
    // the queries to execute, checked before anything is written
    let per_scene: Vec<&[GtRecord]> = results.iter().map(|r| r.gts.as_slice()).collect();
    let picked = exec.pick(&per_scene)?;
    let gts: Vec<GtRecord> = results.iter().flat_map(|r| r.gts.clone()).collect();
    let pp: Vec<PredRecord> = results.iter().flat_map(|r| r.perception.clone()).collect();
    let pf: Vec<PredRecord> = results.iter().flat_map(|r| r.model_free.clone()).collect();
    let po: Vec<PredRecord> = results.iter().flat_map(|r| r.oracle.clone()).collect();
    write_json(&out.join("unobench_gt.json"), &gts)?;
    crate::output::write_atomic(&out.join("unobench_pred.jsonl"), jsonl(&pp)?.as_bytes())?;
    crate::output::write_atomic(&out.join("unobench_pred_model_free.jsonl"), jsonl(&pf)?.as_bytes())?;
    crate::output::write_atomic(&out.join("unobench_pred_oracle.jsonl"), jsonl(&po)?.as_bytes())?;
    let mut csv = String::from("image_id,objects,graph_ms,graph_model_free_ms,plan_ms\n");
    for r in &results {
        let t = &r.timing;
        csv += &format!(
            "{},{},{:.3},{:.3},{:.3}\n",
            t.image_id, t.objects, t.graph_ms, t.graph_model_free_ms, t.plan_ms
        );
    }
    crate::output::write_atomic(&out.join("timing.csv"), csv.as_bytes())?;
    let perception = evaluate(&gts, &pp);
    let model_free = evaluate(&gts, &pf);
    let oracle = evaluate(&gts, &po);
    let mut per_level: BTreeMap<String, usize> = BTreeMap::new();
    for g in &gts {
        *per_level.entry(g.new_difficulty.clone()).or_default() += 1;
    }
    // executions
    let mut execution = BTreeMap::new();
    let mut records = Vec::new();
    if let (Some(lib), false) = (lib, picked.is_empty()) {
        let done = std::sync::atomic::AtomicUsize::new(0);
        records = picked
            .par_iter()
            .map(|&(si, g)| {
                let (scene, sdir) = Scene::read(&dirs[si])?;
                let n = scene.objects.len();
                let state = SceneState::load(scene, &sdir, &cache)?;
                let ex = execute(state, g.query_object, Mode::Perception, lib, cfg, n)?;
                let k = done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
                progress("execution", k, picked.len());
                Ok(ExecRecord {
                    image_id: g.image_id,
                    query_object: g.query_object,
                    difficulty: g.new_difficulty.clone(),
                    execution: ex,
                })
            })
            .collect::<Result<Vec<_>>>()?;
        for lvl in LEVELS {
            let v: Vec<&ExecRecord> = records.iter().filter(|r| r.difficulty == lvl).collect();
            if !v.is_empty() {
                let s = v.iter().filter(|r| r.execution.success).count() as f64 / v.len() as f64;
                execution.insert(lvl.to_string(), (s, v.len()));
            }
        }
    }
    crate::output::write_atomic(&out.join("executions.jsonl"), jsonl(&records)?.as_bytes())?;
    let large: Vec<f64> = results
        .iter()
        .filter(|r| r.timing.objects >= 18)
        .map(|r| r.timing.plan_ms)
        .collect();
    let all: Vec<f64> = results.iter().map(|r| r.timing.plan_ms).collect();
    let fit_large: Vec<f64> = results
        .iter()
        .filter(|r| r.timing.objects >= 18)
        .map(|r| r.timing.graph_ms)
        .collect();
    let summary = BenchSummary {
        scenes: dirs.len(),
        queries: gts.len(),
        queries_per_level: per_level,
        perception,
        model_free,
        oracle,
        execution,
        plan_ms_large: median_max(large),
        plan_ms_all: median_max(all),
        graph_ms_large: median_max(fit_large),
        config: cfg.clone(),
    };
    write_json(&out.join("summary.json"), &summary)?;
    crate::output::write_atomic(&out.join("report.md"), report(&summary).as_bytes())?;
    Ok(summary)
}

/// Markdown table of a summary (metrics × 100, as UNOBench reports them).
pub fn report(s: &BenchSummary) -> String {
    let mut t = format!(
        "# plan-bench: {} scenes, {} queries\n\n| mode | level | n | SR-P | SR-R | SR-F1 | OP | OR | OF1 | MP_NED |\n|---|---|---|---|---|---|---|---|---|---|\n",
        s.scenes, s.queries
    );
    for (mode, rep) in [
        (Mode::Perception, &s.perception),
        (Mode::ModelFree, &s.model_free),
        (Mode::Oracle, &s.oracle),
    ] {
        for lvl in LEVELS {
            if let Some(l) = rep.levels.get(lvl) {
                t += &format!(
                    "| {mode} | {lvl} | {} | {:.1} | {:.1} | {:.1} | {:.1} | {:.1} | {:.1} | {:.3} |\n",
                    l.samples,
                    l.sr_p * 100.0,
                    l.sr_r * 100.0,
                    l.sr_f1 * 100.0,
                    l.op * 100.0,
                    l.or * 100.0,
                    l.of1 * 100.0,
                    l.mp_ned
                );
            }
        }
        t += &format!(
            "| {mode} | **overall** | | | | **{:.1}** | | | | |\n",
            rep.overall * 100.0
        );
    }
    if !s.execution.is_empty() {
        t += "\n| execution (perception) | runs | success |\n|---|---|---|\n";
        for lvl in LEVELS {
            if let Some((r, n)) = s.execution.get(lvl) {
                t += &format!("| {lvl} | {n} | {:.1} % |\n", r * 100.0);
            }
        }
    }
    t += &format!(
        "\nPlanning (model-free graph from images + paths + order, grasp checks excluded): median {:.2} ms, max {:.2} ms over scenes with ≥ 18 objects; median {:.2} ms over all. Model-based perception (pose fitting + render): median {:.1} ms, max {:.1} ms over scenes with ≥ 18 objects.\n",
        s.plan_ms_large.0, s.plan_ms_large.1, s.plan_ms_all.0, s.graph_ms_large.0, s.graph_ms_large.1
    );
    t
}

#[cfg(test)]
mod tests {
    use super::*;

    fn gt(image_id: u64, query_object: u16, lvl: &str) -> GtRecord {
        GtRecord {
            image_id,
            query_object,
            occlusion_paths: vec![vec![query_object]],
            top_objects: vec![query_object],
            new_difficulty: lvl.into(),
        }
    }

    #[test]
    fn executions_are_picked_per_level_or_from_a_list() {
        let a = [gt(1, 3, "Easy"), gt(1, 4, "Hard"), gt(1, 5, "Easy")];
        let b = [gt(2, 1, "Easy"), gt(2, 2, "No-Occ")];
        let scenes: Vec<&[GtRecord]> = vec![&a, &b];
        let ids = |p: Vec<(usize, &GtRecord)>| {
            p.iter()
                .map(|(s, g)| (*s, g.image_id, g.query_object))
                .collect::<Vec<_>>()
        };
        // the first two of each level, levels in report order
        let p = ExecSelect::PerLevel(2).pick(&scenes).unwrap();
        assert_eq!(ids(p), vec![(1, 2, 2), (0, 1, 3), (0, 1, 5), (0, 1, 4)]);
        assert!(ExecSelect::PerLevel(0).pick(&scenes).unwrap().is_empty());
        // a list, in scene order; a listed query the scenes lack is an error
        let dir = std::env::temp_dir().join(format!("dexgrasp-exec-list-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let f = dir.join("q.jsonl");
        let write = |t: &str| std::fs::write(&f, t).unwrap();
        write(
            "{\"image_id\":2,\"query_object\":1,\"difficulty\":\"Easy\",\"execution\":{\"success\":false}}\n\n{\"query_object\":4,\"image_id\":1}\n",
        );
        let l = ExecSelect::read_list(&f).unwrap();
        assert_eq!(l, ExecSelect::Listed(BTreeSet::from([(1, 4), (2, 1)]), f.clone()));
        assert_eq!(ids(l.pick(&scenes).unwrap()), vec![(0, 1, 4), (1, 2, 1)]);
        write("{\"image_id\":2,\"query_object\":9}\n");
        let e = ExecSelect::read_list(&f)
            .unwrap()
            .pick(&scenes)
            .unwrap_err()
            .to_string();
        assert!(e.contains("image 2, object 9") && e.contains("q.jsonl"), "{e}");
        // malformed lists name the file and the line
        for (text, why) in [
            (
                "{\"image_id\":2,\"query_object\":1,\"scene\":3}\n",
                "unknown key 'scene'",
            ),
            ("\n{\"image_id\":2}\n", "line 2: 'query_object'"),
            ("{\"image_id\":-1,\"query_object\":1}\n", "'image_id' must be"),
            ("{\"image_id\":1,\"query_object\":70000}\n", "too large"),
            ("[1, 2]\n", "line 1"),
        ] {
            write(text);
            let e = ExecSelect::read_list(&f).unwrap_err().to_string();
            assert!(e.contains(why) && e.contains("q.jsonl"), "{text}: {e}");
        }
        let _ = std::fs::remove_dir_all(&dir);
    }
}
