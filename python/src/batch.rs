//! A computation on every row of a joint array: read where numpy holds it, written straight
//! into the new result array, without the GIL and split over threads when the batch is long.

use crate::arm::error;
use crate::ops::RowResult;
use numpy::{PyArrayDyn, PyArrayMethods, PyReadonlyArrayDyn, PyUntypedArrayMethods};
use pyo3::prelude::*;

/// Batches longer than this run with the GIL released (a shorter call would spend more on
/// releasing and taking it back than it saves).
const DETACH_ABOVE: usize = 64;

/// Rows a thread gets at least: starting a thread costs tens of microseconds, about a thousand
/// FK evaluations.
const ROWS_PER_THREAD: usize = 16_384;

/// `f` on every row of `q` (shape `(dof,)` or `(N, dof)`), giving `each` (the output shape of
/// one row) or `(N, *each)`, into a new array or into `out` (which must have that shape, be
/// C-contiguous and writeable, and not overlap `q`). `f` gets consecutive rows of `q` and their
/// outputs; it runs on up to `threads` threads (`None`: one per core the process may use), each
/// with at least [`ROWS_PER_THREAD`] rows. An error names the first failing row (none for a
/// single `q`).
pub(crate) fn batch<'py>(
    py: Python<'py>,
    q: &PyReadonlyArrayDyn<'py, f64>,
    dof: usize,
    each: [usize; 2],
    threads: Option<usize>,
    out: Option<Bound<'py, PyArrayDyn<f64>>>,
    f: &(dyn Fn(&[f64], &mut [f64]) -> RowResult + Sync),
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let (n, single) = match q.shape() {
        [d] if *d == dof => (1, true),
        [n, d] if *d == dof => (*n, false),
        shape => {
            return Err(error(format!(
                "q: expected an array of shape ({dof},) or (N, {dof}), got {shape:?}"
            )))
        }
    };
    if threads == Some(0) {
        return Err(error("threads: must be at least 1, got 0"));
    }
    let data = q
        .as_slice()
        .map_err(|_| error("q: the array must be C-contiguous (numpy.ascontiguousarray)"))?;
    let shape = if single {
        each.to_vec()
    } else {
        vec![n, each[0], each[1]]
    };
    let run = |slice: &mut [f64]| {
        if n > DETACH_ABOVE {
            let threads = threads
                .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |p| p.get()))
                .min(n / ROWS_PER_THREAD)
                .max(1);
            py.detach(|| split(data, slice, dof, each[0] * each[1], threads, f))
        } else {
            f(data, slice)
        }
    };
    let result = match &out {
        None => {
            let new = PyArrayDyn::<f64>::zeros(py, shape, false);
            // SAFETY: `new` was created just above and has not been handed out: nothing else
            // can read or write its data while this slice lives.
            let slice = unsafe { new.as_slice_mut() }
                .map_err(|_| error("internal: a new numpy array is not contiguous"))?;
            let r = run(slice);
            r.map(|()| new)
        }
        Some(given) => {
            if given.shape() != shape.as_slice() {
                return Err(error(format!(
                    "out: expected an array of shape {shape:?}, got {:?}",
                    given.shape()
                )));
            }
            let mut borrowed = given.try_readwrite().map_err(|e| {
                error(format!(
                    "out: {e} (it must be writeable and must not overlap q)"
                ))
            })?;
            let slice = borrowed
                .as_slice_mut()
                .map_err(|_| error("out: the array must be C-contiguous"))?;
            run(slice).map(|()| given.clone())
        }
    };
    result.map_err(|(i, e)| error(if single { e } else { format!("row {i}: {e}") }))
}

/// `f` on `threads` consecutive blocks of rows at once (scoped threads; the calling thread
/// takes the first block); the first failing row of the batch, numbered in the batch.
fn split(
    q: &[f64],
    out: &mut [f64],
    dof: usize,
    width: usize,
    threads: usize,
    f: &(dyn Fn(&[f64], &mut [f64]) -> RowResult + Sync),
) -> RowResult {
    let n = q.len() / dof;
    if threads <= 1 {
        return f(q, out);
    }
    let rows = n.div_ceil(threads);
    let mut blocks = q.chunks(rows * dof).zip(out.chunks_mut(rows * width));
    let results: Vec<RowResult> = std::thread::scope(|s| {
        let first = blocks.next();
        let handles: Vec<_> = blocks.map(|(q, o)| s.spawn(move || f(q, o))).collect();
        let mut results = vec![first.map_or(Ok(()), |(q, o)| f(q, o))];
        // A panic in a block (none is expected: inputs are checked) becomes an error.
        results.extend(handles.into_iter().map(|h| {
            h.join()
                .unwrap_or_else(|_| Err((0, "internal: a worker thread panicked".into())))
        }));
        results
    });
    for (k, r) in results.into_iter().enumerate() {
        r.map_err(|(i, e)| (k * rows + i, e))?;
    }
    Ok(())
}
