//! MSA with a sparse faer LU of the aggregated system; the symbolic analysis is done once per
//! leg structure ([`Signature`]) and reused across poses.

use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, RwLock};

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::sparse::linalg::lu::{NumericLu, SymbolicLu, factorize_symbolic_lu};
use faer::sparse::{Argsort, Pair, SparseColMat, SymbolicSparseColMat};
use faer::{Conj, Mat, Par};
use nalgebra::Matrix6;

use super::assembly::{Signature, Sink, assemble, balancing_wrench_unit, node_count};
use crate::error::{Error, Result};
use crate::interop::to_matrix6;
use crate::leg::PosedLeg;

/// The pattern of `A` for one leg structure, with its symbolic LU.
struct Structure {
    /// Unique over the process, so per-thread numeric state can tell structures apart.
    id: u64,
    signature: Signature,
    pattern: SymbolicSparseColMat<usize>,
    argsort: Argsort<usize>,
    lu: SymbolicLu<usize>,
}

/// A cache of symbolic sparse LU analyses, one per leg [`Signature`]; shared (cheaply
/// cloned) between threads and copies of a mechanism.
#[derive(Clone, Default)]
pub struct SymbolicCache {
    entries: Arc<RwLock<Vec<Arc<Structure>>>>,
}

impl std::fmt::Debug for SymbolicCache {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let n = self.entries.read().map_or(0, |e| e.len());
        write!(f, "SymbolicCache({n} structures)")
    }
}

impl SymbolicCache {
    /// An empty cache.
    pub fn new() -> Self {
        Self::default()
    }

    /// Number of symbolic analyses held (one per distinct leg structure seen).
    pub fn len(&self) -> usize {
        self.entries.read().map_or(0, |e| e.len())
    }

    /// Whether no analysis has been done yet.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    fn get(&self, signature: &Signature) -> Option<Arc<Structure>> {
        let entries = self.entries.read().ok()?;
        entries.iter().find(|s| &s.signature == signature).cloned()
    }

    fn insert(&self, structure: Structure) -> Arc<Structure> {
        let structure = Arc::new(structure);
        if let Ok(mut entries) = self.entries.write() {
            if let Some(existing) = entries.iter().find(|s| s.signature == structure.signature) {
                return existing.clone();
            }
            entries.push(structure.clone());
        }
        structure
    }
}

/// Splits the full system into the triplets of `A` and dense `B`, `C`, `D`.
struct SplitSink {
    m: usize,
    pairs: Option<Vec<Pair<usize, usize>>>,
    values: Vec<f64>,
    b: Mat<f64>,
    cd: Mat<f64>,
}

impl Sink for SplitSink {
    fn add(&mut self, row: usize, col: usize, value: f64) {
        if row < self.m && col < self.m {
            if let Some(pairs) = &mut self.pairs {
                pairs.push(Pair::new(row, col));
            }
            self.values.push(value);
        } else if row < self.m {
            self.b[(row, col - self.m)] += value;
        } else {
            self.cd[(row - self.m, col)] += value;
        }
    }
}

/// Per-thread scratch of the numeric factorisation, reused across poses so that the
/// per-pose loop does not allocate (and fault in) a fresh buffer each time.
struct Workspace {
    buf: MemBuffer,
    bytes: usize,
    numeric: NumericLu<usize, f64>,
    /// The [`Structure`] `numeric` was last used with.
    structure_id: u64,
}

thread_local! {
    static WORKSPACE: std::cell::RefCell<Workspace> = std::cell::RefCell::new(Workspace {
        buf: MemBuffer::new(faer::dyn_stack::StackReq::empty()),
        bytes: 0,
        numeric: NumericLu::new(),
        structure_id: 0,
    });
}

fn singular(detail: &'static str) -> Error {
    Error::SingularSystem {
        method: "msa-sparse",
        detail,
    }
}

/// `K = D − C A⁻¹ B` of one leg by a sparse LU of `A`, reusing `cache`'s symbolic analysis.
pub(crate) fn leg_stiffness(leg: &PosedLeg, cache: &SymbolicCache) -> Result<Matrix6<f64>> {
    let m = 12 * node_count(leg) - 6;
    let signature = Signature::of(leg);
    let cached = cache.get(&signature);
    let mut sink = SplitSink {
        m,
        // The pattern is only needed to analyse a structure not seen before.
        pairs: cached.is_none().then(Vec::new),
        values: Vec::new(),
        b: Mat::zeros(m, 6),
        cd: Mat::zeros(6, m + 6),
    };
    assemble(leg, &mut sink, balancing_wrench_unit(leg));
    let structure = match cached {
        Some(s) => s,
        None => {
            let pairs = sink.pairs.as_deref().unwrap_or_default();
            let (pattern, argsort) = SymbolicSparseColMat::try_new_from_indices(m, m, pairs)
                .map_err(|_| singular("could not build the sparsity pattern"))?;
            let lu = factorize_symbolic_lu(pattern.as_ref(), Default::default())
                .map_err(|_| singular("symbolic LU failed"))?;
            static NEXT_ID: AtomicU64 = AtomicU64::new(1);
            cache.insert(Structure {
                id: NEXT_ID.fetch_add(1, Ordering::Relaxed),
                signature,
                pattern,
                argsort,
                lu,
            })
        }
    };
    let a =
        SparseColMat::new_from_argsort(structure.pattern.clone(), &structure.argsort, &sink.values)
            .map_err(|_| singular("could not fill the sparse matrix"))?;
    let req = structure
        .lu
        .factorize_numeric_lu_scratch::<f64>(Par::Seq, Default::default())
        .or(structure.lu.solve_in_place_scratch::<f64>(6, Par::Seq));
    let x = WORKSPACE.with_borrow_mut(|work| -> Result<Mat<f64>> {
        let Workspace {
            buf,
            bytes,
            numeric,
            structure_id,
        } = work;
        if *structure_id != structure.id {
            // The numeric factors are tied to one symbolic structure.
            *numeric = NumericLu::new();
            *structure_id = structure.id;
        }
        if *bytes < req.unaligned_bytes_required() {
            *buf = MemBuffer::new(req);
            *bytes = req.unaligned_bytes_required();
        }
        let stack = MemStack::new(buf);
        let lu = structure
            .lu
            .factorize_numeric_lu(numeric, a.as_ref(), Par::Seq, stack, Default::default())
            .map_err(|_| singular("zero pivot in the sparse LU of A"))?;
        let mut x = sink.b.clone();
        lu.solve_in_place_with_conj(Conj::No, x.as_mut(), Par::Seq, stack);
        let (col_ptr, row_idx, val) = (a.symbolic().col_ptr(), a.symbolic().row_idx(), a.val());
        let entries = (0..m).flat_map(|col| {
            (col_ptr[col]..col_ptr[col + 1]).map(move |k| (row_idx[k], col, val[k]))
        });
        let mut r = super::refine::residual(entries, x.as_ref(), sink.b.as_ref());
        lu.solve_in_place_with_conj(Conj::No, r.as_mut(), Par::Seq, stack);
        Ok(x + r)
    })?;
    let c = sink.cd.as_ref().submatrix(0, 0, 6, m);
    let d = sink.cd.as_ref().submatrix(0, m, 6, 6);
    let k = d - c * &x;
    super::finite_or_singular(to_matrix6(k.as_ref()), "msa-sparse")
}
