//! The obstruction graph from what a robot sees: a depth image, instance masks and the
//! camera intrinsics — no object poses, no hidden geometry.
//!
//! For two instances whose masks touch (4-neighbour pixels), the depth step across the
//! shared boundary says which is in front: a boundary pixel pair votes "a over b" when b's
//! depth exceeds a's by more than `step_mm`. Where a is in front, b may continue under a;
//! how much of b it hides is estimated two ways and the larger is kept:
//! - **convex completion**: pixels of a inside the convex hull of b's visible mask;
//! - **area deficit**: b's expected silhouette area, `area_scale · A · fx fy / z²` (A from
//!   the caller; the planner uses Cauchy's mean projected area of a convex body, a quarter
//!   of the surface area S of the convex hull of b's model; z is b's median depth), minus
//!   its visible area, shared among b's front neighbours in proportion to their boundary
//!   votes.
//!
//! The estimated ratio is the hidden estimate over the estimated amodal area (the larger of
//! expected area and visible + hull-hidden area). An edge a → b needs `min_votes` boundary
//! votes, a majority of front votes over the reverse direction, and a ratio ≥ `min_ratio`.
//! Cycles are broken as in [`crate::plan::graph`]. The instance → object model map (ids
//! listed in the scene) is the only prior knowledge used.
use crate::error::{Error, Result};
use crate::plan::graph::{Edge, Graph};
use crate::plan::scene::Camera;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// Perception thresholds, tuned on development scenes only (a grid search with
/// `examples/perceive_tune.rs` on 48 development scenes, see `experiments/scenes/README.md`).
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(default, deny_unknown_fields)]
pub struct PerceiveParams {
    /// Depth step (mm) for a boundary pair to vote "in front".
    pub step_mm: f64,
    /// Smallest number of front votes for an edge.
    pub min_votes: usize,
    /// Front votes must exceed `dominance` × reverse votes.
    pub dominance: f64,
    /// Smallest estimated occlusion ratio for an edge.
    pub min_ratio: f64,
    /// Multiplier on the Cauchy mean projected area (objects at rest lie flatter than average).
    pub area_scale: f64,
    /// Smallest visible pixels for an instance to count (smaller specks are ignored).
    pub min_pixels: usize,
}

impl Default for PerceiveParams {
    fn default() -> Self {
        PerceiveParams {
            step_mm: 4.0,
            min_votes: 6,
            dominance: 4.0,
            min_ratio: 0.08,
            area_scale: 1.0,
            min_pixels: 10,
        }
    }
}

/// What the camera gives: depth (mm, 0 = missing) and instance ids (0 = background),
/// row-major `width × height`.
pub struct Observation<'a> {
    pub camera: &'a Camera,
    pub depth_mm: &'a [u16],
    pub instances: &'a [u16],
}

/// Per-instance evidence, kept for reports and tuning.
#[derive(Debug, Clone, Default, Serialize, Deserialize, PartialEq)]
pub struct InstanceInfo {
    pub id: u16,
    pub visible_px: usize,
    /// Median depth (m).
    pub depth_m: f64,
    /// Expected silhouette area (px).
    pub expected_px: f64,
}

/// Pair evidence: boundary votes with `front` nearer than `back`.
#[derive(Debug, Clone, Default, Serialize, Deserialize, PartialEq)]
pub struct PairEvidence {
    pub front: u16,
    pub back: u16,
    pub votes: usize,
    /// Median depth step across the boundary (mm).
    pub step_mm: f64,
    pub hull_hidden_px: usize,
    pub ratio: f64,
    pub contact_px: [u32; 2],
}

/// Result of perception.
#[derive(Debug, Clone, Default, Serialize, Deserialize, PartialEq)]
pub struct Perception {
    pub graph: Graph,
    pub instances: Vec<InstanceInfo>,
    pub pairs: Vec<PairEvidence>,
}

/// Convex hull (Andrew's monotone chain) of integer points, counter-clockwise.
fn hull(mut pts: Vec<(i64, i64)>) -> Vec<(i64, i64)> {
    pts.sort_unstable();
    pts.dedup();
    if pts.len() < 3 {
        return pts;
    }
    let cross = |o: (i64, i64), a: (i64, i64), b: (i64, i64)| (a.0 - o.0) * (b.1 - o.1) - (a.1 - o.1) * (b.0 - o.0);
    let mut lower: Vec<(i64, i64)> = Vec::new();
    for &p in &pts {
        while lower.len() >= 2 && cross(lower[lower.len() - 2], lower[lower.len() - 1], p) <= 0 {
            lower.pop();
        }
        lower.push(p);
    }
    let mut upper: Vec<(i64, i64)> = Vec::new();
    for &p in pts.iter().rev() {
        while upper.len() >= 2 && cross(upper[upper.len() - 2], upper[upper.len() - 1], p) <= 0 {
            upper.pop();
        }
        upper.push(p);
    }
    lower.pop();
    upper.pop();
    lower.extend(upper);
    lower
}

