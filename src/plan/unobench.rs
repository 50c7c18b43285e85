//! UNOBench metrics and file formats, as its evaluator defines them.
//!
//! Per query (sample), then averaged over the samples of each difficulty level:
//! - **SR-P / SR-R / SR-F1**: precision, recall, F1 of the predicted top-level set (the
//!   `<answer>` list) against the true one: `P = tp / (tp + fp + ε)`, `R = tp / (tp + fn + ε)`,
//!   `F1 = 2PR / (P + R + ε)`, ε = 1e-8 (an empty prediction scores 0).
//! - **OP / OR / OF1**: the same on edges, the union over paths of consecutive pairs
//!   (occluder, occluded). (An unobstructed target has no edges, so these are 0 there and
//!   UNOBench does not print them for No-Occ.)
//! - **MP_NED**: `NED(a, b) = Levenshtein(a, b) / max(|a|, |b|)` on id sequences; a square
//!   cost matrix of size `max(m, n)` holds NED between predicted and true paths, 1 for the
//!   padding rows/columns; Hungarian matching; the matched sum divided by `max(m, n)`;
//!   0 when both sides are empty.
//! - **Overall** = mean of SR-F1 over the four levels (a level without samples counts 0).
//!
//! Files: `unobench_gt.json` (array of records `image_id`, `query_object`,
//! `occlusion_paths`, `top_objects`, `new_difficulty`) and `unobench_pred.jsonl` (one record
//! per query: `image_id`, `query_object`, `model_output` =
//! `<think>Path1: Object 1 is occluded by object 4. Object 4 is occluded by object 2.</think><answer>[2]</answer>`).
//! [`parse_model_output`] reads that text back the way UNOBench's evaluator does, and the
//! bench scores what it parsed, so both evaluators see the same predictions.
use crate::plan::graph::LEVELS;
use serde::{Deserialize, Serialize};
use std::collections::{BTreeMap, BTreeSet};

const EPS: f64 = 1e-8;

/// Precision, recall, F1 with UNOBench's ε.
pub fn prf<T: Ord>(pred: &BTreeSet<T>, gt: &BTreeSet<T>) -> (f64, f64, f64) {
    let tp = pred.intersection(gt).count() as f64;
    let fp = pred.difference(gt).count() as f64;
    let fne = gt.difference(pred).count() as f64;
    let p = tp / (tp + fp + EPS);
    let r = tp / (tp + fne + EPS);
    let f1 = 2.0 * p * r / (p + r + EPS);
    (p, r, f1)
}

/// Levenshtein distance between id sequences (unit insert, delete, substitute).
pub fn levenshtein(a: &[u16], b: &[u16]) -> usize {
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    for (i, x) in a.iter().enumerate() {
        let mut cur = vec![i + 1; b.len() + 1];
        for (j, y) in b.iter().enumerate() {
            cur[j + 1] = (prev[j] + usize::from(x != y)).min(prev[j + 1] + 1).min(cur[j] + 1);
        }
        prev = cur;
    }
    prev[b.len()]
}

/// Normalized edit distance; 0 for two empty sequences.
pub fn ned(a: &[u16], b: &[u16]) -> f64 {
    let m = a.len().max(b.len());
    if m == 0 {
        0.0
    } else {
        levenshtein(a, b) as f64 / m as f64
    }
}

