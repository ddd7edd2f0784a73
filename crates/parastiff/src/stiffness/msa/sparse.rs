//! MSA with a sparse faer LU of the aggregated system; the symbolic analysis is done once per
//! leg structure ([`Signature`]) and reused across poses.

use crate::method::{Method, MsaSolver};
use std::collections::HashMap;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, LazyLock, RwLock};

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::sparse::linalg::LuError;
use faer::sparse::linalg::lu::{NumericLu, SymbolicLu, factorize_symbolic_lu};
use faer::sparse::{Argsort, CreationError, FaerError, Pair, SparseColMat, SymbolicSparseColMat};
use faer::{Conj, Mat, Par};
use nalgebra::Matrix6;

use super::assembly::{Signature, Sink, assemble, balancing_wrench_unit, node_count};
use crate::error::{Error, Result};
use crate::numeric::interop::to_matrix6;
use crate::numeric::memory;
use crate::structure::leg::PosedLeg;

/// The pattern of `A` for one leg structure, with its symbolic LU.
struct Structure {
    /// Unique over the process, so per-thread numeric state can tell structures apart.
    id: u64,
    /// How many times this structure was analysed (1: the cache is what reuses it).
    analyses: usize,
    /// How many entries of `A` its assembly writes (the length of `argsort`'s input).
    entries: usize,
    pattern: SymbolicSparseColMat<usize>,
    argsort: Argsort<usize>,
    lu: SymbolicLu<usize>,
}

/// The process-wide cache of symbolic analyses, one per leg [`Signature`]: solver data, kept
/// apart from the mechanisms (pinocchio's model/data split), shared by every thread.
static CACHE: LazyLock<RwLock<HashMap<Signature, Arc<Structure>>>> =
    LazyLock::new(|| RwLock::new(HashMap::new()));

/// Number of symbolic analyses held by the process-wide cache (one per distinct leg
/// structure solved so far).
pub(crate) fn cached_structures() -> usize {
    CACHE.read().map_or(0, |c| c.len())
}

fn cached(signature: &Signature) -> Option<Arc<Structure>> {
    CACHE.read().ok()?.get(signature).cloned()
}

/// Number of symbolic analyses done for `signature` (0 or 1 while the cache works).
pub(crate) fn analyses_of(signature: &Signature) -> usize {
    CACHE
        .read()
        .ok()
        .and_then(|c| c.get(signature).map(|s| s.analyses))
        .unwrap_or(0)
}

/// The symbolic analysis of a structure not seen before, done under the cache's write lock
/// (so concurrent first uses of one structure analyse it once) and cached.
fn analyse(signature: Signature, m: usize, pairs: &[Pair<usize, usize>]) -> Result<Arc<Structure>> {
    let mut cache = CACHE
        .write()
        .map_err(|_| singular("the symbolic cache is poisoned"))?;
    if let Some(s) = cache.get(&signature) {
        return Ok(s.clone());
    }
    let (pattern, argsort) =
        SymbolicSparseColMat::try_new_from_indices(m, m, pairs).map_err(|e| match e {
            CreationError::Generic(FaerError::OutOfMemory) => {
                purpose("the sparsity pattern of A").failed_inside()
            }
            _ => singular("could not build the sparsity pattern"),
        })?;
    let lu = factorize_symbolic_lu(pattern.as_ref(), Default::default()).map_err(|e| match e {
        FaerError::OutOfMemory => purpose("the symbolic sparse LU of A").failed_inside(),
        _ => singular("symbolic LU failed"),
    })?;
    static NEXT_ID: AtomicU64 = AtomicU64::new(1);
    let structure = Arc::new(Structure {
        id: NEXT_ID.fetch_add(1, Ordering::Relaxed),
        analyses: 1,
        entries: pairs.len(),
        pattern,
        argsort,
        lu,
    });
    cache.insert(signature, structure.clone());
    Ok(structure)
}

/// Splits the full system into the triplets of `A` and dense `B`, `C`, `D`. The triplets'
/// lists grow fallibly: the first allocation that fails is kept in `failed` (and nothing more
/// is recorded), for the solve to return after the assembly.
struct SplitSink {
    m: usize,
    pairs: Option<Vec<Pair<usize, usize>>>,
    values: Vec<f64>,
    b: Mat<f64>,
    cd: Mat<f64>,
    failed: Option<Error>,
}

impl SplitSink {
    /// Room for one more element in `v` (doubling, as `push` grows), or `false` with the error
    /// kept.
    fn room<T>(v: &mut Vec<T>, failed: &mut Option<Error>, what: &'static str) -> bool {
        if failed.is_some() {
            return false;
        }
        if v.len() < v.capacity() {
            return true;
        }
        match memory::reserve(v, v.len().max(64), purpose(what)) {
            Ok(()) => true,
            Err(e) => {
                *failed = Some(e);
                false
            }
        }
    }
}

