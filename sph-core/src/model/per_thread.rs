//! `PerThread<T>`: one scratch value per thread of the rayon pool, kept by the model across
//! passes, so that a warm pass allocates nothing (rayon's `for_each_init` makes a fresh value
//! for every job it splits off, which then grows its buffers again: hundreds of allocations
//! per step).

use std::sync::{Mutex, MutexGuard, PoisonError};

/// Scratch values by rayon thread index. A value's contents never reach a result (scratch
/// only), so which thread uses which value cannot change an output bit.
#[derive(Debug, Default)]
pub(crate) struct PerThread<T> {
    slots: Vec<Mutex<T>>,
}

impl<T: Default> PerThread<T> {
    /// Makes room for the current pool's threads and applies `fit` to every value (call
    /// before the parallel loop: a value fitted here does not grow inside it, whichever
    /// thread meets the largest job).
    pub(crate) fn prepare(&mut self, fit: impl Fn(&mut T)) {
        let threads = rayon::current_num_threads().max(1);
        if self.slots.len() < threads {
            self.slots.resize_with(threads, Default::default);
        }
        for slot in &mut self.slots {
            fit(slot.get_mut().unwrap_or_else(PoisonError::into_inner));
        }
    }

    /// The calling thread's value. Uncontended: each pool thread has its own slot (a caller
    /// outside the pool shares slot 0). The holder must not run rayon work while it holds the
    /// value (a job stolen meanwhile on this thread would wait for the same lock).
    pub(crate) fn lock(&self) -> MutexGuard<'_, T> {
        let slot = rayon::current_thread_index().unwrap_or(0) % self.slots.len().max(1);
        self.slots[slot]
            .lock()
            .unwrap_or_else(PoisonError::into_inner)
    }
}

impl<T> Clone for PerThread<T> {
    /// No values (scratch: a clone makes its own).
    fn clone(&self) -> Self {
        Self { slots: Vec::new() }
    }
}
