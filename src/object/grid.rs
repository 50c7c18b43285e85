//! Distance fields sampled on a regular grid, evaluated by trilinear interpolation
//! with exact derivatives of the interpolant (gradient and Hessian).
//!
//! The optimizer uses these grids (about 20 ns a query); final metrics use the exact
//! distance. Inside a cell the interpolant is `f = Σ c_ijk wᵢ(x) wⱼ(y) w_k(z)` with linear
//! weights, so `∂²f/∂x² = 0` and the mixed second derivatives are constant per cell.
//! Outside the grid box: `f(p) = f(clamp(p)) + |p − clamp(p)|` (a 1-Lipschitz extension).
use crate::math::{M3, V3};
use rayon::prelude::*;

/// Coarse stride of [`Grid::build_multi`].
pub const COARSE: usize = 4;
/// Distance (m) from every surface beyond which grid nodes are interpolated from the coarse pass.
pub const BAND: f64 = 0.01;

/// Cells per block axis of [`Grid::lower_bound`].
pub const BLOCK: usize = 4;

/// A scalar field on a regular grid (metres).
#[derive(Debug, Clone)]
pub struct Grid {
    pub origin: V3,
    pub spacing: f64,
    pub dims: [usize; 3],
    data: Vec<f32>,
    /// Per block of [`BLOCK`]³ cells: the smallest node value on the block's nodes (its
    /// boundary nodes included), a lower bound of the interpolant on the block.
    block_min: Vec<f32>,
    /// Blocks per axis.
    bdims: [usize; 3],
}

impl Grid {
    /// Sample `f` at every node of the box `[lo, hi]` with the given spacing (see
    /// [`Grid::build_multi`]).
    pub fn build(lo: V3, hi: V3, spacing: f64, f: impl Fn(&V3) -> f64 + Sync) -> Grid {
        let [g] = Self::build_multi(lo, hi, spacing, |p| [f(p)]);
        g
    }