/// Minimum-cost perfect matching on a square cost matrix (Hungarian algorithm with
/// potentials, O(n³)). Returns `col[i]`, the column matched to row i.
pub fn hungarian(cost: &[Vec<f64>]) -> Vec<usize> {
    let n = cost.len();
    if n == 0 {
        return Vec::new();
    }
    let inf = f64::INFINITY;
    // 1-based arrays; p[j] = row matched to column j
    let (mut u, mut v) = (vec![0.0; n + 1], vec![0.0; n + 1]);
    let (mut p, mut way) = (vec![0usize; n + 1], vec![0usize; n + 1]);
    for i in 1..=n {
        p[0] = i;
        let mut j0 = 0;
        let mut minv = vec![inf; n + 1];
        let mut used = vec![false; n + 1];
        loop {
            used[j0] = true;
            let i0 = p[j0];
            let mut delta = inf;
            let mut j1 = 0;
            for j in 1..=n {
                if !used[j] {
                    let cur = cost[i0 - 1][j - 1] - u[i0] - v[j];
                    if cur < minv[j] {
                        minv[j] = cur;
                        way[j] = j0;
                    }
                    if minv[j] < delta {
                        delta = minv[j];
                        j1 = j;
                    }
                }
            }
            for j in 0..=n {
                if used[j] {
                    u[p[j]] += delta;
                    v[j] -= delta;
                } else {
                    minv[j] -= delta;
                }
            }
            // j1 == 0: no unused column improved (only with non-finite costs); stop rather
            // than revisit column 0 forever. Otherwise each pass marks one more column used,
            // so this loop runs at most n + 1 times per row.
            if j1 == 0 {
                break;
            }
            j0 = j1;
            if p[j0] == 0 {
                break;
            }
        }
        loop {
            let j1 = way[j0];
            p[j0] = p[j1];
            j0 = j1;
            if j0 == 0 {
                break;
            }
        }
    }
    let mut col = vec![0; n];
    for j in 1..=n {
        if p[j] > 0 {
            col[p[j] - 1] = j - 1;
        }
    }
    col
}

/// Multi-path NED (see the module docs).
pub fn mp_ned(pred: &[Vec<u16>], gt: &[Vec<u16>]) -> f64 {
    let (m, n) = (pred.len(), gt.len());
    let size = m.max(n);
    if size == 0 {
        return 0.0;
    }
    let mut c = vec![vec![0.0; size]; size];
    for (i, row) in c.iter_mut().enumerate() {
        for (j, x) in row.iter_mut().enumerate() {
            *x = if i < m && j < n {
                ned(&pred[i], &gt[j])
            } else if i >= m && j >= n {
                0.0
            } else {
                1.0
            };
        }
    }
    let col = hungarian(&c);
    col.iter().enumerate().map(|(i, &j)| c[i][j]).sum::<f64>() / size as f64
}

/// Edges (occluder, occluded) of a set of paths.
pub fn path_edges(paths: &[Vec<u16>]) -> BTreeSet<(u16, u16)> {
    paths.iter().flat_map(|p| p.windows(2).map(|w| (w[0], w[1]))).collect()
}

/// The prediction text: each path written target-first as "Object b is occluded by object
/// a." chains, an unobstructed path as "Object t is not occluded."; the answer lists the
/// top-level set.
pub fn model_output(paths: &[Vec<u16>], tops: &[u16]) -> String {
    let mut think = Vec::new();
    for (k, p) in paths.iter().enumerate() {
        let mut s = format!("Path{}:", k + 1);
        if p.len() < 2 {
            s += &format!(" Object {} is not occluded.", p.first().copied().unwrap_or(0));
        } else {
            for w in p.windows(2).rev() {
                s += &format!(" Object {} is occluded by object {}.", w[1], w[0]);
            }
        }
        think.push(s);
    }
    let ans = tops.iter().map(|t| t.to_string()).collect::<Vec<_>>().join(", ");
    format!("<think>{}</think><answer>[{ans}]</answer>", think.join(" "))
}

fn between<'a>(s: &'a str, open: &str, close: &str) -> Option<&'a str> {
    let lo = s.to_ascii_lowercase();
    let a = lo.find(&open.to_ascii_lowercase())? + open.len();
    let b = a + lo[a..].find(&close.to_ascii_lowercase())?;
    Some(&s[a..b])
}

/// Integers in order of appearance after each occurrence of `word` (e.g. "Object").
fn numbers_after(s: &str, word: &str) -> Vec<(usize, u16)> {
    let mut out = Vec::new();
    let mut i = 0;
    while let Some(k) = s[i..].find(word) {
        let start = i + k + word.len();
        let rest = &s[start..];
        let trimmed = rest.trim_start();
        let digits: String = trimmed.chars().take_while(|c| c.is_ascii_digit()).collect();
        if !digits.is_empty()
            && trimmed.len() < rest.len()
            && let Ok(n) = digits.parse()
        {
            out.push((i + k, n));
        }
        i = start;
    }
    out
}

