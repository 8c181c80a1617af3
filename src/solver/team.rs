//! The solver's threads: the calling thread and `threads − 1` helpers that live as long as
//! the solver and wait for work by spinning, so that handing a stage sweep to them costs well
//! under a microsecond instead of a sleeping thread's wake-up.
//!
//! Why not rayon: a step is two stage sweeps with short serial work around them (ghost cells,
//! the tile plan), and rayon's idle workers go to sleep within microseconds. Every stage then
//! paid for waking them and, from a thread outside the pool, for waking the caller again: tens
//! of µs per stage, up to 40 % of a step on a 300 × 90 grid with two threads. Here an idle
//! helper spins for [`SPIN`] (longer than the serial work between two stages, yielding the
//! core every few spins so an oversubscribed machine still makes progress) and only then
//! sleeps on a condition variable.

use std::cell::UnsafeCell;
use std::panic::{self, AssertUnwindSafe};
use std::sync::atomic::{AtomicBool, AtomicU64, AtomicUsize, Ordering};
use std::sync::{Arc, Condvar, Mutex, PoisonError};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

/// How long an idle helper spins before it sleeps.
const SPIN: Duration = Duration::from_micros(300);
/// Spin iterations between two yields of the core (and looks at the clock).
const SPINS_PER_YIELD: u32 = 64;

/// A job: called once on every member with the member's index (0 = the calling thread).
type Job = dyn Fn(usize) + Sync;

/// Busy-wait pacing: a spin hint, and every [`SPINS_PER_YIELD`]-th pause a yield of the core
/// (a waiting member must not starve the one it waits for on an oversubscribed machine).
struct Backoff(u32);

impl Backoff {
    /// Pauses once; true when this pause yielded the core.
    fn pause(&mut self) -> bool {
        self.0 = self.0.wrapping_add(1);
        if self.0.is_multiple_of(SPINS_PER_YIELD) {
            std::thread::yield_now();
            true
        } else {
            std::hint::spin_loop();
            false
        }
    }
}

/// What the members share.
struct Shared {
    /// Bumped by [`Team::run`] to publish a job, and by the drop to stop the helpers.
    epoch: AtomicU64,
    /// The current job, its lifetime erased: valid from the epoch bump until `running` is 0.
    job: UnsafeCell<*const Job>,
    /// Helpers that have not finished the current job.
    running: AtomicUsize,
    /// A helper's share of the current job panicked.
    panicked: AtomicBool,
    stop: AtomicBool,
    /// Helpers asleep on `wake`.
    sleepers: Mutex<usize>,
    wake: Condvar,
}

// SAFETY: `job` is written only by `Team::run` while no helper reads it (between two jobs,
// all helpers wait for the next epoch), and the job it points to is `Sync`.
unsafe impl Sync for Shared {}
unsafe impl Send for Shared {}

impl Shared {
    /// Waits until the epoch differs from `seen` and returns it: spins for [`SPIN`], then
    /// sleeps.
    fn next_epoch(&self, seen: u64) -> u64 {
        let start = Instant::now();
        let mut backoff = Backoff(0);
        loop {
            let epoch = self.epoch.load(Ordering::Acquire);
            if epoch != seen {
                return epoch;
            }
            if backoff.pause() && start.elapsed() > SPIN {
                break;
            }
        }
        let mut sleepers = self.sleepers.lock().unwrap_or_else(PoisonError::into_inner);
        loop {
            let epoch = self.epoch.load(Ordering::Acquire);
            if epoch != seen {
                return epoch;
            }
            *sleepers += 1;
            sleepers = self
                .wake
                .wait(sleepers)
                .unwrap_or_else(PoisonError::into_inner);
            *sleepers -= 1;
        }
    }

    /// A helper's life: run each published job once, until stopped.
    fn serve(&self, member: usize) {
        let mut seen = 0;
        loop {
            seen = self.next_epoch(seen);
            if self.stop.load(Ordering::Acquire) {
                return;
            }
            // SAFETY: written before the epoch bump we acquired, and the job stays alive
            // until `running` reaches zero, which needs this helper's decrement below.
            let job = unsafe { &**self.job.get() };
            if panic::catch_unwind(AssertUnwindSafe(|| job(member))).is_err() {
                self.panicked.store(true, Ordering::Relaxed);
            }
            self.running.fetch_sub(1, Ordering::Release);
        }
    }

    /// Publishes a new epoch and wakes sleeping helpers.
    fn bump(&self) {
        self.epoch.fetch_add(1, Ordering::Release);
        // Taking the lock orders this against a helper about to sleep (it re-checks the
        // epoch under the lock), so no wake-up is lost.
        let sleepers = self.sleepers.lock().unwrap_or_else(PoisonError::into_inner);
        if *sleepers > 0 {
            self.wake.notify_all();
        }
    }
}

/// The calling thread and its helpers.
pub(crate) struct Team {
    shared: Arc<Shared>,
    helpers: Vec<JoinHandle<()>>,
}

