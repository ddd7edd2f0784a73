//! The parallel evaluation of a batch: rows in chunks of [`CHUNK_ROWS`], chunks in groups
//! sized to take about [`GROUP_TARGET`], with `cancel` asked between groups.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Mutex, PoisonError};
use std::time::{Duration, Instant};

use rayon::prelude::*;

use super::{Outcome, RowStatus, Summary};
use crate::error::{Error, Result};
use crate::structure::leg::PosedLeg;

/// Rows per parallel work item.
pub const CHUNK_ROWS: usize = 64;

/// The wall time one group of chunks aims at: the longest wait before `cancel` is asked.
pub const GROUP_TARGET: Duration = Duration::from_millis(50);

/// One output of a batch: `rows × width` values, row-major.
#[derive(Debug)]
pub struct Column<'a> {
    data: &'a mut [f64],
    width: usize,
}

impl<'a> Column<'a> {
    /// A column of rows of `width` values over `data`.
    pub fn new(data: &'a mut [f64], width: usize) -> Self {
        Column { data, width }
    }
}

/// The output rows of one batch row, one slice per column, as given to the row function.
pub struct RowOut<'c, 'a> {
    parts: &'c mut [(&'a mut [f64], usize)],
    row: usize,
}

impl RowOut<'_, '_> {
    /// Column `k`'s values of this row (length its width).
    ///
    /// # Panics
    /// If `k` is not a column of the batch.
    pub fn column(&mut self, k: usize) -> &mut [f64] {
        let (data, width) = &mut self.parts[k];
        &mut data[self.row * *width..(self.row + 1) * *width]
    }

    fn fill_nan(&mut self) {
        for k in 0..self.parts.len() {
            self.column(k).fill(f64::NAN);
        }
    }
}

/// A chunk of consecutive rows with its parts of every column and its own failure record.
struct Chunk<'a> {
    start: usize,
    status: &'a mut [u8],
    parts: Vec<(&'a mut [f64], usize)>,
    failed: usize,
    first_error: Option<(usize, Error)>,
}

/// What stops a batch: the first [`Error::OutOfMemory`] of a row, and its flag, which every
/// chunk asks before its next row.
#[derive(Default)]
struct Stop {
    flag: AtomicBool,
    error: Mutex<Option<Error>>,
}

impl Chunk<'_> {
    /// Evaluates the chunk's rows in order; stops before the next row once `stop` is set, and
    /// sets it (keeping the first error) when a row runs out of memory.
    fn evaluate<S, F>(&mut self, scratch: &mut S, row: &F, stop: &Stop)
    where
        F: Fn(usize, &mut S, &mut RowOut<'_, '_>) -> Result<()>,
    {
        for r in 0..self.status.len() {
            if stop.flag.load(Ordering::Relaxed) {
                return;
            }
            let mut out = RowOut {
                parts: &mut self.parts,
                row: r,
            };
            match row(self.start + r, scratch, &mut out) {
                Ok(()) => self.status[r] = RowStatus::Ok as u8,
                Err(e @ Error::OutOfMemory { .. }) => {
                    out.fill_nan();
                    let mut first = stop.error.lock().unwrap_or_else(PoisonError::into_inner);
                    first.get_or_insert(e);
                    stop.flag.store(true, Ordering::Relaxed);
                    return;
                }
                Err(e) => {
                    out.fill_nan();
                    self.status[r] = RowStatus::of(&e) as u8;
                    self.failed += 1;
                    self.first_error.get_or_insert((self.start + r, e));
                }
            }
        }
    }
}

/// A buffer whose length does not fit the batch.
pub(super) fn wrong_buffer(name: &'static str, len: usize) -> Error {
    Error::InvalidParameter {
        name,
        value: len as f64,
        reason: "buffer length must be the number of rows times the row width",
    }
}

/// Room for `additional` more elements in `v` (of the chunks of a batch), or
/// [`Error::OutOfMemory`].
fn reserve<T>(v: &mut Vec<T>, additional: usize) -> Result<()> {
    v.try_reserve_exact(additional)
        .map_err(|_| Error::OutOfMemory {
            method: None,
            bytes: Some(additional.saturating_mul(size_of::<T>())),
            what: "the chunks of a batch",
        })
}

