//! Per-call CPU time of the calling thread, for the benches' load-independent rows.
//!
//! The clock is `clock_gettime(CLOCK_THREAD_CPUTIME_ID)`, which the kernel keeps to the
//! nanosecond (`/proc/thread-self/schedstat` advances only at scheduler ticks, 0.8–4 ms on the
//! development machine, and quantised short rounds). Thread CPU time does not count the time the
//! thread waits while other processes use the cores; the least of many short rounds also drops
//! the rounds slowed by cache or frequency effects of that sharing.

/// CPU time of the calling thread (ns).
pub fn thread_cpu_ns() -> Option<u64> {
    let mut t = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: `t` is a valid, writable timespec for the call.
    let rc = unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut t) };
    (rc == 0).then(|| t.tv_sec as u64 * 1_000_000_000 + t.tv_nsec as u64)
}

/// Rounds [`cpu_per_call`] takes the least of.
pub const ROUNDS: usize = 50;

/// Per-call CPU time (ns): the least over [`ROUNDS`] rounds of `reps / ROUNDS` calls `f(i)`,
/// after `reps / 10` warm-up calls; `None` without a thread CPU clock.
pub fn cpu_per_call(reps: usize, mut f: impl FnMut(usize)) -> Option<f64> {
    for i in 0..reps / 10 {
        f(i);
    }
    let round = (reps / ROUNDS).max(1);
    let mut best = f64::INFINITY;
    for _ in 0..ROUNDS {
        let t0 = thread_cpu_ns()?;
        for i in 0..round {
            f(i);
        }
        best = best.min((thread_cpu_ns()? - t0) as f64 / round as f64);
    }
    Some(best)
}
