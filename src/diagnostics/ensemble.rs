//! Statistics over an ensemble of runs (docs/model.md §7: convergence is judged on the mean and
//! the seed spread when single runs are chaotic), and a deterministic parallel map for them.

use crate::maths;

/// Mean and sample standard deviation (n - 1).
pub fn mean_std(x: &[f64]) -> (f64, f64) {
    let n = x.len() as f64;
    let m = x.iter().sum::<f64>() / n;
    let v = x.iter().map(|v| maths::powi(v - m, 2)).sum::<f64>() / (n - 1.0).max(1.0);
    (m, v.sqrt())
}

/// `f` of every item on `threads` threads; results in the items' order, so the outcome does not
/// depend on the scheduling.
pub fn map_parallel<T: Sync, R: Send + Clone + Default>(items: &[T], threads: usize, f: impl Fn(&T) -> R + Sync) -> Vec<R> {
    let next = std::sync::atomic::AtomicUsize::new(0);
    let out = std::sync::Mutex::new(vec![R::default(); items.len()]);
    std::thread::scope(|s| {
        for _ in 0..threads.max(1) {
            s.spawn(|| loop {
                let i = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                let Some(item) = items.get(i) else { break };
                let r = f(item);
                out.lock().unwrap()[i] = r;
            });
        }
    });
    out.into_inner().unwrap()
}