/// Splits the buffers into chunks of [`CHUNK_ROWS`] rows.
fn chunks<'a>(
    rows: usize,
    columns: &'a mut [Column<'_>],
    status: &'a mut [u8],
) -> Result<Vec<Chunk<'a>>> {
    if status.len() != rows {
        return Err(wrong_buffer("status", status.len()));
    }
    let mut splits = Vec::with_capacity(columns.len());
    for c in columns.iter_mut() {
        if c.width == 0 || Some(c.data.len()) != rows.checked_mul(c.width) {
            return Err(wrong_buffer("output", c.data.len()));
        }
        splits.push((c.data.chunks_mut(CHUNK_ROWS * c.width), c.width));
    }
    // A chunk's record and its parts of the columns: a few bytes per row, small next to the
    // outputs (8 per value), but allocated fallibly like them.
    let mut out = Vec::new();
    reserve(&mut out, rows.div_ceil(CHUNK_ROWS))?;
    for (i, st) in status.chunks_mut(CHUNK_ROWS).enumerate() {
        let mut parts = Vec::new();
        reserve(&mut parts, splits.len())?;
        parts.extend(
            splits
                .iter_mut()
                .filter_map(|(it, w)| it.next().map(|d| (d, *w))),
        );
        out.push(Chunk {
            start: i * CHUNK_ROWS,
            status: st,
            parts,
            failed: 0,
            first_error: None,
        });
    }
    Ok(out)
}

