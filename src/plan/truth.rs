//! Ground truth of a rendered scene (`gt.json`), from one ray-cast render with every
//! object's hits.
//!
//! - `occlusion`: for every ordered pair with any overlap, the share of the occluded
//!   object's amodal mask that the other covers (both hit, the other nearer the camera);
//! - `supports`: pairs whose convex pieces touch (gap ≤ 2 mm) with a contact normal within
//!   60° of vertical, upper object first;
//! - `edges`: a → b when a lies *directly* over b — a is the next object in front of b on
//!   the ray, nothing between — over at least `min_ratio` (5 %) and `min_pixels` (20 px)
//!   of b's amodal mask, and the two visible masks meet (at least `min_adjacent` = 3
//!   neighbouring pixel pairs). This is the per-view relation of MetaGraspNet (masks that
//!   share a boundary, the parent nearer the camera) with the occlusion measured in 3D:
//!   layering this view shows. An object three layers up reaches b through the layers
//!   between; an overlap hidden under a third object shows once that object is gone (the
//!   execution re-plans after every removal). Cycles broken as in [`crate::plan::graph`];
//! - `queries`: every object with at least `min_visible_px` (30) visible pixels, with its
//!   `occlusion_paths`, `top_objects`, `k_min` and difficulty.
use crate::plan::graph::{Edge, Graph, Query};
use crate::plan::physics::rapier_pose;
use crate::plan::render::Render;
use crate::plan::scene::ScenePose;
use rapier3d_f64::prelude::*;
use serde::{Deserialize, Serialize};

/// Thresholds of the ground truth (see the module docs).
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(default, deny_unknown_fields)]
pub struct GtParams {
    pub min_ratio: f64,
    /// Smallest number of 4-neighbour pixel pairs where the two visible masks meet.
    pub min_adjacent: usize,
    pub min_pixels: usize,
    pub min_visible_px: usize,
    /// Largest gap (m) of a support contact.
    pub support_gap: f64,
    /// Smallest |n_z| of a support contact normal.
    pub support_normal_z: f64,
}

impl Default for GtParams {
    fn default() -> Self {
        GtParams {
            min_ratio: 0.05,
            min_adjacent: 3,
            min_pixels: 20,
            min_visible_px: 30,
            support_gap: 0.002,
            support_normal_z: 0.5,
        }
    }
}

/// A support contact: `upper` rests on `lower` at `point` (world, m).
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Support {
    pub upper: u16,
    pub lower: u16,
    pub point: [f64; 3],
}

/// Occlusion share of one ordered pair.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Occlusion {
    pub occluder: u16,
    pub occluded: u16,
    /// Share of the occluded object's amodal mask the occluder covers (anywhere in front).
    pub ratio: f64,
    pub pixels: usize,
    /// Share where the occluder lies directly over the occluded object (the next object in
    /// front of it on the ray: the edge relation).
    pub direct_ratio: f64,
    /// Share where the camera sees the occluder lying over the occluded object (the occluder
    /// is the visible surface and the occluded object the next one behind it).
    pub front_ratio: f64,
}

/// Per-object image statistics.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ObjectStats {
    pub id: u16,
    pub amodal_px: usize,
    pub visible_px: usize,
    /// visible / amodal (0 when not in view at all).
    pub visible_ratio: f64,
}

/// `gt.json`.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct GroundTruth {
    pub thresholds: GtParams,
    pub objects: Vec<ObjectStats>,
    pub occlusion: Vec<Occlusion>,
    pub supports: Vec<Support>,
    pub graph: Graph,
    pub queries: Vec<Query>,
}

/// Pixel pairs (4-neighbours) where the visible masks of two objects meet, per unordered
/// pair of object indices (smaller first).
pub fn adjacency(r: &Render) -> std::collections::BTreeMap<(usize, usize), usize> {
    let (w, h) = (r.width as usize, r.height as usize);
    let index: std::collections::BTreeMap<u16, usize> = r.ids.iter().enumerate().map(|(i, &id)| (id, i)).collect();
    let mut out = std::collections::BTreeMap::new();
    let add = |x: usize, y: usize| {
        let (a, b) = (r.instances[x], r.instances[y]);
        if a != b
            && a != 0
            && b != 0
            && let (Some(&i), Some(&j)) = (index.get(&a), index.get(&b))
        {
            *out.entry((i.min(j), i.max(j))).or_insert(0) += 1;
        }
    };
    crate::plan::render::for_each_neighbour_pair(w, h, add);
    out
}

