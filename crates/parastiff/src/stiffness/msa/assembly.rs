//! The aggregated MSA system of one leg (paper eqs. 16–38), generated element by element.
//!
//! Nodes `0 … N−1` run from the ground (node 0) to the platform point (node `N−1`, the paper's
//! `e`). Every node `n` carries a wrench `W_n` and a twist `Δt_n` (global frame, at the node).
//! `W_n` is the wrench applied at node `n` *on the element that starts there* (its proximal
//! neighbour receives `−W_n`); at the platform node, `W_ext = −W_e` (eq. 37).
//!
//! Unknown order (as the paper's eq. 38): `[W_0 … W_{N−1}, Δt_0 … Δt_{N−2} | Δt_{N−1}]`.
//! Row order: base (eq. 16), then 12 rows per element in chain order, then the load (eq. 37).
//! Hence `A` is `(12N − 6)²` (102 for a Tripteron leg: N = 9 nodes), `B` is `(12N − 6)×6`,
//! `C` is `6×(12N − 6)`, and `D = 0`; the leg stiffness is `K = D − C A⁻¹ B` (eq. 39).
//!
//! Element rows for an element from node `i` to node `j` (`f_i = W_i`, `f_j = −W_j` are the
//! wrenches applied on the element):
//! - beam (eq. 17): `−W_i + K₁₁Δt_i + K₁₂Δt_j = 0`, `W_j + K₂₁Δt_i + K₂₂Δt_j = 0` with the
//!   global blocks `K_ab = R₆ K_ab,local R₆ᵀ`; the rows are stored premultiplied by `R₆ᵀ`
//!   (`−R₆ᵀW_i + K₁₁,local R₆ᵀΔt_i + …`), an equivalent form that rounds better;
//! - rigid link `r = p_j − p_i` (eqs. 18–22): `D(r)Δt_i − Δt_j = 0`, `W_i − D(r)ᵀW_j = 0`;
//! - passive joint with free twist `s` (eq. 30): `λʳ(Δt_i − Δt_j) = 0`, `λʳ(W_i − W_j) = 0`,
//!   `sᵀW_i = 0`, `sᵀW_j = 0`;
//! - elastic joint of stiffness `k` (eq. 23): `λʳ(Δt_i − Δt_j) = 0`, `W_i − W_j = 0`,
//!   `sᵀW_i − k sᵀΔt_i + k sᵀΔt_j = 0`,
//!
//! where the rows of `λʳ` (5×6) span the complement of `s` (the paper's selection matrices
//! when the axis is a coordinate axis). Every block is written densely, explicit zeros
//! included, so the sparsity pattern depends only on the leg's [`Signature`].

use nalgebra::{Matrix6, Point3, RowVector6, Vector3, Vector6};

use crate::numeric::spatial::{rotate6, twist_transport};
use crate::structure::beam::PosedBeam;
use crate::structure::leg::{Element, Joint, PosedLeg};

/// The structure of a leg as MSA sees it: element kinds and beam subdivisions. Two legs with
/// the same signature give systems with the same sparsity pattern.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct Signature(pub(crate) Vec<u32>);

impl Signature {
    /// The signature of `leg`.
    pub fn of(leg: &PosedLeg) -> Self {
        Signature(
            leg.elements
                .iter()
                .map(|e| match e {
                    Element::Joint(j) if j.stiffness.is_some() => 1,
                    Element::Joint(_) => 2,
                    Element::Rigid { .. } => 3,
                    Element::Beam(b) => 4 + b.elements as u32,
                })
                .collect(),
        )
    }
}

/// Receives the non-zero pattern and values of the aggregated system, entry by entry.
pub(crate) trait Sink {
    /// Adds `value` at `(row, col)` of the full `12N × 12N` system.
    fn add(&mut self, row: usize, col: usize, value: f64);
}

/// Number of nodes of `leg` once its beams are split (saturating at `usize::MAX` for absurd
/// subdivisions, which the solvers refuse before sizing anything).
pub fn node_count(leg: &PosedLeg) -> usize {
    leg.elements
        .iter()
        .map(|e| match e {
            Element::Beam(b) => b.elements.max(1),
            _ => 1,
        })
        .fold(1usize, usize::saturating_add)
}

/// The size `12N − 6` of the paper's block `A` for `leg` (102 for a Tripteron leg);
/// saturating, like [`node_count`].
pub fn system_size(leg: &PosedLeg) -> usize {
    node_count(leg).saturating_mul(12).saturating_sub(6)
}