/// Evaluates `row(i, scratch, out)` for every row `i < rows`, in parallel, writing each
/// row's values into `out.column(k)` and its [`RowStatus`] into `status[i]`.
///
/// The machinery under every quantity of [`crate::evaluation::batch`]; use it for per-row work of a
/// specific mechanism (e.g. its inverse kinematics). `scratch` is a per-thread leg buffer. Errors
/// if a buffer's length is not `rows × width` (`status`: `rows`), and with the
/// [`Error::OutOfMemory`] of a row: memory is not a property of the row, so the batch stops
/// there (the other chunks before their next row) and its buffers must be discarded, as after
/// a cancel.
pub fn run<F>(
    rows: usize,
    columns: &mut [Column<'_>],
    status: &mut [u8],
    cancel: &mut dyn FnMut() -> bool,
    row: F,
) -> Result<Outcome>
where
    F: Fn(usize, &mut Vec<PosedLeg>, &mut RowOut<'_, '_>) -> Result<()> + Sync,
{
    run_with(rows, columns, status, cancel, Vec::new, row)
}

/// [`run`] with a per-thread scratch of any type, made by `scratch` (rows are visited in
/// increasing order within each chunk of [`CHUNK_ROWS`], chunks are aligned on multiples of
/// it, and a scratch is used by one chunk at a time).
///
/// Each thread of the pool keeps one scratch for the whole batch, across chunks and groups,
/// so that its buffers are allocated once per batch, not once per piece rayon splits a group
/// into; chunks are still taken by whichever thread is free (work stealing). A chunk whose
/// thread's scratch is unavailable (busy with another chunk this thread took while waiting
/// inside a row, or poisoned by a panic) gets a fresh one.
pub(crate) fn run_with<S, F>(
    rows: usize,
    columns: &mut [Column<'_>],
    status: &mut [u8],
    cancel: &mut dyn FnMut() -> bool,
    scratch: fn() -> S,
    row: F,
) -> Result<Outcome>
where
    S: Send,
    F: Fn(usize, &mut S, &mut RowOut<'_, '_>) -> Result<()> + Sync,
{
    let mut chunks = chunks(rows, columns, status)?;
    let mut group = rayon::current_num_threads().max(1);
    // One per pool thread and one for the calling thread, which runs a group alone when rayon
    // does not split it (e.g. one chunk). Made empty (a `Block` or a `Vec` allocates on first
    // use), so the unused ones cost nothing.
    let threads = group;
    let slots: Vec<Slot<S>> = (0..=threads).map(|_| Slot(Mutex::new(scratch()))).collect();
    let stop = Stop::default();
    let mut at = 0;
    while at < chunks.len() {
        if cancel() {
            return Ok(Outcome::Cancelled);
        }
        let end = chunks.len().min(at + group);
        let started = Instant::now();
        chunks[at..end].par_iter_mut().for_each(|c| {
            // `try_lock`: a row that waits inside rayon (e.g. a parallel solver) may have this
            // thread take another chunk, which must not wait for the first's scratch.
            let t = rayon::current_thread_index().filter(|&t| t < threads);
            let slot = slots[t.unwrap_or(threads)].0.try_lock().ok();
            match slot {
                Some(mut s) => c.evaluate(&mut *s, &row, &stop),
                None => c.evaluate(&mut scratch(), &row, &stop),
            }
        });
        if stop.flag.load(Ordering::Relaxed)
            && let Some(e) = stop
                .error
                .lock()
                .unwrap_or_else(PoisonError::into_inner)
                .take()
        {
            return Err(e);
        }
        group = next_group(group, started.elapsed());
        at = end;
    }
    let mut summary = Summary {
        failed: 0,
        first_error: None,
    };
    for c in chunks {
        summary.failed += c.failed;
        if summary.first_error.is_none() {
            summary.first_error = c.first_error;
        }
    }
    Ok(Outcome::Finished(summary))
}

/// One thread's scratch, alone on its cache lines. Adjacent in a `Vec`, two threads' slots
/// would share a line (a `Block` and its lock are under 128 bytes), which every chunk's lock
/// and every block's refill would pass between their cores (false sharing). 128 bytes: the
/// cores of x86 and Apple chips fetch lines in adjacent pairs.
#[repr(align(128))]
struct Slot<S>(Mutex<S>);

/// Grows a quick group as far as its pace keeps the next one under [`GROUP_TARGET`] (×2, ×4
/// or ×8), halves a slow one, so a group takes about [`GROUP_TARGET`].
///
/// Every group ends at a barrier (the last chunk's thread works while the other waits, and a
/// caller outside the pool sleeps and wakes between groups), so the groups of a batch should
/// be few: from one chunk per thread, doubling gives a 10⁵-row batch on two threads some ten
/// groups, growing ×8 four to six (`map_rate` counts them).
/// At most ×8, because a quick group may be one of rows that failed at once and say little
/// of the pace of the rest.
fn next_group(group: usize, took: Duration) -> usize {
    if took > GROUP_TARGET * 2 {
        return (group / 2).max(1);
    }
    let (mut next, mut pace) = (group, took);
    for _ in 0..3 {
        pace *= 2;
        if pace >= GROUP_TARGET {
            break;
        }
        next = next.saturating_mul(2);
    }
    next
}

#[cfg(test)]
mod tests {
    //! The group sizes: grown at the pace of the last group, never past the target.
    use std::time::Duration;

    use super::{GROUP_TARGET, next_group};

    /// A group as quick as nothing grows ×8 (no more); one that took a third of the target
    /// doubles (four times as many rows would overshoot it); a group within a factor two of
    /// the target stays; a slow one halves, down to one chunk.
    #[test]
    fn a_group_grows_at_most_eightfold_and_never_past_the_target() {
        assert_eq!(next_group(3, Duration::ZERO), 24);
        assert_eq!(next_group(3, GROUP_TARGET / 9), 24);
        assert_eq!(next_group(3, GROUP_TARGET / 7), 12);
        assert_eq!(next_group(3, GROUP_TARGET / 3), 6);
        assert_eq!(next_group(3, GROUP_TARGET * 3 / 4), 3);
        assert_eq!(next_group(3, GROUP_TARGET * 2), 3);
        assert_eq!(next_group(3, GROUP_TARGET * 3), 1);
        assert_eq!(next_group(1, GROUP_TARGET * 3), 1);
        assert_eq!(next_group(usize::MAX / 2, Duration::ZERO), usize::MAX);
    }
}
