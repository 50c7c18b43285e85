//! Target-centric obstruction graphs (UNOBench conventions).
//!
//! An edge `a → b` reads "b is occluded (obstructed) by a": a must be removed before b.
//! A path runs from a top-level obstructor (a node nobody obstructs) down to the target,
//! e.g. `[3, 2, 4, 1]` for target 1; the top-level set is the set of path heads. An
//! unobstructed target has the single path `[t]` and top-level set `{t}`.
//! Difficulty from `k_min`, the fewest edges on any path: 0 No-Occ, 1 Easy, 2 Medium,
//! ≥ 3 Hard.
//!
//! **Cycles** (two objects leaning on each other can each hide part of the other):
//! [`Graph::break_cycles`] keeps, of a mutual pair, the direction with the larger
//! occlusion ratio, then repeatedly deletes the weakest edge (smallest ratio, ties: larger
//! ids) of any remaining cycle until the graph is acyclic.
use serde::{Deserialize, Serialize};
use std::collections::{BTreeMap, BTreeSet, VecDeque};

named_enum! {
    /// How much of an object another hides (UNOBench's words, lowercase).
    pub enum Severity {
        Slightly = "slightly",
        Partially = "partially",
        Mostly = "mostly",
        Heavily = "heavily",
    }
}

impl Severity {
    /// From the occlusion ratio: < 0.10 slightly, < 0.40 partially, < 0.70 mostly, else
    /// heavily.
    pub fn of_ratio(ratio: f64) -> Severity {
        if ratio < 0.10 {
            Severity::Slightly
        } else if ratio < 0.40 {
            Severity::Partially
        } else if ratio < 0.70 {
            Severity::Mostly
        } else {
            Severity::Heavily
        }
    }
}

/// One obstruction.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Edge {
    /// The object in front (to remove first).
    pub occluder: u16,
    /// The object it hides.
    pub occluded: u16,
    /// Share of the occluded object's (estimated) amodal mask that the occluder hides.
    pub ratio: f64,
    /// [`Severity::of_ratio`] of `ratio`.
    pub severity: Severity,
    /// A pixel (u, v) where the two meet in the image, when known.
    pub contact_px: Option<[u32; 2]>,
}

impl Edge {
    pub fn new(occluder: u16, occluded: u16, ratio: f64, contact_px: Option<[u32; 2]>) -> Edge {
        Edge {
            occluder,
            occluded,
            ratio,
            severity: Severity::of_ratio(ratio),
            contact_px,
        }
    }
}

named_enum! {
    /// A query's difficulty level from `k_min` (UNOBench's names: `No-Occ`, `Easy`, `Medium`,
    /// `Hard`).
    pub enum Difficulty {
        NoOcc = "No-Occ",
        Easy = "Easy",
        Medium = "Medium",
        Hard = "Hard",
    }
}

impl Difficulty {
    /// 0 No-Occ, 1 Easy, 2 Medium, ≥ 3 Hard.
    pub fn of_k_min(k_min: usize) -> Difficulty {
        Difficulty::ALL[k_min.min(3)]
    }
}

/// The four levels' names in report order ([`Difficulty::ALL`]).
pub const LEVELS: [&str; 4] = [
    Difficulty::ALL[0].name(),
    Difficulty::ALL[1].name(),
    Difficulty::ALL[2].name(),
    Difficulty::ALL[3].name(),
];

/// An obstruction graph over object ids.
#[derive(Debug, Clone, Default, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Graph {
    pub nodes: Vec<u16>,
    pub edges: Vec<Edge>,
}

/// The target-centric answer for one query.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Query {
    pub target: u16,
    /// Paths, each from a top-level obstructor down to the target.
    pub paths: Vec<Vec<u16>>,
    /// True when more paths existed than [`MAX_PATHS`] (the top set is still exact).
    pub paths_truncated: bool,
    /// Top-level set (sorted).
    pub top_objects: Vec<u16>,
    pub k_min: usize,
    pub difficulty: Difficulty,
}

/// Most paths enumerated per query.
pub const MAX_PATHS: usize = 256;

impl Graph {
    /// Occluders of `b` (sorted ids).
    pub fn occluders(&self, b: u16) -> Vec<u16> {
        let mut v: Vec<u16> = self
            .edges
            .iter()
            .filter(|e| e.occluded == b)
            .map(|e| e.occluder)
            .collect();
        v.sort_unstable();
        v.dedup();
        v
    }

    pub fn edge(&self, a: u16, b: u16) -> Option<&Edge> {
        self.edges.iter().find(|e| e.occluder == a && e.occluded == b)
    }

