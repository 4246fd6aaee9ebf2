//! Rayon thread pools (feature `parallel`), built once per thread count and reused by
//! the parallel batch driver and the sweeps, so that repeated calls do not spawn threads.

use std::collections::BTreeMap;
use std::sync::{Arc, Mutex, OnceLock};

use rayon::ThreadPool;

/// Return the shared pool with `threads` threads (at least 1), or `None` if it cannot be built.
fn pool(threads: usize) -> Option<Arc<ThreadPool>> {
    static POOLS: OnceLock<Mutex<BTreeMap<usize, Arc<ThreadPool>>>> = OnceLock::new();
    let threads = threads.max(1);
    let mut pools = POOLS.get_or_init(Default::default).lock().unwrap_or_else(|e| e.into_inner());
    if let Some(p) = pools.get(&threads) {
        return Some(Arc::clone(p));
    }
    let p = Arc::new(rayon::ThreadPoolBuilder::new().num_threads(threads).build().ok()?);
    pools.insert(threads, Arc::clone(&p));
    Some(p)
}

/// Run `work` inside the pool of `threads` threads (on the caller's thread if none can be built).
pub(crate) fn install<R: Send>(threads: usize, work: impl FnOnce() -> R + Send) -> R {
    match pool(threads) {
        Some(p) => p.install(work),
        None => work(),
    }
}
