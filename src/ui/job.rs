//! Background jobs: work on its own named thread, whose answer the UI takes without waiting.
//!
//! [`Job::spawn`] starts `work` with a [`Progress`] handle (a count of what is done, and a
//! cancel flag the work may look at between chunks); [`Job::poll`] never blocks: the answer once
//! it has come, `None` while the work runs, [`JobError::Lost`] when the thread ended without one
//! (it panicked). Dropping a `Job` forgets it: the thread runs to its end and its answer goes
//! nowhere, so a job the inputs made stale costs no waiting. [`JobStatus`] is what the panels
//! show of a job; the trajectory, the simulation, the route and the workspace study share it.

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::mpsc::{self, Receiver, TryRecvError};
use std::sync::Arc;

/// Why a job gave no answer.
#[derive(Debug, Clone, thiserror::Error)]
pub enum JobError {
    /// The thread could not be started.
    #[error("cannot start a thread for the {what}: {source}")]
    Start {
        /// What the job computes ("trajectory", "simulation", ...).
        what: &'static str,
        /// The system's error.
        #[source]
        source: Arc<std::io::Error>,
    },
    /// The thread ended without an answer (it panicked).
    #[error("the {what} thread stopped unexpectedly")]
    Lost {
        /// What the job computes.
        what: &'static str,
    },
    /// The job's input, or its computation, failed (the core's error says why).
    #[error(transparent)]
    Core(#[from] crate::core::Error),
    /// What the job needs is not there yet ("compute a trajectory first").
    #[error("{0}")]
    NotReady(&'static str),
}

/// Two errors are the same when they say the same (an I/O error has no equality of its own).
impl PartialEq for JobError {
    fn eq(&self, other: &Self) -> bool {
        match (self, other) {
            (Self::Start { what: a, .. }, Self::Start { what: b, .. }) => {
                a == b && self.to_string() == other.to_string()
            }
            (Self::Lost { what: a }, Self::Lost { what: b }) => a == b,
            (Self::Core(a), Self::Core(b)) => a == b,
            (Self::NotReady(a), Self::NotReady(b)) => a == b,
            _ => false,
        }
    }
}

/// Where a job stands, as the panels show it.
#[derive(Debug, Clone, PartialEq)]
pub enum JobStatus {
    /// Nothing asked yet.
    Idle,
    /// Running; `done` of `total` (0 of 0 when the job does not count).
    Running {
        /// Done so far.
        done: usize,
        /// All there is to do.
        total: usize,
        /// Cancel was pressed; waiting for the work to stop.
        cancelling: bool,
    },
    /// The last run was cancelled (no result from it).
    Cancelled,
    /// The last run finished.
    Done,
    /// The last run could not start or failed; why.
    Failed(JobError),
}

impl JobStatus {
    /// Running, and not counting.
    pub const RUNNING: JobStatus = JobStatus::Running {
        done: 0,
        total: 0,
        cancelling: false,
    };
}

/// What the work and the UI share: how much is done, and whether to stop.
#[derive(Debug, Clone, Default)]
pub struct Progress {
    done: Arc<AtomicUsize>,
    cancel: Arc<AtomicBool>,
}

impl Progress {
    /// Says `n` are done.
    pub fn set(&self, n: usize) {
        self.done.store(n, Ordering::Relaxed);
    }

    /// How many are done.
    pub fn done(&self) -> usize {
        self.done.load(Ordering::Relaxed)
    }

    /// Asks the work to stop.
    pub fn cancel(&self) {
        self.cancel.store(true, Ordering::Relaxed);
    }

    /// True once cancel was asked.
    pub fn is_cancelled(&self) -> bool {
        self.cancel.load(Ordering::Relaxed)
    }
}

/// Work running on its own thread, and the way to its answer.
pub struct Job<T> {
    what: &'static str,
    progress: Progress,
    rx: Receiver<T>,
}

impl<T: Send + 'static> Job<T> {
    /// Starts `work` on a thread named `cdpr-{what}`; `what` names the job in errors.
    pub fn spawn(
        what: &'static str,
        work: impl FnOnce(&Progress) -> T + Send + 'static,
    ) -> Result<Self, JobError> {
        let progress = Progress::default();
        let shared = progress.clone();
        let (tx, rx) = mpsc::channel();
        std::thread::Builder::new()
            .name(format!("cdpr-{what}"))
            .spawn(move || {
                // Nobody may be waiting any more (the job was dropped): the answer goes nowhere.
                let _ = tx.send(work(&shared));
            })
            .map_err(|e| JobError::Start {
                what,
                source: Arc::new(e),
            })?;
        Ok(Self { what, progress, rx })
    }

    /// The answer, once it has come (then the job is over); `None` while the work runs. Never
    /// blocks.
    pub fn poll(&self) -> Option<Result<T, JobError>> {
        match self.rx.try_recv() {
            Ok(answer) => Some(Ok(answer)),
            Err(TryRecvError::Empty) => None,
            Err(TryRecvError::Disconnected) => Some(Err(JobError::Lost { what: self.what })),
        }
    }

    /// The progress the work reports, and its cancel flag.
    pub fn progress(&self) -> &Progress {
        &self.progress
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::time::{Duration, Instant};

    fn wait<T: Send + 'static>(job: &Job<T>) -> Result<T, JobError> {
        let start = Instant::now();
        loop {
            if let Some(answer) = job.poll() {
                return answer;
            }
            assert!(start.elapsed() < Duration::from_secs(10), "no answer");
            std::thread::sleep(Duration::from_millis(1));
        }
    }

    #[test]
    fn a_job_answers_reports_progress_and_sees_cancel() {
        let (go, wait_go) = mpsc::channel::<()>();
        let job = Job::spawn("test", move |p| {
            p.set(3);
            wait_go.recv().expect("go");
            if p.is_cancelled() {
                -1
            } else {
                42
            }
        })
        .expect("a thread");
        // Running: no answer yet, whatever the progress says.
        assert!(job.poll().is_none());
        job.progress().cancel();
        go.send(()).expect("sent");
        assert_eq!(wait(&job), Ok(-1));
        assert_eq!(job.progress().done(), 3);
    }

    #[test]
    fn a_thread_that_panics_is_a_lost_job() {
        let job: Job<i32> = Job::spawn("doomed", |_| panic!("on purpose")).expect("a thread");
        let e = wait(&job).expect_err("no answer");
        assert_eq!(e, JobError::Lost { what: "doomed" });
        assert_eq!(e.to_string(), "the doomed thread stopped unexpectedly");
    }
}