    /// Sample a function returning `K` distance values per node into `K` grids.
    ///
    /// Coarse to fine: `f` is first evaluated on every [`COARSE`]-th node; a fine node whose
    /// coarse cell has all corner values (every channel) farther than
    /// `diag + BAND` from zero (diag: the coarse cell diagonal) lies at least [`BAND`] from
    /// every surface and is interpolated trilinearly from the coarse corners; every other
    /// node is evaluated exactly. For a distance function the interpolation error there is
    /// about `h_c² / (8 d)` (sub-millimetre). Rows run in parallel; each node's value depends
    /// only on its position, so the result is deterministic.
    pub fn build_multi<const K: usize>(lo: V3, hi: V3, spacing: f64, f: impl Fn(&V3) -> [f64; K] + Sync) -> [Grid; K] {
        let dims = [0, 1, 2].map(|k| (((hi[k] - lo[k]) / spacing).ceil() as usize + 1).max(2));
        let (nx, ny, nz) = (dims[0], dims[1], dims[2]);
        let cdims = dims.map(|d| (d - 1).div_ceil(COARSE) + 1);
        let (cx, cy, cz) = (cdims[0], cdims[1], cdims[2]);
        let ch = spacing * COARSE as f64;
        let coarse: Vec<[f64; K]> = (0..cx * cy * cz)
            .into_par_iter()
            .map(|n| {
                let (i, j, k) = (n % cx, (n / cx) % cy, n / (cx * cy));
                f(&(lo + V3::new(i as f64, j as f64, k as f64) * ch))
            })
            .collect();
        let thresh = ch * 3f64.sqrt() + BAND;
        let rows: Vec<Vec<[f64; K]>> = (0..ny * nz)
            .into_par_iter()
            .map(|row| {
                let (j, k) = (row % ny, row / ny);
                (0..nx)
                    .map(|i| {
                        let idx = [i, j, k];
                        let mut b = [0usize; 3];
                        let mut u = [0f64; 3];
                        for a in 0..3 {
                            b[a] = (idx[a] / COARSE).min(cdims[a] - 2);
                            u[a] = (idx[a] as f64 - (b[a] * COARSE) as f64) / COARSE as f64;
                        }
                        let corner = |di: usize, dj: usize, dk: usize| {
                            &coarse[(b[0] + di) + cx * ((b[1] + dj) + cy * (b[2] + dk))]
                        };
                        let mut far = true;
                        'c: for di in 0..2 {
                            for dj in 0..2 {
                                for dk in 0..2 {
                                    if corner(di, dj, dk).iter().any(|v| v.abs() <= thresh) {
                                        far = false;
                                        break 'c;
                                    }
                                }
                            }
                        }
                        if !far {
                            return f(&(lo + V3::new(i as f64, j as f64, k as f64) * spacing));
                        }
                        let mut out = [0.0; K];
                        for di in 0..2 {
                            for dj in 0..2 {
                                for dk in 0..2 {
                                    let w = (if di == 0 { 1.0 - u[0] } else { u[0] })
                                        * (if dj == 0 { 1.0 - u[1] } else { u[1] })
                                        * (if dk == 0 { 1.0 - u[2] } else { u[2] });
                                    for (o, v) in out.iter_mut().zip(corner(di, dj, dk)) {
                                        *o += w * v;
                                    }
                                }
                            }
                        }
                        out
                    })
                    .collect()
            })
            .collect();
        std::array::from_fn(|c| {
            Self::from_data(
                lo,
                spacing,
                dims,
                rows.iter().flat_map(|r| r.iter().map(move |v| v[c] as f32)).collect(),
            )
        })
    }

    /// A grid from its node values (x fastest), with its block bounds.
    fn from_data(origin: V3, spacing: f64, dims: [usize; 3], data: Vec<f32>) -> Grid {
        // cells per axis: dims − 1; a block covers cells [B·BLOCK, (B+1)·BLOCK) and nodes
        // [B·BLOCK, (B+1)·BLOCK] (clipped to the grid)
        let bdims = dims.map(|d| (d - 1).div_ceil(BLOCK));
        let mut block_min = vec![f32::INFINITY; bdims[0] * bdims[1] * bdims[2]];
        for k in 0..dims[2] {
            for j in 0..dims[1] {
                for i in 0..dims[0] {
                    let v = data[i + dims[0] * (j + dims[1] * k)];
                    // the blocks whose node range holds this node: one or two per axis
                    let range = |n: usize, a: usize| {
                        let hi = (n / BLOCK).min(bdims[a] - 1);
                        let lo = if n.is_multiple_of(BLOCK) && n > 0 {
                            n / BLOCK - 1
                        } else {
                            hi
                        };
                        lo..=hi
                    };
                    for bk in range(k, 2) {
                        for bj in range(j, 1) {
                            for bi in range(i, 0) {
                                let m = &mut block_min[bi + bdims[0] * (bj + bdims[1] * bk)];
                                *m = m.min(v);
                            }
                        }
                    }
                }
            }
        }
        Grid {
            origin,
            spacing,
            dims,
            data,
            block_min,
            bdims,
        }
    }

    /// The zero level set as a closed, outward-oriented triangle mesh (naive surface nets,
    /// Gibson 1998): one vertex per cell whose corners change sign, at the mean of the
    /// linear zero crossings on its edges; one quad (two triangles) per grid edge whose ends
    /// change sign, joining the four cells around it, wound so that its normal points from
    /// the negative (inside) end to the positive one. Vertices lie within one cell of the
    /// zero set; the mesh is closed wherever the zero set stays a cell inside the grid box.
    /// Returns (vertices in m, triangles).
    pub fn surface_nets(&self) -> (Vec<V3>, Vec<[u32; 3]>) {
        let [nx, ny, nz] = self.dims;
        let (cx, cy) = (nx - 1, ny - 1);
        let cell_id = |i: usize, j: usize, k: usize| i + cx * (j + cy * k);
        let inside = |i: usize, j: usize, k: usize| self.at(i, j, k) < 0.0;
        let mut vid = vec![u32::MAX; cx * cy * (nz - 1)];
        let mut verts = Vec::new();
        const EDGES: [([usize; 3], [usize; 3]); 12] = [
            ([0, 0, 0], [1, 0, 0]),
            ([0, 1, 0], [1, 1, 0]),
            ([0, 0, 1], [1, 0, 1]),
            ([0, 1, 1], [1, 1, 1]),
            ([0, 0, 0], [0, 1, 0]),
            ([1, 0, 0], [1, 1, 0]),
            ([0, 0, 1], [0, 1, 1]),
            ([1, 0, 1], [1, 1, 1]),
            ([0, 0, 0], [0, 0, 1]),
            ([1, 0, 0], [1, 0, 1]),
            ([0, 1, 0], [0, 1, 1]),
            ([1, 1, 0], [1, 1, 1]),
        ];
        for k in 0..nz - 1 {
            for j in 0..cy {
                for i in 0..cx {
                    let mut sum = V3::zeros();
                    let mut n = 0;
                    for (a, b) in EDGES {
                        let va = self.at(i + a[0], j + a[1], k + a[2]);
                        let vb = self.at(i + b[0], j + b[1], k + b[2]);
                        if (va < 0.0) != (vb < 0.0) {
                            let t = va / (va - vb);
                            let pa = V3::new(a[0] as f64, a[1] as f64, a[2] as f64);
                            let pb = V3::new(b[0] as f64, b[1] as f64, b[2] as f64);
                            sum += pa + (pb - pa) * t;
                            n += 1;
                        }
                    }
                    if n > 0 {
                        let local = sum / n as f64 + V3::new(i as f64, j as f64, k as f64);
                        vid[cell_id(i, j, k)] = verts.len() as u32;
                        verts.push(self.origin + local * self.spacing);
                    }
                }
            }
        }
        let mut tris = Vec::new();
        let mut quad = |c: [u32; 4], flip: bool| {
            if c.contains(&u32::MAX) {
                return;
            }
            let c = if flip { [c[0], c[3], c[2], c[1]] } else { c };
            tris.push([c[0], c[1], c[2]]);
            tris.push([c[0], c[2], c[3]]);
        };
        let dims = [nx, ny, nz];
        for k in 0..nz {
            for j in 0..ny {
                for i in 0..nx {
                    let n = [i, j, k];
                    let here = inside(i, j, k);
                    // the edge from n along axis a; the four cells around it in the plane of
                    // the next two axes (b, c) = (a + 1, a + 2) mod 3, counter-clockwise about
                    // +a (a = b × c): offsets (−1, −1), (0, −1), (0, 0), (−1, 0)
                    for a in 0..3 {
                        let (b, c) = ((a + 1) % 3, (a + 2) % 3);
                        if n[a] + 1 >= dims[a] || n[b] < 1 || n[c] < 1 || n[b] >= dims[b] - 1 || n[c] >= dims[c] - 1 {
                            continue;
                        }
                        let mut m = n;
                        m[a] += 1;
                        if here == inside(m[0], m[1], m[2]) {
                            continue;
                        }
                        let cell = |db: usize, dc: usize| {
                            let mut q = n;
                            q[b] -= db;
                            q[c] -= dc;
                            vid[cell_id(q[0], q[1], q[2])]
                        };
                        quad([cell(1, 1), cell(0, 1), cell(0, 0), cell(1, 0)], !here);
                    }
                }
            }
        }
        (verts, tris)
    }

    /// Number of nodes.
    pub fn len(&self) -> usize {
        self.data.len()
    }
    /// True when there are no nodes.
    pub fn is_empty(&self) -> bool {
        self.data.is_empty()
    }

    #[inline]
    fn at(&self, i: usize, j: usize, k: usize) -> f64 {
        self.data[i + self.dims[0] * (j + self.dims[1] * k)] as f64
    }

    /// A lower bound of [`Self::eval`]'s value at `p` from one lookup: the smallest node
    /// value of the block of cells holding `p` (clamped into the grid box), plus `p`'s
    /// distance to the box along the axes outside it (a trilinear interpolant is a convex
    /// combination of its cell's corners; outside the box the field adds `|p − clamp(p)|`,
    /// at least the largest single-axis excess).
    #[inline]
    pub fn lower_bound(&self, p: &V3) -> f64 {
        let h = self.spacing;
        let mut b = [0usize; 3];
        let mut out = 0.0f64;
        for a in 0..3 {
            let x = (p[a] - self.origin[a]) / h;
            let maxc = (self.dims[a] - 1) as f64;
            let xc = x.clamp(0.0, maxc);
            out = out.max((x - xc).abs() * h);
            // the cell of `eval_impl` (base clipped to dims − 2), then its block
            let cell = (xc as usize).min(self.dims[a] - 2);
            b[a] = cell / BLOCK;
        }
        self.block_min[b[0] + self.bdims[0] * (b[1] + self.bdims[1] * b[2])] as f64 + out
    }

    /// [`Self::eval`] where the value may lie below `threshold`; `None` where
    /// [`Self::lower_bound`] shows it is at least `threshold` (with 1 nm to spare, so that
    /// the interpolant's round-off cannot take a skipped value below it).
    #[inline]
    pub fn eval_below(&self, p: &V3, threshold: f64) -> Option<(f64, V3)> {
        if self.lower_bound(p) >= threshold + 1e-9 {
            return None;
        }
        Some(self.eval(p))
    }

    /// Value and gradient at `p`.
    #[inline]
    pub fn eval(&self, p: &V3) -> (f64, V3) {
        let (v, g, _) = self.eval_impl(p, false);
        (v, g)
    }

    /// Value and gradient of the same interpolant as [`Self::eval`] (outside the box too),
    /// by nested linear interpolation along x, y, z: about a third of `eval`'s arithmetic,
    /// equal to it up to round-off but not bit for bit (the grasp optimizer keeps `eval`, so
    /// that its recorded results do not move). Used by the pose fit.
    #[inline]
    pub fn eval_lerp(&self, p: &V3) -> (f64, V3) {
        let inv = 1.0 / self.spacing;
        let mut u = [0.0; 3];
        let mut base = [0usize; 3];
        let mut out = V3::zeros();
        for a in 0..3 {
            let x = (p[a] - self.origin[a]) * inv;
            let xc = x.clamp(0.0, (self.dims[a] - 1) as f64);
            out[a] = (x - xc) * self.spacing;
            // xc ≥ 0: truncation is the floor
            let b = (xc as usize).min(self.dims[a] - 2);
            base[a] = b;
            u[a] = xc - b as f64;
        }
        let (sy, sz) = (self.dims[0], self.dims[0] * self.dims[1]);
        let i0 = base[0] + sy * base[1] + sz * base[2];
        let c = &self.data[i0..=i0 + 1 + sy + sz];
        let at = |j: usize, k: usize| (c[sy * j + sz * k] as f64, c[1 + sy * j + sz * k] as f64);
        // along x: value and x-slope on the four x-edges (j, k)
        let ex = |j: usize, k: usize| {
            let (c0, c1) = at(j, k);
            (c0 + u[0] * (c1 - c0), c1 - c0)
        };
        let (a00, a10, a01, a11) = (ex(0, 0), ex(1, 0), ex(0, 1), ex(1, 1));
        // along y, at k = 0 and 1: value, x-slope, y-slope
        let ey =
            |a0: (f64, f64), a1: (f64, f64)| (a0.0 + u[1] * (a1.0 - a0.0), a0.1 + u[1] * (a1.1 - a0.1), a1.0 - a0.0);
        let (b0, b1) = (ey(a00, a10), ey(a01, a11));
        // along z
        let lz = |x0: f64, x1: f64| x0 + u[2] * (x1 - x0);
        let mut v = lz(b0.0, b1.0);
        let mut g = V3::new(lz(b0.1, b1.1), lz(b0.2, b1.2), b1.0 - b0.0) * inv;
        let on = out.norm();
        if on > 0.0 {
            // clamped axes: as in `eval`
            for a in 0..3 {
                if out[a] != 0.0 {
                    g[a] = 0.0;
                }
            }
            v += on;
            g += out / on;
        }
        (v, g)
    }

    /// Value, gradient and Hessian of the interpolant at `p`.
    #[inline]
    pub fn eval_hessian(&self, p: &V3) -> (f64, V3, M3) {
        self.eval_impl(p, true)
    }

    // inlined so that `eval`'s constant `hess = false` removes the Hessian's work
    #[allow(clippy::needless_range_loop)]
    #[inline(always)]
    fn eval_impl(&self, p: &V3, hess: bool) -> (f64, V3, M3) {
        let h = self.spacing;
        let mut u = [0.0; 3];
        let mut base = [0usize; 3];
        let mut out = V3::zeros();
        for a in 0..3 {
            let x = (p[a] - self.origin[a]) / h;
            let maxc = (self.dims[a] - 1) as f64;
            let xc = x.clamp(0.0, maxc);
            out[a] = (x - xc) * h;
            // xc ≥ 0, so truncation is the floor (and much cheaper than a libm call)
            let b = (xc as usize).min(self.dims[a] - 2);
            base[a] = b;
            u[a] = xc - b as f64;
        }
        // the cell's eight corners: one base index and the strides of the three axes
        let (sy, sz) = (self.dims[0], self.dims[0] * self.dims[1]);
        let i0 = base[0] + sy * base[1] + sz * base[2];
        let corners = &self.data[i0..=i0 + 1 + sy + sz];
        let mut c = [[[0.0; 2]; 2]; 2];
        for (di, ci) in c.iter_mut().enumerate() {
            for (dj, cj) in ci.iter_mut().enumerate() {
                for (dk, ck) in cj.iter_mut().enumerate() {
                    *ck = corners[di + sy * dj + sz * dk] as f64;
                }
            }
        }
        let w = |a: usize, d: usize| if d == 0 { 1.0 - u[a] } else { u[a] };
        let dw = |d: usize| if d == 0 { -1.0 } else { 1.0 };
        let mut v = 0.0;
        let mut g = V3::zeros();
        let mut hm = M3::zeros();
        for di in 0..2 {
            for dj in 0..2 {
                for dk in 0..2 {
                    let cv = c[di][dj][dk];
                    let (wx, wy, wz) = (w(0, di), w(1, dj), w(2, dk));
                    v += cv * wx * wy * wz;
                    g.x += cv * dw(di) * wy * wz;
                    g.y += cv * wx * dw(dj) * wz;
                    g.z += cv * wx * wy * dw(dk);
                    if hess {
                        hm[(0, 1)] += cv * dw(di) * dw(dj) * wz;
                        hm[(0, 2)] += cv * dw(di) * wy * dw(dk);
                        hm[(1, 2)] += cv * wx * dw(dj) * dw(dk);
                    }
                }
            }
        }
        g /= h;
        if hess {
            hm /= h * h;
            hm[(1, 0)] = hm[(0, 1)];
            hm[(2, 0)] = hm[(0, 2)];
            hm[(2, 1)] = hm[(1, 2)];
        }
        let on = out.norm();
        if on > 0.0 {
            // clamped axes: the interpolant does not move along them; the distance to the
            // box adds |out| with gradient out/|out| and Hessian (P_c − u uᵀ)/|out|
            let u = out / on;
            for a in 0..3 {
                if out[a] != 0.0 {
                    g[a] = 0.0;
                    for b in 0..3 {
                        hm[(a, b)] = 0.0;
                        hm[(b, a)] = 0.0;
                    }
                }
            }
            if hess {
                for a in 0..3 {
                    if out[a] != 0.0 {
                        hm[(a, a)] += 1.0 / on;
                    }
                }
                hm -= u * u.transpose() / on;
            }
            v += on;
            g += u;
        }
        (v, g, hm)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `eval_lerp` is `eval` up to round-off, inside the box, on its faces and outside it.
    #[test]
    fn eval_lerp_is_eval() {
        let g = Grid::build(V3::new(-0.03, -0.02, -0.025), V3::new(0.03, 0.02, 0.025), 0.004, |p| {
            (p - V3::new(0.004, -0.003, 0.002)).norm() - 0.015 + 0.2 * p.x * p.y
        });
        let mut rng = 12345u64;
        let mut next = || {
            rng = rng.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (rng >> 11) as f64 / (1u64 << 53) as f64
        };
        for _ in 0..5000 {
            let p = V3::new(next() - 0.5, next() - 0.5, next() - 0.5) * 0.09;
            let (v0, g0) = g.eval(&p);
            let (v1, g1) = g.eval_lerp(&p);
            assert!((v0 - v1).abs() < 1e-12, "{p:?}: {v0} {v1}");
            assert!((g0 - g1).norm() < 1e-9, "{p:?}: {g0:?} {g1:?}");
        }
    }

    /// Surface nets of a sphere's distance: every vertex within one cell of the sphere, every
    /// edge shared by exactly two triangles in opposite directions (closed, consistently
    /// wound), and the enclosed volume positive (outward normals) and within 3 % of 4/3 π r³.
    #[test]
    fn surface_nets_of_a_sphere_are_closed_and_outward() {
        let r = 0.03;
        let h = 0.002;
        let g = Grid::build(V3::from_element(-0.04), V3::from_element(0.04), h, |p| p.norm() - r);
        let (v, t) = g.surface_nets();
        assert!(t.len() > 1000, "{} triangles", t.len());
        for p in &v {
            assert!((p.norm() - r).abs() < h, "{}", p.norm());
        }
        let mut edges = std::collections::HashMap::new();
        for f in &t {
            for e in 0..3 {
                *edges.entry((f[e], f[(e + 1) % 3])).or_insert(0) += 1;
            }
        }
        for (&(a, b), &n) in &edges {
            assert_eq!(n, 1, "edge {a}-{b} used {n} times one way");
            assert_eq!(edges.get(&(b, a)), Some(&1), "edge {a}-{b} has no opposite");
        }
        let vol: f64 = t
            .iter()
            .map(|f| v[f[0] as usize].dot(&v[f[1] as usize].cross(&v[f[2] as usize])) / 6.0)
            .sum();
        let want = 4.0 / 3.0 * std::f64::consts::PI * r * r * r;
        assert!((vol / want - 1.0).abs() < 0.03, "{vol} vs {want}");
    }

    /// The block bound never exceeds the interpolant, inside or outside the box, and it is
    /// close enough to skip points far from the surface.
    #[test]
    fn the_block_bound_is_below_the_value_and_skips_far_points() {
        use rand::{RngExt, SeedableRng, rngs::StdRng};
        let f = |p: &V3| p.norm() - 0.05;
        // 0.0021 spacing: the last block is partial on every axis
        let g = Grid::build(V3::repeat(-0.1), V3::new(0.1, 0.09, 0.08), 0.0021, f);
        let mut rng = StdRng::seed_from_u64(5);
        let mut skipped = 0;
        for _ in 0..20000 {
            let p = V3::from_fn(|_, _| rng.random_range(-0.14..0.14));
            let (v, grad) = g.eval(&p);
            let lb = g.lower_bound(&p);
            assert!(lb <= v + 1e-12, "{p}: bound {lb} above {v}");
            match g.eval_below(&p, 0.01) {
                Some(e) => assert_eq!(e, (v, grad)),
                None => {
                    assert!(v >= 0.01);
                    skipped += 1;
                }
            }
        }
        // 0.01 above the surface: most of the box (the sphere is small) is skipped
        assert!(skipped > 15000, "{skipped}");
    }
    #[test]
    fn sphere_sdf_is_accurate_and_gradient_exact() {
        let f = |p: &V3| p.norm() - 0.05;
        let g = Grid::build(V3::repeat(-0.1), V3::repeat(0.1), 0.002, f);
        let p = V3::new(0.0313, -0.0207, 0.0171);
        let (v, grad, hs) = g.eval_hessian(&p);
        assert!((v - f(&p)).abs() < 2e-4, "{v}");
        assert!((grad - p.normalize()).norm() < 0.05);
        let h = 1e-7;
        for a in 0..3 {
            let mut d = V3::zeros();
            d[a] = h;
            let (vp, gp) = g.eval(&(p + d));
            let (vm, gm) = g.eval(&(p - d));
            assert!(((vp - vm) / (2.0 * h) - grad[a]).abs() < 1e-6);
            let col = (gp - gm) / (2.0 * h);
            assert!((col - hs.column(a)).norm() < 1e-4, "{col} {}", hs.column(a));
        }
        // outside the box: 1-Lipschitz extension, derivatives still exact
        let (v, _) = g.eval(&V3::new(0.3, 0.0, 0.0));
        assert!((v - 0.25).abs() < 1e-3);
        for p in [V3::new(0.1301, 0.0213, -0.0331), V3::new(0.1507, 0.1203, 0.0107)] {
            let (_, grad, hs) = g.eval_hessian(&p);
            for a in 0..3 {
                let mut d = V3::zeros();
                d[a] = h;
                let (vp, gp) = g.eval(&(p + d));
                let (vm, gm) = g.eval(&(p - d));
                let fd = (vp - vm) / (2.0 * h);
                assert!((fd - grad[a]).abs() < 1e-6, "{p} axis {a}: {fd} vs {}", grad[a]);
                assert!(((gp - gm) / (2.0 * h) - hs.column(a)).norm() < 1e-4);
            }
        }
    }
}