/// Read a model output the way UNOBench's evaluator does: the `<answer>[...]</answer>` list
/// (empty when missing or unreadable); paths from `<think>` split at `Path<k>:`, each the
/// reversed chain of "Object X is occluded by object Y" relations (first X, then every Y),
/// or the first "Object X" of a path without relations; duplicates dropped in order; no
/// `<think>` at all gives `[[target]]`.
pub fn parse_model_output(text: &str, target: u16) -> (Vec<u16>, Vec<Vec<u16>>) {
    let answer: Vec<u16> = between(text, "<answer>", "</answer>")
        .and_then(|a| {
            let a = a.trim();
            let inner = a.strip_prefix('[')?.strip_suffix(']')?;
            inner
                .split(',')
                .map(str::trim)
                .filter(|s| !s.is_empty())
                .map(|s| s.parse::<u16>().ok())
                .collect::<Option<Vec<u16>>>()
        })
        .unwrap_or_default();
    let Some(think) = between(text, "<think>", "</think>") else {
        return (answer, vec![vec![target]]);
    };
    let mut paths = Vec::new();
    for part in split_paths(think.trim()) {
        let part = part.trim();
        if part.is_empty() {
            continue;
        }
        let rels = relations(part);
        let mut p: Vec<u16> = if let Some(&(x, y)) = rels.first() {
            let mut v = vec![x, y];
            v.extend(rels[1..].iter().map(|r| r.1));
            v.reverse();
            v
        } else if let Some(&(_, o)) = numbers_after(part, "Object").first() {
            vec![o]
        } else {
            continue;
        };
        let mut seen = BTreeSet::new();
        p.retain(|x| seen.insert(*x));
        paths.push(p);
    }
    (answer, paths)
}

/// Split at "Path" followed by optional digits and ':'.
fn split_paths(s: &str) -> Vec<&str> {
    let mut out = Vec::new();
    let mut last = 0;
    let b = s.as_bytes();
    let mut i = 0;
    while i + 4 <= b.len() {
        if &b[i..i + 4] == b"Path" {
            let mut j = i + 4;
            while j < b.len() && b[j].is_ascii_digit() {
                j += 1;
            }
            if j < b.len() && b[j] == b':' {
                out.push(&s[last..i]);
                last = j + 1;
                i = j + 1;
                continue;
            }
        }
        i += 1;
    }
    out.push(&s[last..]);
    out
}

/// "Object X is occluded by object Y" relations in order (whitespace required between
/// the words and the numbers, as in UNOBench's pattern).
fn relations(s: &str) -> Vec<(u16, u16)> {
    let mut out = Vec::new();
    for (pos, x) in numbers_after(s, "Object") {
        let after_num = s[pos + "Object".len()..]
            .trim_start()
            .trim_start_matches(|c: char| c.is_ascii_digit());
        let r = after_num.trim_start();
        if r.len() == after_num.len() {
            continue;
        }
        let Some(r) = r.strip_prefix("is occluded by object") else {
            continue;
        };
        let r2 = r.trim_start();
        if r2.len() == r.len() {
            continue;
        }
        let digits: String = r2.chars().take_while(|c| c.is_ascii_digit()).collect();
        if let Ok(y) = digits.parse() {
            out.push((x, y));
        }
    }
    out
}

/// Ground-truth record of `unobench_gt.json`.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct GtRecord {
    pub image_id: u64,
    pub query_object: u16,
    pub occlusion_paths: Vec<Vec<u16>>,
    pub top_objects: Vec<u16>,
    pub new_difficulty: String,
}

/// Prediction record of `unobench_pred.jsonl`.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct PredRecord {
    pub image_id: u64,
    pub query_object: u16,
    pub model_output: String,
}

/// Scores of one sample.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq)]
pub struct SampleScore {
    pub sr: (f64, f64, f64),
    pub op: (f64, f64, f64),
    pub mp_ned: f64,
}