/// Writes the full system `[[A, B], [C, D]]` (`12N × 12N`) of `leg` into `sink`.
///
/// `wrench_unit` (N) rescales the wrench unknowns, `W = wrench_unit · W̃`: it multiplies every
/// wrench column, which leaves `K = D − C A⁻¹ B` unchanged exactly (the load row is a wrench
/// column too) but balances `A`, whose rows otherwise mix entries of 1 and of 10⁶–10⁹; the LU
/// then keeps the result at round-off level. `1.0` gives the paper's system as printed.
pub(crate) fn assemble(leg: &PosedLeg, sink: &mut impl Sink, wrench_unit: f64) {
    let n = node_count(leg);
    let mut w = Writer {
        sink,
        nodes: n,
        row: 0,
        wrench_unit,
    };
    w.identity(w.twist(0), 1.0); // base, eq. 16
    w.row += 6;
    let mut node = 0;
    for e in &leg.elements {
        match e {
            Element::Joint(j) => w.joint(node, j),
            Element::Rigid { from, to } => w.rigid(node, to - from),
            Element::Beam(b) => {
                for k in 0..b.elements.max(1) {
                    w.beam(node + k, &sub_beam(b, k));
                }
                node += b.elements.max(1) - 1;
            }
        }
        node += 1;
    }
    w.identity(w.wrench(n - 1), -1.0); // load, eq. 37
    debug_assert_eq!(w.row + 6, 12 * n);
}

/// The `k`-th of the `b.elements` equal pieces of a posed beam.
fn sub_beam(b: &PosedBeam, k: usize) -> PosedBeam {
    let parts = b.elements.max(1) as f64;
    let step = (b.end - b.start) / parts;
    PosedBeam {
        start: b.start + step * k as f64,
        end: b.start + step * (k as f64 + 1.0),
        beam: b.beam.with_length(b.beam.length / parts),
        elements: 1,
        ..*b
    }
}

struct Writer<'a, S: Sink> {
    sink: &'a mut S,
    nodes: usize,
    row: usize,
    wrench_unit: f64,
}

impl<S: Sink> Writer<'_, S> {
    fn put(&mut self, row: usize, col: usize, value: f64) {
        let scale = if col < 6 * self.nodes {
            self.wrench_unit
        } else {
            1.0
        };
        self.sink.add(row, col, scale * value);
    }
    fn wrench(&self, node: usize) -> usize {
        6 * node
    }
    fn twist(&self, node: usize) -> usize {
        6 * self.nodes + 6 * node
    }
    fn block(&mut self, row: usize, col: usize, m: &Matrix6<f64>) {
        for c in 0..6 {
            for r in 0..6 {
                self.put(row + r, col + c, m[(r, c)]);
            }
        }
    }
    fn identity(&mut self, col: usize, scale: f64) {
        for k in 0..6 {
            self.put(self.row + k, col + k, scale);
        }
    }
    fn row_vector(&mut self, row: usize, col: usize, v: &RowVector6<f64>, scale: f64) {
        for k in 0..6 {
            self.put(row, col + k, scale * v[k]);
        }
    }

    /// Eq. 17 premultiplied by `R₆ᵀ` (each beam's rows in its local frame): the same
    /// equations, but every row keeps the magnitude of its own local stiffness, so the
    /// rounding of a large axial `EA/L` never pollutes the small bending terms.
    fn beam(&mut self, i: usize, b: &PosedBeam) {
        let rt = rotate6(&b.rotation).transpose();
        let [[k11, k12], [k21, k22]] = b.beam.local_blocks();
        let (r, j) = (self.row, i + 1);
        self.block(r, self.wrench(i), &(-rt));
        self.block(r, self.twist(i), &(k11 * rt));
        self.block(r, self.twist(j), &(k12 * rt));
        self.block(r + 6, self.wrench(j), &rt);
        self.block(r + 6, self.twist(i), &(k21 * rt));
        self.block(r + 6, self.twist(j), &(k22 * rt));
        self.row += 12;
    }

    fn rigid(&mut self, i: usize, offset: Vector3<f64>) {
        let d = twist_transport(&offset);
        let (r, j) = (self.row, i + 1);
        self.block(r, self.twist(i), &d);
        self.identity(self.twist(j), -1.0);
        self.row += 6;
        self.identity(self.wrench(i), 1.0);
        self.block(r + 6, self.wrench(j), &(-d.transpose()));
        self.row += 6;
    }

    fn joint(&mut self, i: usize, joint: &Joint) {
        let s = joint.free_twist();
        let lambda = constrained_directions(&s);
        let (r, j) = (self.row, i + 1);
        for (k, l) in lambda.iter().enumerate() {
            self.row_vector(r + k, self.twist(i), l, 1.0);
            self.row_vector(r + k, self.twist(j), l, -1.0);
        }
        self.row += 5;
        let st = s.transpose();
        match joint.stiffness {
            None => {
                for (k, l) in lambda.iter().enumerate() {
                    self.row_vector(r + 5 + k, self.wrench(i), l, 1.0);
                    self.row_vector(r + 5 + k, self.wrench(j), l, -1.0);
                }
                self.row_vector(r + 10, self.wrench(i), &st, 1.0);
                self.row_vector(r + 11, self.wrench(j), &st, 1.0);
            }
            Some(k) => {
                self.identity(self.wrench(i), 1.0);
                self.identity(self.wrench(j), -1.0);
                self.row_vector(r + 11, self.wrench(i), &st, 1.0);
                self.row_vector(r + 11, self.twist(i), &st, -k);
                self.row_vector(r + 11, self.twist(j), &st, k);
            }
        }
        self.row += 7;
    }
}