    /// Remove a node and its edges (the object was taken out).
    pub fn remove(&mut self, id: u16) {
        self.nodes.retain(|&n| n != id);
        self.edges.retain(|e| e.occluder != id && e.occluded != id);
    }

    /// Make the graph acyclic (see the module docs).
    pub fn break_cycles(&mut self) {
        // mutual pairs: keep the stronger direction (ties: the smaller occluder id)
        let mut drop = BTreeSet::new();
        for e in &self.edges {
            if let Some(r) = self.edge(e.occluded, e.occluder) {
                let weaker = e.ratio < r.ratio || (e.ratio == r.ratio && e.occluder > r.occluder);
                if weaker {
                    drop.insert((e.occluder, e.occluded));
                }
            }
        }
        self.edges.retain(|e| !drop.contains(&(e.occluder, e.occluded)));
        while let Some(cycle) = self.find_cycle() {
            let weakest = cycle
                .iter()
                .filter_map(|&(a, b)| self.edge(a, b))
                .min_by(|x, y| {
                    x.ratio
                        .total_cmp(&y.ratio)
                        .then((y.occluder, y.occluded).cmp(&(x.occluder, x.occluded)))
                })
                .map(|e| (e.occluder, e.occluded));
            match weakest {
                Some((a, b)) => self.edges.retain(|e| !(e.occluder == a && e.occluded == b)),
                None => break,
            }
        }
    }

    /// Some cycle as a list of edges, or `None` (iterative DFS, deterministic order).
    fn find_cycle(&self) -> Option<Vec<(u16, u16)>> {
        let mut out: BTreeMap<u16, Vec<u16>> = BTreeMap::new();
        for e in &self.edges {
            out.entry(e.occluder).or_default().push(e.occluded);
        }
        for v in out.values_mut() {
            v.sort_unstable();
        }
        let mut state: BTreeMap<u16, u8> = BTreeMap::new(); // 1 on stack, 2 done
        let starts: Vec<u16> = out.keys().copied().collect();
        for s in starts {
            if state.contains_key(&s) {
                continue;
            }
            let mut stack: Vec<(u16, usize)> = vec![(s, 0)];
            state.insert(s, 1);
            while let Some(&mut (n, ref mut i)) = stack.last_mut() {
                let next = out.get(&n).and_then(|v| v.get(*i)).copied();
                *i += 1;
                match next {
                    None => {
                        state.insert(n, 2);
                        stack.pop();
                    }
                    Some(m) => match state.get(&m) {
                        Some(1) => {
                            let pos = stack.iter().position(|(x, _)| *x == m).unwrap_or(0);
                            let mut nodes: Vec<u16> = stack[pos..].iter().map(|(x, _)| *x).collect();
                            nodes.push(m);
                            return Some(nodes.windows(2).map(|w| (w[0], w[1])).collect());
                        }
                        Some(_) => {}
                        None => {
                            state.insert(m, 1);
                            stack.push((m, 0));
                        }
                    },
                }
            }
        }
        None
    }

    /// Ancestors of `t` (everything that must go before it), sorted.
    pub fn ancestors(&self, t: u16) -> Vec<u16> {
        let mut seen = BTreeSet::new();
        let mut q = VecDeque::from([t]);
        while let Some(n) = q.pop_front() {
            for a in self.occluders(n) {
                if a != t && seen.insert(a) {
                    q.push_back(a);
                }
            }
        }
        seen.into_iter().collect()
    }

    /// Target-centric query: paths (depth-first, occluders in id order), top set, k_min.
    /// The graph must be acyclic ([`Graph::break_cycles`]).
    pub fn query(&self, t: u16) -> Query {
        let mut paths = Vec::new();
        let mut truncated = false;
        // DFS upward from the target; a path is complete at a node without occluders
        let mut stack: Vec<Vec<u16>> = vec![vec![t]];
        while let Some(chain) = stack.pop() {
            let head = *chain.last().unwrap_or(&t);
            let occ: Vec<u16> = self
                .occluders(head)
                .into_iter()
                .filter(|a| !chain.contains(a))
                .collect();
            if occ.is_empty() {
                if paths.len() >= MAX_PATHS {
                    truncated = true;
                    continue;
                }
                let mut p = chain.clone();
                p.reverse();
                paths.push(p);
            } else {
                for a in occ.into_iter().rev() {
                    let mut c = chain.clone();
                    c.push(a);
                    stack.push(c);
                }
            }
        }
        // top set and k_min exactly, whatever the truncation
        let anc = self.ancestors(t);
        let mut tops: Vec<u16> = anc.iter().copied().filter(|&a| self.occluders(a).is_empty()).collect();
        if anc.is_empty() {
            tops = vec![t];
        }
        tops.sort_unstable();
        let k_min = self.k_min(t);
        Query {
            target: t,
            paths,
            paths_truncated: truncated,
            top_objects: tops,
            k_min,
            difficulty: Difficulty::of_k_min(k_min),
        }
    }