/// Score one prediction against its ground truth.
pub fn score(gt: &GtRecord, pred: &PredRecord) -> SampleScore {
    let (ans, paths) = parse_model_output(&pred.model_output, pred.query_object);
    let gt_paths = if gt.occlusion_paths.is_empty() {
        vec![vec![gt.query_object]]
    } else {
        gt.occlusion_paths.clone()
    };
    let sr = prf(&ans.into_iter().collect(), &gt.top_objects.iter().copied().collect());
    let op = prf(&path_edges(&paths), &path_edges(&gt_paths));
    SampleScore {
        sr,
        op,
        mp_ned: mp_ned(&paths, &gt_paths),
    }
}

/// Means of one level.
#[derive(Debug, Clone, Default, Serialize, Deserialize, PartialEq)]
pub struct LevelScores {
    pub samples: usize,
    pub sr_p: f64,
    pub sr_r: f64,
    pub sr_f1: f64,
    pub op: f64,
    pub or: f64,
    pub of1: f64,
    pub mp_ned: f64,
}

/// Per-level means and the overall score (all in [0, 1]; reports multiply by 100).
#[derive(Debug, Clone, Default, Serialize, Deserialize, PartialEq)]
pub struct Report {
    pub levels: BTreeMap<String, LevelScores>,
    pub overall: f64,
}

/// Score every ground-truth record that has a prediction (keyed by image and query).
pub fn evaluate(gts: &[GtRecord], preds: &[PredRecord]) -> Report {
    let by_key: BTreeMap<(u64, u16), &PredRecord> = preds.iter().map(|p| ((p.image_id, p.query_object), p)).collect();
    let mut acc: BTreeMap<String, Vec<SampleScore>> = BTreeMap::new();
    for g in gts {
        if let Some(p) = by_key.get(&(g.image_id, g.query_object)) {
            acc.entry(g.new_difficulty.clone()).or_default().push(score(g, p));
        }
    }
    let mut rep = Report::default();
    for (lvl, v) in &acc {
        let n = v.len() as f64;
        let m = |f: &dyn Fn(&SampleScore) -> f64| v.iter().map(f).sum::<f64>() / n;
        rep.levels.insert(
            lvl.clone(),
            LevelScores {
                samples: v.len(),
                sr_p: m(&|s| s.sr.0),
                sr_r: m(&|s| s.sr.1),
                sr_f1: m(&|s| s.sr.2),
                op: m(&|s| s.op.0),
                or: m(&|s| s.op.1),
                of1: m(&|s| s.op.2),
                mp_ned: m(&|s| s.mp_ned),
            },
        );
    }
    rep.overall = LEVELS
        .iter()
        .map(|l| rep.levels.get(*l).map_or(0.0, |s| s.sr_f1))
        .sum::<f64>()
        / 4.0;
    rep
}

#[cfg(test)]
mod tests {
    use super::*;

    fn set(v: &[u16]) -> BTreeSet<u16> {
        v.iter().copied().collect()
    }

    #[test]
    fn prf_uses_unobench_epsilon_and_scores_empty_as_zero() {
        let (p, r, f) = prf(&set(&[2, 5]), &set(&[2, 3]));
        assert!((p - 0.5).abs() < 1e-7 && (r - 0.5).abs() < 1e-7 && (f - 0.5).abs() < 1e-7);
        assert_eq!(prf(&set(&[]), &set(&[1])).2, 0.0);
        let (_, _, f) = prf(&set(&[1]), &set(&[1]));
        assert!(f > 0.9999999 && f < 1.0);
    }

    #[test]
    fn levenshtein_and_ned_on_hand_cases() {
        assert_eq!(levenshtein(&[3, 2, 4, 1], &[3, 4, 1]), 1);
        assert_eq!(levenshtein(&[1, 2, 3], &[3, 2, 1]), 2);
        assert_eq!(levenshtein(&[], &[1, 2]), 2);
        assert!((ned(&[3, 2, 4, 1], &[3, 4, 1]) - 0.25).abs() < 1e-12);
        assert_eq!(ned(&[], &[]), 0.0);
    }