impl Sink for SplitSink {
    fn add(&mut self, row: usize, col: usize, value: f64) {
        if row < self.m && col < self.m {
            if let Some(pairs) = &mut self.pairs {
                if !Self::room(pairs, &mut self.failed, "the pattern of A") {
                    return;
                }
                pairs.push(Pair::new(row, col));
            }
            if Self::room(&mut self.values, &mut self.failed, "the entries of A") {
                self.values.push(value);
            }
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
        method: Some(METHOD),
        detail,
    }
}

/// The method this solver runs as.
const METHOD: Method = Method::Msa(MsaSolver::Sparse);

/// An allocation of this solver for `what`.
fn purpose(what: &'static str) -> memory::Purpose {
    memory::Purpose {
        method: METHOD,
        what,
    }
}

/// A copy of `pattern`, allocated fallibly (`SparseColMat::new_from_argsort` takes one by
/// value).
fn copy_pattern(pattern: &SymbolicSparseColMat<usize>) -> Result<SymbolicSparseColMat<usize>> {
    let what = purpose("the copy of the sparsity pattern of A");
    let mut col_ptr = memory::with_capacity(pattern.col_ptr().len(), what)?;
    col_ptr.extend_from_slice(pattern.col_ptr());
    let mut row_idx = memory::with_capacity(pattern.row_idx().len(), what)?;
    row_idx.extend_from_slice(pattern.row_idx());
    let nnz = pattern
        .col_nnz()
        .map(|n| -> Result<Vec<usize>> {
            let mut v = memory::with_capacity(n.len(), what)?;
            v.extend_from_slice(n);
            Ok(v)
        })
        .transpose()?;
    Ok(SymbolicSparseColMat::new_checked(
        pattern.nrows(),
        pattern.ncols(),
        col_ptr,
        nnz,
        row_idx,
    ))
}

/// `K = D − C A⁻¹ B` of one leg by a sparse LU of `A`, reusing the cached symbolic analysis
/// of its structure. Every buffer that grows with the system is allocated fallibly
/// ([`memory`]), or by faer's fallible sparse factorisations: a failure is an
/// [`Error::OutOfMemory`], not an abort.
pub(crate) fn leg_stiffness(leg: &PosedLeg) -> Result<Matrix6<f64>> {
    let m = 12 * node_count(leg) - 6;
    let signature = Signature::of(leg);
    let cached = cached(&signature);
    let mut sink = SplitSink {
        m,
        // The pattern is only needed to analyse a structure not seen before.
        pairs: cached.is_none().then(Vec::new),
        // As many entries as the structure's analysis counted (its assembly is the same).
        values: match &cached {
            Some(s) => memory::with_capacity(s.entries, purpose("the entries of A"))?,
            None => Vec::new(),
        },
        b: memory::zeros(m, 6, purpose("the right-hand sides B"))?,
        cd: memory::zeros(6, m + 6, purpose("the blocks C and D"))?,
        failed: None,
    };
    assemble(leg, &mut sink, balancing_wrench_unit(leg));
    if let Some(e) = sink.failed.take() {
        return Err(e);
    }
    let structure = match cached {
        Some(s) => s,
        None => analyse(signature, m, sink.pairs.as_deref().unwrap_or_default())?,
    };
    // The pattern is no longer needed: its memory goes back before the factorisation.
    sink.pairs = None;
    let a = SparseColMat::new_from_argsort(
        copy_pattern(&structure.pattern)?,
        &structure.argsort,
        &sink.values,
    )
    .map_err(|e| match e {
        FaerError::OutOfMemory => purpose("the sparse matrix A").failed(
            structure
                .pattern
                .row_idx()
                .len()
                .saturating_mul(size_of::<f64>()),
        ),
        _ => singular("could not fill the sparse matrix"),
    })?;
    drop(std::mem::take(&mut sink.values));
    let req = structure
        .lu
        .factorize_numeric_lu_scratch::<f64>(Par::Seq, Default::default())
        .or(structure.lu.solve_in_place_scratch::<f64>(6, Par::Seq));
    memory::reserve_matmul_workspace(purpose("the workspace of the matrix-product kernels"))?;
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
            // The old buffer goes first: both at once may not fit.
            *buf = MemBuffer::new(faer::dyn_stack::StackReq::empty());
            *bytes = 0;
            *buf = memory::buffer(req, purpose("the scratch of the sparse LU"))?;
            *bytes = req.unaligned_bytes_required();
        }
        let stack = MemStack::new(buf);
        let lu = structure
            .lu
            .factorize_numeric_lu(numeric, a.as_ref(), Par::Seq, stack, Default::default())
            .map_err(|e| match e {
                LuError::Generic(FaerError::OutOfMemory) => {
                    // Factors half grown are of no use to the next solve.
                    *structure_id = 0;
                    purpose("the numeric sparse LU of A").failed_inside()
                }
                _ => singular("zero pivot in the sparse LU of A"),
            })?;
        let mut x = memory::copy(sink.b.as_ref(), purpose("the right-hand sides B"))?;
        lu.solve_in_place_with_conj(Conj::No, x.as_mut(), Par::Seq, stack);
        let (col_ptr, row_idx, val) = (a.symbolic().col_ptr(), a.symbolic().row_idx(), a.val());
        let entries = (0..m).flat_map(|col| {
            (col_ptr[col]..col_ptr[col + 1]).map(move |k| (row_idx[k], col, val[k]))
        });
        let mut r = super::refine::residual(entries, x.as_ref(), sink.b.as_ref(), METHOD)?;
        lu.solve_in_place_with_conj(Conj::No, r.as_mut(), Par::Seq, stack);
        x += &r;
        Ok(x)
    })?;
    let c = sink.cd.as_ref().submatrix(0, 0, 6, m);
    let d = sink.cd.as_ref().submatrix(0, m, 6, 6);
    let k = d - c * &x;
    super::finite_or_singular(to_matrix6(k.as_ref()), METHOD)
}
