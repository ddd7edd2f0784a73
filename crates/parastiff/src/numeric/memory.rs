//! Fallible allocation of the large buffers of the LU solvers: an allocation that fails is an
//! [`Error::OutOfMemory`], never an abort of the process.
//!
//! Rust's global allocator aborts the process when an infallible allocation (`Vec::push`,
//! `vec![..]`, `MemBuffer::new`) fails, and faer's `Mat::zeros` and `to_owned` panic (which the
//! Python bindings reported as an internal error). Every buffer whose size grows with the
//! system (matrices, factors, scratch, entry lists) is therefore allocated here, through the
//! fallible APIs (`Vec::try_reserve_exact`, `Mat::try_reserve`, `MemBuffer::try_new`), with the
//! same layout as the infallible ones (so the same bits).
//!
//! One allocation of faer is out of reach: the first matrix product of a thread above faer's
//! small-product threshold allocates that thread's packing workspace of the product kernels
//! (twice the last-level cache, 32 MB on a 16 MB L3) infallibly and keeps it for the thread's
//! life. [`reserve_matmul_workspace`] makes that first product on purpose, once per thread and
//! one thread at a time, right after a fallible allocation of at least that size succeeded and
//! was freed. That leaves a window (another thread's allocation between the two), narrow next
//! to a solve. The infallible allocations left in a solve are small: 6×6 products, the leg's
//! signature (a number per element), and those of faer's sparse factorisations that it makes
//! with `Vec::push` (their large buffers it reserves fallibly).

use std::cell::Cell;
use std::sync::{Mutex, OnceLock, PoisonError};

use faer::dyn_stack::{MemBuffer, StackReq};
use faer::{Mat, MatRef};

use crate::error::{Error, Result};
use crate::method::Method;

/// What an allocation is for, named in its [`Error::OutOfMemory`].
#[derive(Debug, Clone, Copy)]
pub(crate) struct Purpose {
    /// The method whose solve asks for the memory.
    pub(crate) method: Method,
    /// What the memory is for.
    pub(crate) what: &'static str,
}

impl Purpose {
    /// The error of a failed allocation of `bytes` for this purpose.
    pub(crate) fn failed(self, bytes: usize) -> Error {
        Error::OutOfMemory {
            method: Some(self.method),
            bytes: Some(bytes),
            what: self.what,
        }
    }

    /// The error of an allocation of faer's own for this purpose, of a size it does not
    /// report.
    pub(crate) fn failed_inside(self) -> Error {
        Error::OutOfMemory {
            method: Some(self.method),
            bytes: None,
            what: self.what,
        }
    }
}

/// `bytes` more room in `v` (for `additional` more elements), or the error of `purpose`.
pub(crate) fn reserve<T>(v: &mut Vec<T>, additional: usize, purpose: Purpose) -> Result<()> {
    v.try_reserve_exact(additional).map_err(|_| {
        let len = v.len().saturating_add(additional);
        purpose.failed(len.saturating_mul(size_of::<T>()))
    })
}

/// `vec![value; len]`, allocated fallibly.
pub(crate) fn filled<T: Clone>(len: usize, value: T, purpose: Purpose) -> Result<Vec<T>> {
    let mut v = Vec::new();
    reserve(&mut v, len, purpose)?;
    v.resize(len, value);
    Ok(v)
}

/// An empty `Vec` with room for `len` elements, allocated fallibly.
pub(crate) fn with_capacity<T>(len: usize, purpose: Purpose) -> Result<Vec<T>> {
    let mut v = Vec::new();
    reserve(&mut v, len, purpose)?;
    Ok(v)
}

/// `Mat::zeros(nrows, ncols)`, allocated fallibly (the same column stride).
pub(crate) fn zeros(nrows: usize, ncols: usize, purpose: Purpose) -> Result<Mat<f64>> {
    let mut m = Mat::new();
    m.try_reserve(nrows, ncols).map_err(|e| {
        purpose.failed(match e {
            faer::TryReserveError::AllocError { layout } => layout.size(),
            faer::TryReserveError::CapacityOverflow => usize::MAX,
        })
    })?;
    // Within the capacity just reserved: no allocation.
    m.resize_with(nrows, ncols, |_, _| 0.0);
    Ok(m)
}