    #[test]
    fn hungarian_finds_the_optimum_against_brute_force() {
        let c = vec![
            vec![4.0, 1.0, 3.0, 2.0],
            vec![2.0, 0.0, 5.0, 3.0],
            vec![3.0, 2.0, 2.0, 4.0],
            vec![1.0, 3.0, 4.0, 0.5],
        ];
        let col = hungarian(&c);
        let cost: f64 = col.iter().enumerate().map(|(i, &j)| c[i][j]).sum();
        // brute force over all 24 permutations
        let mut best = f64::INFINITY;
        let idx = [0usize, 1, 2, 3];
        for a in idx {
            for b in idx {
                for d in idx {
                    for e in idx {
                        let p = [a, b, d, e];
                        if (0..4).all(|i| (0..4).filter(|&j| p[j] == p[i]).count() == 1) {
                            best = best.min((0..4).map(|i| c[i][p[i]]).sum());
                        }
                    }
                }
            }
        }
        assert!((cost - best).abs() < 1e-12, "{cost} vs {best}");
        let mut seen = col.clone();
        seen.sort_unstable();
        assert_eq!(seen, vec![0, 1, 2, 3]);
    }

    #[test]
    fn mp_ned_matches_paths_with_unequal_counts() {
        // true: two paths; predicted: three (one spurious)
        let gt = vec![vec![3, 2, 1], vec![5, 1]];
        let pred = vec![vec![5, 1], vec![9, 1], vec![3, 2, 1]];
        // best matching: [5,1]↔[5,1] 0, [3,2,1]↔[3,2,1] 0, [9,1] unmatched 1 → 1/3
        assert!((mp_ned(&pred, &gt) - 1.0 / 3.0).abs() < 1e-12);
        // fewer predicted paths than true: [3,1] vs best [3,2,1] = 1/3, one true unmatched
        let pred = vec![vec![3, 1]];
        assert!((mp_ned(&pred, &gt) - (1.0 / 3.0 + 1.0) / 2.0).abs() < 1e-12);
        assert_eq!(mp_ned(&[], &[]), 0.0);
        assert_eq!(mp_ned(&[], &gt), 1.0);
    }

    #[test]
    fn model_output_round_trips_through_the_unobench_reading() {
        let paths = vec![vec![2, 4, 1], vec![7, 1]];
        let text = model_output(&paths, &[2, 7]);
        assert_eq!(
            text,
            "<think>Path1: Object 1 is occluded by object 4. Object 4 is occluded by object 2. \
             Path2: Object 1 is occluded by object 7.</think><answer>[2, 7]</answer>"
        );
        assert_eq!(parse_model_output(&text, 1), (vec![2, 7], paths));
        let free = model_output(&[vec![3]], &[3]);
        assert_eq!(parse_model_output(&free, 3), (vec![3], vec![vec![3]]));
        // no think block: the target alone; unreadable answer: empty
        assert_eq!(parse_model_output("<answer>[x]</answer>", 5), (vec![], vec![vec![5]]));
    }

    #[test]
    fn evaluate_averages_per_level_and_overall_over_four_levels() {
        let g = |id, paths: Vec<Vec<u16>>, tops: Vec<u16>, d: &str| GtRecord {
            image_id: id,
            query_object: 1,
            occlusion_paths: paths,
            top_objects: tops,
            new_difficulty: d.into(),
        };
        let gts = vec![
            g(0, vec![vec![1]], vec![1], "No-Occ"),
            g(1, vec![vec![2, 1]], vec![2], "Easy"),
            g(2, vec![vec![2, 1]], vec![2], "Easy"),
        ];
        let preds = vec![
            PredRecord {
                image_id: 0,
                query_object: 1,
                model_output: model_output(&[vec![1]], &[1]),
            },
            PredRecord {
                image_id: 1,
                query_object: 1,
                model_output: model_output(&[vec![2, 1]], &[2]),
            },
            PredRecord {
                image_id: 2,
                query_object: 1,
                model_output: model_output(&[vec![3, 1]], &[3]),
            },
        ];
        let r = evaluate(&gts, &preds);
        let easy = &r.levels["Easy"];
        assert_eq!(easy.samples, 2);
        assert!((easy.sr_f1 - 0.5).abs() < 1e-6);
        assert!((easy.mp_ned - 0.25).abs() < 1e-12); // 0 and NED([3,1],[2,1]) = 1/2
        // (1 + 0.5 + 0 + 0) / 4
        assert!((r.overall - 0.375).abs() < 1e-6);
    }
}
