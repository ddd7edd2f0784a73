//! Out of memory inside the LU solvers of MSA (issue 24, item C3): under an address-space limit
//! (`ulimit -v`) a dense or sparse solve at 30 elements per link aborted the process (SIGABRT:
//! an infallible allocation failed in Rust's global allocator), or the dense path's
//! `Mat::zeros` panicked into an internal error. The solvers now allocate fallibly and return
//! [`Error::OutOfMemory`]; a batch stops at the first row that meets it and returns it, whatever
//! its rows' policy. The allocation under a real limit is tested from Python
//! (`tests/test_issue_out_of_memory.py`); here, the batch's handling and the message.

use std::sync::atomic::{AtomicUsize, Ordering};

use parastiff::batch::{self, Column, RowStatus};
use parastiff::{Error, Method, MsaSolver};

fn out_of_memory() -> Error {
    Error::OutOfMemory {
        method: Some(Method::Msa(MsaSolver::Dense)),
        bytes: Some(415_318_016),
        what: "the dense aggregated system of a leg",
    }
}

/// A row out of memory ends the batch with that error: the other rows are not all evaluated
/// (the chunks stop before their next row), and no status is left to read as a result.
#[test]
fn a_batch_stops_at_the_first_row_out_of_memory() {
    let rows = 100_000;
    let mut values = vec![0.0; rows];
    let mut status = vec![0u8; rows];
    let evaluated = AtomicUsize::new(0);
    let result = batch::run(
        rows,
        &mut [Column::new(&mut values, 1)],
        &mut status,
        &mut || false,
        |i, _, out| {
            evaluated.fetch_add(1, Ordering::Relaxed);
            if i == 130 {
                return Err(out_of_memory());
            }
            out.column(0)[0] = i as f64;
            Ok(())
        },
    );
    assert_eq!(result, Err(out_of_memory()));
    let evaluated = evaluated.into_inner();
    assert!(evaluated < rows / 2, "{evaluated} rows evaluated");
}

/// Other failures stay the rows' own: a batch whose rows fail otherwise finishes.
#[test]
fn other_row_errors_do_not_stop_a_batch() {
    let rows = 1000;
    let mut values = vec![0.0; rows];
    let mut status = vec![0u8; rows];
    let outcome = batch::run(
        rows,
        &mut [Column::new(&mut values, 1)],
        &mut status,
        &mut || false,
        |_, _, _| Err(Error::Internal { detail: "x" }),
    )
    .unwrap();
    assert!(matches!(outcome, batch::Outcome::Finished(s) if s.failed == rows));
}

/// The message names the method, the size and its use, and what to do; as a row's error its
/// status would be `failed` (a computation that failed at a regular pose).
#[test]
fn the_message_names_the_bytes_and_the_way_out() {
    let e = out_of_memory();
    assert_eq!(
        e.to_string(),
        "out of memory: msa-dense could not allocate 415.3 MB for the dense aggregated system \
         of a leg (415318016 bytes); free memory, or use the sparse or chain solver \
         (solver=\"chain\" needs no matrix)"
    );
    assert_eq!(RowStatus::of(&e), RowStatus::Failed);
    let e = Error::OutOfMemory {
        method: Some(Method::Msa(MsaSolver::Sparse)),
        bytes: None,
        what: "the numeric sparse LU of A",
    };
    assert_eq!(
        e.to_string(),
        "out of memory: msa-sparse could not allocate the memory for the numeric sparse LU of \
         A; free memory, or use the chain solver (solver=\"chain\" needs no matrix)"
    );
    let e = Error::OutOfMemory {
        method: None,
        bytes: Some(1_700_000_000),
        what: "the chunks of a batch",
    };
    assert_eq!(
        e.to_string(),
        "out of memory: could not allocate 1.7 GB for the chunks of a batch (1700000000 bytes); \
         free memory, or ask for fewer points"
    );
}