/// `src.to_owned()`, allocated fallibly (the same column stride).
pub(crate) fn copy(src: MatRef<'_, f64>, purpose: Purpose) -> Result<Mat<f64>> {
    let mut m = zeros(src.nrows(), src.ncols(), purpose)?;
    m.copy_from(src);
    Ok(m)
}

/// `MemBuffer::new(req)`, allocated fallibly.
pub(crate) fn buffer(req: StackReq, purpose: Purpose) -> Result<MemBuffer> {
    MemBuffer::try_new(req).map_err(|_| purpose.failed(req.unaligned_bytes_required()))
}

thread_local! {
    /// Whether this thread has made its first large matrix product (its product kernels'
    /// workspace is allocated).
    static MATMUL_READY: Cell<bool> = const { Cell::new(false) };
}

/// Makes sure this thread's workspace of faer's matrix-product kernels is allocated, or
/// returns the error of `purpose` if room for it cannot be had (see the module docs). Cheap
/// after the first call on a thread.
pub(crate) fn reserve_matmul_workspace(purpose: Purpose) -> Result<()> {
    if MATMUL_READY.get() {
        return Ok(());
    }
    let bytes = matmul_workspace_bytes();
    // One thread at a time: two threads that both found room and gave it back would then
    // both allocate their workspace in the room of one.
    static ONE_AT_A_TIME: Mutex<()> = Mutex::new(());
    let _turn = ONE_AT_A_TIME.lock().unwrap_or_else(PoisonError::into_inner);
    // Room for the workspace, asked fallibly and given back at once: the kernels' own
    // allocation of it, right after, finds that room.
    drop(with_capacity::<u8>(bytes, purpose)?);
    // A product above faer's nano-kernel threshold (16³ multiply-adds) goes through the
    // kernels whose workspace is per thread, and allocates it.
    let a = Mat::<f64>::zeros(17, 17);
    std::hint::black_box(&a * &a);
    MATMUL_READY.set(true);
    Ok(())
}

/// An upper bound of the bytes of one thread's workspace of faer's product kernels: twice the
/// last-level cache as those kernels size it (every L3 of the machine summed, at least four
/// times the largest L2 and 2 MiB), with a quarter more as a margin; 64 MiB where the caches
/// cannot be read (not Linux).
fn matmul_workspace_bytes() -> usize {
    static BYTES: OnceLock<usize> = OnceLock::new();
    *BYTES.get_or_init(|| {
        let (l2, l3) = cache_sizes().unwrap_or((0, 32 << 20));
        let last = l3.max(4 * l2.max(256 << 10)).max(2 << 20);
        let bytes = 2 * last;
        bytes + bytes / 4
    })
}

/// The largest L2 (bytes) and the sum of the distinct L3 caches of the machine, from
/// `/sys/devices/system/cpu/cpu*/cache/index*` (Linux).
fn cache_sizes() -> Option<(usize, usize)> {
    let mut l2 = 0;
    let mut l3 = std::collections::HashMap::new();
    for cpu in std::fs::read_dir("/sys/devices/system/cpu").ok()?.flatten() {
        let name = cpu.file_name();
        let name = name.to_string_lossy();
        if name
            .strip_prefix("cpu")
            .is_none_or(|n| n.parse::<usize>().is_err())
        {
            continue;
        }
        let Ok(indices) = std::fs::read_dir(cpu.path().join("cache")) else {
            continue;
        };
        for index in indices.flatten() {
            let read = |key: &str| {
                std::fs::read_to_string(index.path().join(key))
                    .map(|s| s.trim().to_owned())
                    .unwrap_or_default()
            };
            if !matches!(read("type").as_str(), "Data" | "Unified") {
                continue;
            }
            let Some(size) = cache_bytes(&read("size")) else {
                continue;
            };
            match read("level").as_str() {
                "2" => l2 = l2.max(size),
                "3" => {
                    l3.insert(read("shared_cpu_list"), size);
                }
                _ => {}
            }
        }
    }
    (l2 > 0 || !l3.is_empty()).then(|| (l2, l3.values().sum()))
}