    /// Fewest edges from any top-level obstructor down to `t` (0 when unobstructed).
    pub fn k_min(&self, t: u16) -> usize {
        // BFS upward; the first node reached without occluders gives the distance
        let mut dist: BTreeMap<u16, usize> = BTreeMap::from([(t, 0)]);
        let mut q = VecDeque::from([t]);
        while let Some(n) = q.pop_front() {
            let occ = self.occluders(n);
            if occ.is_empty() {
                return dist[&n];
            }
            let dn = dist[&n];
            for a in occ {
                if let std::collections::btree_map::Entry::Vacant(e) = dist.entry(a) {
                    e.insert(dn + 1);
                    q.push_back(a);
                }
            }
        }
        0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn g(edges: &[(u16, u16, f64)]) -> Graph {
        let mut nodes: Vec<u16> = edges.iter().flat_map(|e| [e.0, e.1]).collect();
        nodes.sort_unstable();
        nodes.dedup();
        Graph {
            nodes,
            edges: edges.iter().map(|&(a, b, r)| Edge::new(a, b, r, None)).collect(),
        }
    }

    #[test]
    fn paths_tops_and_kmin_of_a_small_dag() {
        // 3 → 2 → 4 → 1 and 5 → 1: tops {3, 5}, k_min 1
        let gr = g(&[(3, 2, 0.5), (2, 4, 0.5), (4, 1, 0.3), (5, 1, 0.2)]);
        let q = gr.query(1);
        assert_eq!(q.paths, vec![vec![3, 2, 4, 1], vec![5, 1]]);
        assert_eq!(q.top_objects, vec![3, 5]);
        assert_eq!((q.k_min, q.difficulty), (1, Difficulty::Easy));
        let q = gr.query(4);
        assert_eq!(
            (q.paths.clone(), q.k_min, q.difficulty.name()),
            (vec![vec![3, 2, 4]], 2, "Medium")
        );
        let q = gr.query(3);
        assert_eq!((q.paths, q.top_objects, q.k_min), (vec![vec![3]], vec![3], 0));
    }

    #[test]
    fn hard_needs_every_path_long() {
        let gr = g(&[
            (5, 4, 0.2),
            (4, 3, 0.2),
            (3, 1, 0.2),
            (6, 2, 0.2),
            (2, 7, 0.2),
            (7, 1, 0.2),
        ]);
        let q = gr.query(1);
        assert_eq!(q.k_min, 3);
        assert_eq!(q.difficulty, Difficulty::Hard);
        assert_eq!(q.top_objects, vec![5, 6]);
    }

    #[test]
    fn cycles_are_broken_at_the_weakest_edge() {
        let mut gr = g(&[(1, 2, 0.3), (2, 1, 0.1), (2, 3, 0.5), (3, 4, 0.2), (4, 2, 0.05)]);
        gr.break_cycles();
        assert!(gr.edge(2, 1).is_none() && gr.edge(1, 2).is_some());
        assert!(gr.edge(4, 2).is_none() && gr.edge(3, 4).is_some());
        assert!(gr.find_cycle().is_none());
    }

    #[test]
    fn severity_words_follow_unobench() {
        assert_eq!(Severity::of_ratio(0.05).name(), "slightly");
        assert_eq!(Severity::of_ratio(0.1).name(), "partially");
        assert_eq!(Severity::of_ratio(0.69).name(), "mostly");
        assert_eq!(Severity::of_ratio(0.7).name(), "heavily");
        // written as UNOBench's words
        assert_eq!(serde_json::to_string(&Severity::Heavily).unwrap(), "\"heavily\"");
        assert_eq!(serde_json::to_string(&Difficulty::NoOcc).unwrap(), "\"No-Occ\"");
        for d in Difficulty::ALL {
            let back: Difficulty = serde_json::from_str(&serde_json::to_string(&d).unwrap()).unwrap();
            assert_eq!(back, d);
        }
        // one table per enum (`named_enum!`): every name reads back, another is an error
        // naming the choices
        use crate::plan::planner::Status;
        for s in Status::ALL {
            assert_eq!(Status::from_name(s.name()), Some(s));
            assert_eq!(serde_json::to_string(&s).unwrap(), format!("\"{s}\""));
        }
        let e = serde_json::from_str::<Severity>("\"heavy\"").unwrap_err().to_string();
        assert!(e.contains("heavy") && e.contains("heavily"), "{e}");
    }
}