fn inside(h: &[(i64, i64)], p: (i64, i64)) -> bool {
    if h.len() < 3 {
        return false;
    }
    (0..h.len()).all(|i| {
        let (a, b) = (h[i], h[(i + 1) % h.len()]);
        (b.0 - a.0) * (p.1 - a.1) - (b.1 - a.1) * (p.0 - a.0) >= 0
    })
}

/// The depth and instance images have the camera's `width × height` pixels (else an error
/// naming both sizes).
pub fn check_images(camera: &Camera, depth_mm: &[u16], instances: &[u16]) -> Result<()> {
    let (w, h) = (camera.width as usize, camera.height as usize);
    if depth_mm.len() != w * h || instances.len() != w * h {
        return Err(Error::Scene(format!(
            "images are {} and {} pixels, the camera says {w} × {h}",
            depth_mm.len(),
            instances.len()
        )));
    }
    Ok(())
}

/// Infer the obstruction graph. `prior_area(id)` gives the expected silhouette area (m²,
/// before `area_scale`) of the object model behind an instance id; ids it does not know are
/// an error.
pub fn perceive(obs: &Observation, prior_area: &dyn Fn(u16) -> Option<f64>, p: &PerceiveParams) -> Result<Perception> {
    let (w, h) = (obs.camera.width as usize, obs.camera.height as usize);
    check_images(obs.camera, obs.depth_mm, obs.instances)?;
    // instances: pixels, depths, boundary points
    let mut px: BTreeMap<u16, Vec<usize>> = BTreeMap::new();
    for (i, &id) in obs.instances.iter().enumerate() {
        if id != 0 {
            px.entry(id).or_default().push(i);
        }
    }
    let mut unknown: Vec<u16> = px.keys().copied().filter(|&id| prior_area(id).is_none()).collect();
    unknown.dedup();
    if !unknown.is_empty() {
        return Err(Error::Scene(format!(
            "instance ids {unknown:?} appear in the mask but the scene does not list them"
        )));
    }
    let valid_depth = obs
        .instances
        .iter()
        .zip(obs.depth_mm)
        .filter(|(i, d)| **i != 0 && **d > 0)
        .count();
    if !px.is_empty() && valid_depth == 0 {
        return Err(Error::Scene(
            "the depth image has no valid value on any instance".into(),
        ));
    }
    px.retain(|_, v| v.len() >= p.min_pixels);
    let mut infos = Vec::new();
    let mut hulls: BTreeMap<u16, Vec<(i64, i64)>> = BTreeMap::new();
    for (&id, v) in &px {
        let mut ds: Vec<u16> = v.iter().map(|&i| obs.depth_mm[i]).filter(|&d| d > 0).collect();
        ds.sort_unstable();
        let z = ds.get(ds.len() / 2).map_or(0.0, |&d| d as f64 / 1000.0);
        let s = prior_area(id).unwrap_or(0.0);
        let expected = if z > 0.0 {
            p.area_scale * s * obs.camera.fx * obs.camera.fy / (z * z)
        } else {
            0.0
        };
        infos.push(InstanceInfo {
            id,
            visible_px: v.len(),
            depth_m: z,
            expected_px: expected,
        });
        // hull of the mask (pixel corners so a one-pixel-wide mask has area)
        let pts: Vec<(i64, i64)> = v
            .iter()
            .flat_map(|&i| {
                let (u, vv) = ((i % w) as i64, (i / w) as i64);
                [(u, vv), (u + 1, vv), (u, vv + 1), (u + 1, vv + 1)]
            })
            .collect();
        hulls.insert(id, hull(pts));
    }
    let known = |id: u16| px.contains_key(&id);
    // boundary votes
    let mut votes: BTreeMap<(u16, u16), (usize, u64, u64)> = BTreeMap::new();
    let mut steps: BTreeMap<(u16, u16), Vec<f64>> = BTreeMap::new();
    let tally = |a: usize, b: usize| {
        let (ia, ib) = (obs.instances[a], obs.instances[b]);
        if ia == ib || ia == 0 || ib == 0 || !known(ia) || !known(ib) {
            return;
        }
        let (da, db) = (obs.depth_mm[a], obs.depth_mm[b]);
        if da == 0 || db == 0 {
            return;
        }
        let step = db as f64 - da as f64;
        let (front, back, at) = if step > p.step_mm {
            (ia, ib, a)
        } else if step < -p.step_mm {
            (ib, ia, b)
        } else {
            return;
        };
        let e = votes.entry((front, back)).or_default();
        steps.entry((front, back)).or_default().push(step.abs());
        e.0 += 1;
        e.1 += (at % w) as u64;
        e.2 += (at / w) as u64;
    };
    crate::plan::render::for_each_neighbour_pair(w, h, tally);
    // convex completion: pixels of each front object inside the back object's hull
    let mut hull_hidden: BTreeMap<(u16, u16), usize> = BTreeMap::new();
    for &(front, back) in votes.keys() {
        let hb = &hulls[&back];
        // bounding box of the hull first: most pixels of the front object are far from it
        let (lo, hi) = hb
            .iter()
            .fold(((i64::MAX, i64::MAX), (i64::MIN, i64::MIN)), |(l, h), p| {
                ((l.0.min(p.0), l.1.min(p.1)), (h.0.max(p.0), h.1.max(p.1)))
            });
        let n = px[&front]
            .iter()
            .filter(|&&i| {
                let (u, v) = ((i % w) as i64, (i / w) as i64);
                u >= lo.0 && v >= lo.1 && u < hi.0 && v < hi.1 && inside(hb, (u, v)) && inside(hb, (u + 1, v + 1))
            })
            .count();
        hull_hidden.insert((front, back), n);
    }
    let info = |id: u16| infos.iter().find(|x| x.id == id);
    let mut pairs = Vec::new();
    let mut edges = Vec::new();
    for (&(front, back), &(n, su, sv)) in &votes {
        let reverse = votes.get(&(back, front)).map_or(0, |r| r.0);
        let Some(ib) = info(back) else { continue };
        let front_votes_on_b: usize = votes.iter().filter(|((_, b), _)| *b == back).map(|(_, x)| x.0).sum();
        let hull_total: usize = hull_hidden
            .iter()
            .filter(|((_, b), _)| *b == back)
            .map(|(_, x)| *x)
            .sum();
        let hh = hull_hidden[&(front, back)] as f64;
        let deficit = (ib.expected_px - ib.visible_px as f64).max(0.0) * n as f64 / front_votes_on_b.max(1) as f64;
        let amodal = ib.expected_px.max(ib.visible_px as f64 + hull_total as f64);
        let ratio = (hh.max(deficit) / amodal.max(1.0)).min(1.0);
        let contact = [(su / n as u64) as u32, (sv / n as u64) as u32];
        let mut st = steps.remove(&(front, back)).unwrap_or_default();
        st.sort_by(f64::total_cmp);
        pairs.push(PairEvidence {
            front,
            back,
            votes: n,
            step_mm: st.get(st.len() / 2).copied().unwrap_or(0.0),
            hull_hidden_px: hh as usize,
            ratio,
            contact_px: contact,
        });
        if n >= p.min_votes && n as f64 > p.dominance * reverse as f64 && ratio >= p.min_ratio {
            edges.push(Edge::new(front, back, ratio, Some(contact)));
        }
    }
    let mut graph = Graph {
        nodes: px.keys().copied().collect(),
        edges,
    };
    graph.break_cycles();
    Ok(Perception {
        graph,
        instances: infos,
        pairs,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 40 × 30 image: object 1 (a flat box at 700 mm) with object 2 (at 650 mm) lying
    /// across its right part; object 3 beside object 1 at the same depth.
    fn synthetic() -> (Camera, Vec<u16>, Vec<u16>) {
        let cam = Camera {
            width: 40,
            height: 30,
            fx: 600.0,
            fy: 600.0,
            cx: 20.0,
            cy: 15.0,
            ..Camera::default()
        };
        let mut depth = vec![800u16; 1200];
        let mut inst = vec![0u16; 1200];
        for v in 5..25 {
            for u in 2..30 {
                inst[v * 40 + u] = 1;
                depth[v * 40 + u] = 700;
            }
            for u in 30..38 {
                inst[v * 40 + u] = 3;
                depth[v * 40 + u] = 701;
            }
        }
        for v in 0..30 {
            for u in 18..24 {
                inst[v * 40 + u] = 2;
                depth[v * 40 + u] = 650;
            }
        }
        (cam, depth, inst)
    }

    #[test]
    fn front_object_across_another_is_an_edge_and_a_neighbour_is_not() {
        let (cam, depth, inst) = synthetic();
        let obs = Observation {
            camera: &cam,
            depth_mm: &depth,
            instances: &inst,
        };
        // tiny models: no area deficit, only the convex completion counts
        let per = perceive(&obs, &|_| Some(1e-7), &PerceiveParams::default()).unwrap();
        assert!(per.graph.edge(2, 1).is_some(), "{:?}", per.pairs);
        assert!(per.graph.edge(1, 3).is_none() && per.graph.edge(3, 1).is_none());
        let e = per.graph.edge(2, 1).unwrap();
        // hidden 6 × 20 px of a 28 × 20 px box
        assert!((e.ratio - 120.0 / 560.0).abs() < 0.03, "{}", e.ratio);
        let c = e.contact_px.unwrap();
        assert!((17..=24).contains(&c[0]) && (5..25).contains(&c[1]), "{c:?}");
    }

    #[test]
    fn unknown_ids_and_size_mismatch_are_errors() {
        let (cam, depth, inst) = synthetic();
        let obs = Observation {
            camera: &cam,
            depth_mm: &depth,
            instances: &inst,
        };
        let e = perceive(&obs, &|id| (id != 3).then_some(0.01), &PerceiveParams::default()).unwrap_err();
        assert!(e.to_string().contains("[3]"), "{e}");
        let short = Observation {
            camera: &cam,
            depth_mm: &depth[..10],
            instances: &inst,
        };
        assert!(perceive(&short, &|_| Some(0.01), &PerceiveParams::default()).is_err());
    }
}