/// A cache size of sysfs (`"16384K"`, `"32M"`, `"1G"` or bytes) in bytes.
fn cache_bytes(text: &str) -> Option<usize> {
    let (digits, unit) = match text.as_bytes().last()? {
        b'K' => (&text[..text.len() - 1], 1 << 10),
        b'M' => (&text[..text.len() - 1], 1 << 20),
        b'G' => (&text[..text.len() - 1], 1 << 30),
        _ => (text, 1),
    };
    digits.parse::<usize>().ok()?.checked_mul(unit)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::method::MsaSolver;

    const PURPOSE: Purpose = Purpose {
        method: Method::Msa(MsaSolver::Dense),
        what: "a test",
    };

    /// An allocation no machine can grant (1e15 bytes, more than the 2⁴⁷ bytes of a user
    /// address space on x86-64) is an `OutOfMemory` naming the bytes, not an abort.
    #[test]
    fn an_absurd_allocation_is_out_of_memory() {
        let n = 1_000_000_000_000_000usize;
        let e = with_capacity::<u8>(n, PURPOSE).unwrap_err();
        assert_eq!(
            e,
            Error::OutOfMemory {
                method: Some(PURPOSE.method),
                bytes: Some(n),
                what: "a test"
            }
        );
        let text = e.to_string();
        let want = "out of memory: msa-dense could not allocate 1.0 PB for a test \
                    (1000000000000000 bytes); free memory, or use the sparse or chain solver";
        assert!(text.starts_with(want), "{text}");
        // 1.1e7 × 1.1e7 doubles: ~1e15 bytes.
        let e = zeros(11_000_000, 11_000_000, PURPOSE).unwrap_err();
        assert!(
            matches!(e, Error::OutOfMemory { bytes, .. } if bytes >= Some(968_000_000_000_000)),
            "{e:?}"
        );
        let e = filled(n / 8, 0.0f64, PURPOSE).unwrap_err();
        assert!(
            matches!(e, Error::OutOfMemory { bytes, .. } if bytes == Some(n)),
            "{e:?}"
        );
        let Err(e) = buffer(StackReq::new::<u8>(n), PURPOSE) else {
            panic!("a 1e15-byte buffer was allocated")
        };
        assert!(
            matches!(e, Error::OutOfMemory { bytes, .. } if bytes >= Some(n)),
            "{e:?}"
        );
    }

    /// The fallible matrices are faer's: the same values and the same column stride (the
    /// kernels' blocking, hence the bits, depend on it).
    #[test]
    fn fallible_matrices_are_laid_out_as_faers() {
        for (r, c) in [(0, 0), (1, 1), (7, 3), (102, 102), (804, 6)] {
            let ours = zeros(r, c, PURPOSE).unwrap();
            let theirs = Mat::<f64>::zeros(r, c);
            assert_eq!(ours, theirs);
            assert_eq!(ours.col_stride(), theirs.col_stride(), "{r}×{c}");
            let src = Mat::from_fn(r, c, |i, j| (i * 31 + j) as f64);
            let ours = copy(src.as_ref(), PURPOSE).unwrap();
            let theirs = src.as_ref().to_owned();
            assert_eq!(ours, theirs);
            assert_eq!(ours.col_stride(), theirs.col_stride(), "{r}×{c}");
        }
    }

    #[test]
    fn cache_sizes_parse() {
        assert_eq!(cache_bytes("16384K"), Some(16 << 20));
        assert_eq!(cache_bytes("32M"), Some(32 << 20));
        assert_eq!(cache_bytes("1G"), Some(1 << 30));
        assert_eq!(cache_bytes("512"), Some(512));
        assert_eq!(cache_bytes(""), None);
        assert_eq!(cache_bytes("xK"), None);
        assert!(matmul_workspace_bytes() >= 2 * (2 << 20));
        reserve_matmul_workspace(PURPOSE).unwrap();
        assert!(MATMUL_READY.get());
    }
}
