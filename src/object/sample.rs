//! Deterministic surface sampling and farthest point sampling.
use crate::math::V3;
use rand::{RngExt, SeedableRng, rngs::StdRng};

/// `n` points sampled uniformly by area on a triangle mesh (seeded), with face normals and
/// face indices.
pub fn sample_surface(v: &[V3], faces: &[[u32; 3]], n: usize, seed: u64) -> Vec<(V3, V3, usize)> {
    let mut cdf = Vec::with_capacity(faces.len());
    let mut acc = 0.0;
    for f in faces {
        let (a, b, c) = (v[f[0] as usize], v[f[1] as usize], v[f[2] as usize]);
        acc += 0.5 * (b - a).cross(&(c - a)).norm();
        cdf.push(acc);
    }
    let mut rng = StdRng::seed_from_u64(seed);
    let mut out = Vec::with_capacity(n);
    if acc <= 0.0 {
        return out;
    }
    for _ in 0..n {
        let r: f64 = rng.random::<f64>() * acc;
        let i = cdf.partition_point(|&x| x < r).min(faces.len() - 1);
        let f = faces[i];
        let (a, b, c) = (v[f[0] as usize], v[f[1] as usize], v[f[2] as usize]);
        let (mut s, mut t): (f64, f64) = (rng.random(), rng.random());
        if s + t > 1.0 {
            s = 1.0 - s;
            t = 1.0 - t;
        }
        let p = a + (b - a) * s + (c - a) * t;
        let nrm = (b - a).cross(&(c - a)).normalize();
        out.push((p, nrm, i));
    }
    out
}

/// Farthest point sampling: `k` indices, starting from the point farthest from the centroid.
pub fn farthest_point_sampling(pts: &[V3], k: usize) -> Vec<usize> {
    if pts.is_empty() || k == 0 {
        return vec![];
    }
    let k = k.min(pts.len());
    let c = pts.iter().sum::<V3>() / pts.len() as f64;
    let mut dist: Vec<f64> = pts.iter().map(|p| (p - c).norm_squared()).collect();
    let mut cur = (0..pts.len()).max_by(|&a, &b| dist[a].total_cmp(&dist[b])).unwrap_or(0);
    dist.iter_mut().for_each(|d| *d = f64::INFINITY);
    let mut out = Vec::with_capacity(k);
    for _ in 0..k {
        out.push(cur);
        let pc = pts[cur];
        let mut best = (0, -1.0);
        for (i, d) in dist.iter_mut().enumerate() {
            let nd = (pts[i] - pc).norm_squared();
            if nd < *d {
                *d = nd;
            }
            if *d > best.1 {
                best = (i, *d);
            }
        }
        cur = best.0;
    }
    out
}