/// Five unit rows `λʳ` spanning the orthogonal complement of the unit twist `s`, which is
/// `[a; 0]` or `[0; a]`. For a coordinate axis these are the paper's selection matrices
/// (eqs. 27–29, 34–36).
fn constrained_directions(s: &Vector6<f64>) -> [RowVector6<f64>; 5] {
    let prismatic = s.fixed_rows::<3>(0).norm() > 0.5;
    let a = if prismatic {
        s.fixed_rows::<3>(0).into_owned()
    } else {
        s.fixed_rows::<3>(3).into_owned()
    };
    let (u, v) = complete_basis(&a);
    let top = |x: Vector3<f64>| RowVector6::new(x.x, x.y, x.z, 0.0, 0.0, 0.0);
    let bottom = |x: Vector3<f64>| RowVector6::new(0.0, 0.0, 0.0, x.x, x.y, x.z);
    // Of the six unit twists along (u, v, a), keep the five that are not s.
    let third = if prismatic { bottom(a) } else { top(a) };
    let mut rows = [top(u), top(v), third, bottom(u), bottom(v)];
    sort_rows(&mut rows);
    rows
}

/// Orders rows by the position of their largest entry, so that axis-aligned joints give
/// exactly the paper's selection matrices.
fn sort_rows(rows: &mut [RowVector6<f64>; 5]) {
    rows.sort_by_key(|r| r.transpose().iamax());
}

/// Two unit vectors completing the unit `a` to a right-handed orthonormal basis `(u, v, a)`;
/// for `a = ±e_k` they are the other two coordinate axes.
fn complete_basis(a: &Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
    let k = a.iamax();
    let helper = Vector3::ith(if k == 0 { 1 } else { 0 }, 1.0);
    let u = (helper - a * a.dot(&helper)).normalize();
    let v = a.cross(&u);
    (u, v)
}

/// A wrench unit that balances the system of `leg`: the geometric mean of the diagonal
/// stiffnesses of its elastic elements (beam `K₂₂` diagonals and joint stiffnesses).
pub(crate) fn balancing_wrench_unit(leg: &PosedLeg) -> f64 {
    let (mut log_sum, mut count) = (0.0, 0usize);
    for e in &leg.elements {
        match e {
            Element::Joint(Joint {
                stiffness: Some(k), ..
            }) => {
                log_sum += k.ln();
                count += 1;
            }
            Element::Beam(b) => {
                let piece = sub_beam(b, 0).beam;
                for d in piece.local_blocks()[1][1].diagonal().iter() {
                    log_sum += d.ln();
                    count += 1;
                }
            }
            _ => {}
        }
    }
    if count == 0 {
        1.0
    } else {
        (log_sum / count as f64).exp()
    }
}

/// The node points of the split leg (ground to platform), m; mostly for inspection.
pub fn node_points(leg: &PosedLeg) -> Vec<Point3<f64>> {
    let mut pts = vec![leg.elements.first().map_or(Point3::origin(), |e| e.start())];
    for e in &leg.elements {
        match e {
            Element::Beam(b) => {
                for k in 0..b.elements.max(1) {
                    pts.push(sub_beam(b, k).end);
                }
            }
            other => pts.push(other.end()),
        }
    }
    pts
}