impl Team {
    /// A team of `threads` members (at least 1): starts `threads − 1` helper threads.
    pub fn new(threads: usize) -> std::io::Result<Self> {
        let shared = Arc::new(Shared {
            epoch: AtomicU64::new(0),
            job: UnsafeCell::new(std::ptr::null::<fn(usize)>() as *const Job),
            running: AtomicUsize::new(0),
            panicked: AtomicBool::new(false),
            stop: AtomicBool::new(false),
            sleepers: Mutex::new(0),
            wake: Condvar::new(),
        });
        let mut team = Team {
            shared,
            helpers: Vec::new(),
        };
        for member in 1..threads.max(1) {
            let shared = Arc::clone(&team.shared);
            let handle = std::thread::Builder::new()
                .name(format!("chuteflow-solver-{member}"))
                .spawn(move || shared.serve(member))?;
            team.helpers.push(handle);
        }
        Ok(team)
    }

    /// Calls `job(member)` once on every member and returns when all have finished. A panic
    /// in any member's share is raised here, after all have finished.
    pub fn run(&mut self, job: &(dyn Fn(usize) + Sync)) {
        if self.helpers.is_empty() {
            job(0);
            return;
        }
        let shared = &*self.shared;
        shared.running.store(self.helpers.len(), Ordering::Relaxed);
        // SAFETY: only the lifetime is erased. The helpers call the job only between the
        // epoch bump and their decrement of `running`, and this function does not return
        // (or unwind) before `running` is zero, so the borrow outlives every call. No helper
        // reads `job` now: all finished the last job and wait for the next epoch.
        unsafe {
            *shared.job.get() = std::mem::transmute::<*const (dyn Fn(usize) + Sync + '_), *const Job>(
                job as *const _,
            );
        }
        shared.bump();
        let mine = panic::catch_unwind(AssertUnwindSafe(|| job(0)));
        let mut backoff = Backoff(0);
        while shared.running.load(Ordering::Acquire) != 0 {
            backoff.pause();
        }
        if let Err(payload) = mine {
            panic::resume_unwind(payload);
        }
        if shared.panicked.swap(false, Ordering::Relaxed) {
            panic!("a solver thread panicked");
        }
    }

    /// Runs `work(member, item)` for every item of `0..items`, each once, on whichever
    /// member is free next (items are claimed in order), and folds the results with
    /// `combine`, starting from `identity`, in no fixed order. A single item runs on the
    /// calling thread: the helpers would have nothing to claim, and waking a sleeping one
    /// only to wait for it costs more than the item's whole share.
    pub fn fold<T: Copy + Send + Sync>(
        &mut self,
        items: usize,
        identity: T,
        work: impl Fn(usize, usize) -> T + Sync,
        combine: impl Fn(T, T) -> T + Sync,
    ) -> T {
        if items <= 1 {
            return (0..items).fold(identity, |acc, item| combine(acc, work(0, item)));
        }
        let next = AtomicUsize::new(0);
        let total = Mutex::new(identity);
        self.run(&|member| {
            let mut acc = identity;
            loop {
                let item = next.fetch_add(1, Ordering::Relaxed);
                if item >= items {
                    break;
                }
                acc = combine(acc, work(member, item));
            }
            let mut total = total.lock().unwrap_or_else(PoisonError::into_inner);
            *total = combine(*total, acc);
        });
        total.into_inner().unwrap_or_else(PoisonError::into_inner)
    }
}

impl Drop for Team {
    fn drop(&mut self) {
        self.shared.stop.store(true, Ordering::Release);
        self.shared.bump();
        for handle in self.helpers.drain(..) {
            // A helper never panics outside a job (those are caught), so this is Ok.
            let _ = handle.join();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_item_runs_once_and_folds() {
        for threads in [1, 2, 3] {
            let mut team = Team::new(threads).unwrap();
            for items in [0, 1, 7, 1000] {
                let hits: Vec<AtomicUsize> = (0..items).map(|_| AtomicUsize::new(0)).collect();
                let sum = team.fold(
                    items,
                    0u64,
                    |member, k| {
                        assert!(member < threads);
                        hits[k].fetch_add(1, Ordering::Relaxed);
                        k as u64
                    },
                    |a, b| a + b,
                );
                assert_eq!(sum, (0..items as u64).sum::<u64>());
                assert!(hits.iter().all(|h| h.load(Ordering::Relaxed) == 1));
            }
        }
    }

    #[test]
    fn all_members_take_part_and_sleeping_helpers_wake() {
        let mut team = Team::new(3).unwrap();
        for round in 0..3 {
            let seen: Vec<AtomicBool> = (0..3).map(|_| AtomicBool::new(false)).collect();
            team.run(&|member| seen[member].store(true, Ordering::Relaxed));
            assert!(seen.iter().all(|s| s.load(Ordering::Relaxed)));
            if round == 1 {
                // Long enough for the helpers to fall asleep.
                std::thread::sleep(SPIN * 20);
            }
        }
    }

    #[test]
    fn a_helper_panic_reaches_the_caller_and_the_team_survives() {
        let mut team = Team::new(2).unwrap();
        let caught = panic::catch_unwind(AssertUnwindSafe(|| {
            team.run(&|member| assert!(member == 0, "helper fails"));
        }));
        assert!(caught.is_err());
        let sum = team.fold(10, 0usize, |_, k| k, |a, b| a + b);
        assert_eq!(sum, 45);
    }
}