/// The graph the camera's full 3D render implies (the oracle and the ground truth).
pub fn graph_from_render(r: &Render, p: &GtParams) -> Graph {
    let n = r.ids.len();
    let adj = adjacency(r);
    let mut edges = Vec::new();
    for a in 0..n {
        for b in 0..n {
            if a == b || r.direct[a][b] < p.min_pixels.max(1) {
                continue;
            }
            if adj.get(&(a.min(b), a.max(b))).copied().unwrap_or(0) < p.min_adjacent {
                continue;
            }
            let ratio = r.direct_ratio(a, b);
            if ratio >= p.min_ratio {
                let c = r.direct_uv[a][b];
                let k = r.direct[a][b] as f64;
                let px = [(c[0] as f64 / k) as u32, (c[1] as f64 / k) as u32];
                edges.push(Edge::new(r.ids[a], r.ids[b], ratio, Some(px)));
            }
        }
    }
    let mut g = Graph {
        nodes: r.ids.clone(),
        edges,
    };
    g.break_cycles();
    g
}

/// Ground truth of a rendered scene.
pub fn ground_truth(r: &Render, supports: Vec<Support>, p: &GtParams) -> GroundTruth {
    let n = r.ids.len();
    let objects = (0..n)
        .map(|i| ObjectStats {
            id: r.ids[i],
            amodal_px: r.amodal_px[i],
            visible_px: r.visible_px[i],
            visible_ratio: if r.amodal_px[i] > 0 {
                r.visible_px[i] as f64 / r.amodal_px[i] as f64
            } else {
                0.0
            },
        })
        .collect();
    let mut occlusion = Vec::new();
    for a in 0..n {
        for b in 0..n {
            if a != b && r.cover[a][b] > 0 {
                occlusion.push(Occlusion {
                    occluder: r.ids[a],
                    occluded: r.ids[b],
                    ratio: r.cover_ratio(a, b),
                    pixels: r.cover[a][b],
                    direct_ratio: r.direct_ratio(a, b),
                    front_ratio: r.front_ratio(a, b),
                });
            }
        }
    }
    let graph = graph_from_render(r, p);
    let queries = (0..n)
        .filter(|&i| r.visible_px[i] >= p.min_visible_px)
        .map(|i| graph.query(r.ids[i]))
        .collect();
    GroundTruth {
        thresholds: p.clone(),
        objects,
        occlusion,
        supports,
        graph,
        queries,
    }
}

/// Pairs of objects in support contact (upper first), from their convex pieces.
pub fn supports(shapes: &[(u16, &SharedShape, ScenePose)], p: &GtParams) -> Vec<Support> {
    let mut out = Vec::new();
    let pieces = |s: &SharedShape| -> Vec<(Pose, SharedShape)> {
        match s.as_compound() {
            Some(c) => c.shapes().to_vec(),
            None => vec![(Pose::identity(), s.clone())],
        }
    };
    for i in 0..shapes.len() {
        for j in i + 1..shapes.len() {
            let (pi, pj) = (rapier_pose(&shapes[i].2), rapier_pose(&shapes[j].2));
            let (ai, aj) = (shapes[i].1.compute_aabb(&pi), shapes[j].1.compute_aabb(&pj));
            if !ai.loosened(p.support_gap).intersects(&aj) {
                continue;
            }
            let mut best: Option<(f64, Vector, Vector)> = None;
            for (li, si) in pieces(shapes[i].1) {
                for (lj, sj) in pieces(shapes[j].1) {
                    let (wi, wj) = (pi * li, pj * lj);
                    if let Ok(Some(c)) = parry3d_f64::query::contact(&wi, si.as_ref(), &wj, sj.as_ref(), p.support_gap)
                        && c.normal1.z.abs() >= p.support_normal_z
                        && best.as_ref().is_none_or(|b| c.dist < b.0)
                    {
                        best = Some((c.dist, c.normal1, (c.point1 + c.point2) / 2.0));
                    }
                }
            }
            if let Some((_, n, pt)) = best {
                // normal1 points from i toward j: downward means i sits on j
                let (upper, lower) = if n.z < 0.0 {
                    (shapes[i].0, shapes[j].0)
                } else {
                    (shapes[j].0, shapes[i].0)
                };
                out.push(Support {
                    upper,
                    lower,
                    point: [pt.x, pt.y, pt.z],
                });
            }
        }
    }
    out
}
