//! Independent jobs on parallel threads (a scenario's runs), their results in the jobs' order.
//!
//! Each job is a pure function of its index (every run builds its own plant, controller and seeded
//! noise), so the results do not depend on the number of threads or on which thread ran which job:
//! `map` on one core and on many gives the same vector.

use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};

/// What the jobs report their progress to: a label and a fraction done. The jobs run on several
/// threads, so it is called from each of them, one call at a time.
pub type Progress<'a> = &'a mut (dyn FnMut(&str, f64) + Send);

/// Runs `job(0)`, ..., `job(n - 1)` on up to as many threads as there are cores (each thread takes
/// the next index not yet taken) and returns their results in index order, or the error of the
/// first job (by index) that failed. With one core, or one job, they run in order on this thread.
pub fn map<R: Send, E: Send>(
    n: usize,
    progress: Progress<'_>,
    job: &(dyn Fn(usize, Progress<'_>) -> Result<R, E> + Sync),
) -> Result<Vec<R>, E> {
    let threads = std::thread::available_parallelism()
        .map_or(1, core::num::NonZeroUsize::get)
        .min(n);
    if threads <= 1 {
        return (0..n).map(|i| job(i, &mut *progress)).collect();
    }
    let progress = Mutex::new(progress);
    let next = AtomicUsize::new(0);
    let mut done: Vec<(usize, Result<R, E>)> = std::thread::scope(|scope| {
        let workers: Vec<_> = (0..threads)
            .map(|_| {
                scope.spawn(|| {
                    let mut report = |label: &str, f: f64| {
                        if let Ok(mut p) = progress.lock() {
                            p(label, f);
                        }
                    };
                    let mut mine = Vec::new();
                    loop {
                        let i = next.fetch_add(1, Ordering::Relaxed);
                        if i >= n {
                            break mine;
                        }
                        mine.push((i, job(i, &mut report)));
                    }
                })
            })
            .collect();
        workers
            .into_iter()
            .flat_map(|w| w.join().unwrap_or_else(|e| std::panic::resume_unwind(e)))
            .collect()
    });
    // Each index below n was taken by exactly one thread: sorted, they are 0..n.
    done.sort_unstable_by_key(|(i, _)| *i);
    done.into_iter().map(|(_, r)| r).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn results_come_in_index_order_and_the_first_error_wins() {
        let mut seen = 0usize;
        let mut progress = |_: &str, _: f64| seen += 1;
        let squares = map(9, &mut progress, &|i, p| {
            p("job", 1.0);
            Ok::<_, usize>(i * i)
        });
        assert_eq!(squares, Ok((0..9).map(|i| i * i).collect::<Vec<_>>()));
        assert_eq!(seen, 9);
        let failed = map(9, &mut |_, _| {}, &|i, _| {
            if i % 4 == 3 { Err(i) } else { Ok(i) }
        });
        assert_eq!(failed, Err(3));
        assert_eq!(
            map(0, &mut |_, _| {}, &|i, _| Ok::<_, ()>(i)),
            Ok(Vec::new())
        );
    }
}
