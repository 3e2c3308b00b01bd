//! Where the capability map is built: on workers that share no memory with the main thread
//! (threads natively, Web Workers in the browser, each its own copy of the core), fed
//! tasks as text and answering with bytes ([`opspace::workspace::task`]). Where no worker
//! starts, the main thread answers the tasks itself within a frame's budget.
//!
//! A worker that answers asks for a frame (at most one each [`REPLY_FRAME_MS`]), so that the
//! page draws while a map builds only as often as there is something new to draw.

use std::collections::VecDeque;

use opspace::workspace::task::{MapReply, MapTask, MapWorker};
use web_time::Instant;

/// The most a worker's answer delays the frame that shows it (ms).
const REPLY_FRAME_MS: u64 = 50;
/// Tasks a worker holds at once: one it works on, the next ones queued, so that it never
/// waits for the main thread's next frame.
const QUEUED: usize = 3;

/// The workers of the explorer's maps.
pub struct Pool {
    imp: imp::Workers,
    /// Tasks answered on the main thread (no worker started).
    inline: VecDeque<MapTask>,
    inline_worker: MapWorker,
    in_flight: usize,
    /// The workers failed (a script that did not load): their tasks are lost.
    lost: bool,
}

impl Pool {
    /// Starts the workers (as many as the machine has cores, at most four); none where
    /// they cannot start.
    #[must_use]
    pub fn start(ctx: &egui::Context) -> Self {
        Self {
            imp: imp::Workers::start(ctx),
            ..Self::on_main_thread()
        }
    }

    /// A pool of no workers: the main thread answers the tasks (as where none starts).
    #[must_use]
    pub fn on_main_thread() -> Self {
        Self {
            imp: imp::Workers::none(),
            inline: VecDeque::new(),
            inline_worker: MapWorker::default(),
            in_flight: 0,
            lost: false,
        }
    }

    /// How many workers there are: 0 when the main thread answers the tasks.
    #[must_use]
    pub fn workers(&self) -> usize {
        self.imp.len()
    }

    /// How many more tasks to send now.
    #[must_use]
    pub fn room(&self) -> usize {
        (QUEUED * self.workers().max(1)).saturating_sub(self.in_flight)
    }

    /// Tasks sent and not yet answered.
    #[must_use]
    pub fn in_flight(&self) -> usize {
        self.in_flight
    }

    /// Sends `task` to the next worker.
    pub fn send(&mut self, task: MapTask) {
        self.in_flight += 1;
        if self.workers() == 0 {
            self.inline.push_back(task);
        } else {
            self.imp.send(&task.to_json());
        }
    }

    /// The answers that arrived; with no worker, the main thread answers queued tasks for
    /// `budget_ms` first (at least one).
    pub fn take(&mut self, budget_ms: f64) -> Vec<MapReply> {
        let mut replies = Vec::new();
        let t0 = Instant::now();
        while let Some(task) = self.inline.pop_front() {
            replies.push(self.inline_worker.run(&task));
            if t0.elapsed().as_secs_f64() * 1000.0 >= budget_ms {
                break;
            }
        }
        let answered = replies.len();
        let arrived = self.imp.take();
        let mut failed = false;
        for bytes in &arrived {
            if bytes.is_empty() {
                failed = true;
                continue;
            }
            match MapReply::from_bytes(bytes) {
                Ok(reply) => replies.push(reply),
                Err(e) => log::error!("a map worker's answer: {e}"),
            }
        }
        self.in_flight = self.in_flight.saturating_sub(answered + arrived.len());
        if failed {
            // The main thread answers from now on; what the workers held is gone.
            log::warn!("the map workers failed: the main thread builds the maps");
            self.imp = imp::Workers::none();
            self.in_flight = self.inline.len();
            self.lost = true;
        }
        replies
    }

    /// Whether tasks were lost since the last call (the workers failed): a map that sent
    /// some must start again.
    pub fn lost(&mut self) -> bool {
        std::mem::take(&mut self.lost)
    }
}

#[cfg(not(target_arch = "wasm32"))]
mod imp {
    //! Threads, fed through one queue.
    use std::sync::mpsc::{channel, Receiver, Sender};
    use std::sync::{Arc, Mutex};
    use std::time::Duration;

    use opspace::workspace::task::MapWorker;

    pub struct Workers {
        tasks: Option<Sender<String>>,
        replies: Receiver<Vec<u8>>,
        threads: usize,
    }

    impl Workers {
        pub fn start(ctx: &egui::Context) -> Self {
            let n = std::thread::available_parallelism().map_or(1, |n| n.get().clamp(1, 4));
            let (task_tx, task_rx) = channel::<String>();
            let (reply_tx, replies) = channel();
            let queue = Arc::new(Mutex::new(task_rx));
            let mut threads = 0;
            for k in 0..n {
                let (queue, reply_tx, ctx) = (queue.clone(), reply_tx.clone(), ctx.clone());
                let spawned = std::thread::Builder::new()
                    .name(format!("map worker {}", k + 1))
                    .spawn(move || {
                        let mut worker = MapWorker::default();
                        loop {
                            let task = match queue.lock() {
                                Ok(q) => q.recv(),
                                Err(_) => return,
                            };
                            let Ok(task) = task else { return };
                            if reply_tx.send(worker.answer(&task)).is_err() {
                                return;
                            }
                            ctx.request_repaint_after(Duration::from_millis(super::REPLY_FRAME_MS));
                        }
                    });
                match spawned {
                    Ok(_) => threads += 1,
                    Err(e) => log::warn!("map worker not started: {e}"),
                }
            }
            Self {
                tasks: (threads > 0).then_some(task_tx),
                replies,
                threads,
            }
        }

        pub fn none() -> Self {
            let (_, replies) = channel();
            Self {
                tasks: None,
                replies,
                threads: 0,
            }
        }

        pub fn len(&self) -> usize {
            self.threads
        }

        pub fn send(&self, task: &str) {
            if let Some(tx) = &self.tasks {
                if tx.send(task.to_owned()).is_err() {
                    log::error!("the map workers stopped");
                }
            }
        }

        pub fn take(&self) -> Vec<Vec<u8>> {
            self.replies.try_iter().collect()
        }
    }
}

#[cfg(target_arch = "wasm32")]
mod imp {
    //! Web Workers, each its own wasm instance (`crates/opspace-worker`, built by Trunk
    //! beside the page), fed in turn.
    use std::cell::RefCell;
    use std::rc::Rc;
    use std::time::Duration;

    use wasm_bindgen::prelude::*;
    use wasm_bindgen::JsCast;

    /// The worker's script, as Trunk names it (its binary's name, not hashed).
    const SCRIPT: &str = "./opspace-worker_loader.js";

    /// What the workers' handlers share with the pool.
    #[derive(Default)]
    struct Shared {
        /// Answers as they came (an empty one: a worker failed).
        inbox: Vec<Vec<u8>>,
        /// Which workers have said they are ready: a message sent to a worker before its
        /// wasm has started would find no handler and be lost.
        ready: Vec<bool>,
    }

    pub struct Workers {
        workers: Vec<web_sys::Worker>,
        next: RefCell<usize>,
        shared: Rc<RefCell<Shared>>,
        /// Tasks for each worker not yet ready.
        backlog: RefCell<Vec<Vec<String>>>,
        _handlers: Vec<Closure<dyn FnMut(JsValue)>>,
    }

    impl Workers {
        pub fn start(ctx: &egui::Context) -> Self {
            let Some(window) = web_sys::window() else {
                return Self::none();
            };
            let n = (window.navigator().hardware_concurrency() as usize).clamp(1, 4);
            let shared: Rc<RefCell<Shared>> = Rc::default();
            let mut workers = Vec::new();
            let mut handlers = Vec::new();
            for k in 0..n {
                let w = match web_sys::Worker::new(SCRIPT) {
                    Ok(w) => w,
                    Err(e) => {
                        log::warn!("map worker not started: {e:?}");
                        break;
                    }
                };
                let (to, ctx1) = (shared.clone(), ctx.clone());
                let on_message = Closure::<dyn FnMut(JsValue)>::new(move |e: JsValue| {
                    let data = e.unchecked_into::<web_sys::MessageEvent>().data();
                    let mut s = to.borrow_mut();
                    if data.is_string() {
                        // "ready": its backlog goes out on the next frame.
                        s.ready[k] = true;
                        ctx1.request_repaint();
                    } else {
                        s.inbox.push(js_sys::Uint8Array::new(&data).to_vec());
                        ctx1.request_repaint_after(Duration::from_millis(super::REPLY_FRAME_MS));
                    }
                });
                // A worker that fails (its script not found, say) says so by an empty answer.
                let (to, ctx2) = (shared.clone(), ctx.clone());
                let on_error = Closure::<dyn FnMut(JsValue)>::new(move |e: JsValue| {
                    log::warn!("a map worker failed: {e:?}");
                    to.borrow_mut().inbox.push(Vec::new());
                    ctx2.request_repaint();
                });
                w.set_onmessage(Some(on_message.as_ref().unchecked_ref()));
                w.set_onerror(Some(on_error.as_ref().unchecked_ref()));
                handlers.extend([on_message, on_error]);
                workers.push(w);
                shared.borrow_mut().ready.push(false);
            }
            Self {
                backlog: RefCell::new(vec![Vec::new(); workers.len()]),
                workers,
                next: RefCell::new(0),
                shared,
                _handlers: handlers,
            }
        }

        pub fn none() -> Self {
            Self {
                workers: Vec::new(),
                next: RefCell::new(0),
                shared: Rc::default(),
                backlog: RefCell::new(Vec::new()),
                _handlers: Vec::new(),
            }
        }

        pub fn len(&self) -> usize {
            self.workers.len()
        }

        fn post(w: &web_sys::Worker, task: &str) {
            if let Err(e) = w.post_message(&JsValue::from_str(task)) {
                log::error!("a map task not sent: {e:?}");
            }
        }

        pub fn send(&self, task: &str) {
            if self.workers.is_empty() {
                return;
            }
            let mut next = self.next.borrow_mut();
            let k = *next % self.workers.len();
            *next += 1;
            if self.shared.borrow().ready[k] {
                Self::post(&self.workers[k], task);
            } else {
                self.backlog.borrow_mut()[k].push(task.to_owned());
            }
        }

        pub fn take(&self) -> Vec<Vec<u8>> {
            let mut shared = self.shared.borrow_mut();
            for (k, tasks) in self.backlog.borrow_mut().iter_mut().enumerate() {
                if shared.ready[k] {
                    for task in tasks.drain(..) {
                        Self::post(&self.workers[k], &task);
                    }
                }
            }
            std::mem::take(&mut shared.inbox)
        }
    }

    impl Drop for Workers {
        fn drop(&mut self) {
            for w in &self.workers {
                w.terminate();
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use opspace::model::AnyDesign;
    use opspace::workspace::task::Outcome;

    fn bounds_task(job: u64, start: usize, end: usize) -> MapTask {
        MapTask {
            job,
            design: AnyDesign::preset("ur5")
                .map(|d| d.to_json())
                .unwrap_or_default(),
            seed: 1,
            start,
            end,
            grid: None,
        }
    }

    /// With no worker, the main thread answers the queued tasks, at least one a call and
    /// no more than its budget allows, and says how many are still out.
    #[test]
    fn the_main_thread_answers_when_no_worker_does() {
        let mut pool = Pool::on_main_thread();
        assert_eq!(pool.workers(), 0);
        assert_eq!(pool.room(), QUEUED);
        for k in 0..3 {
            pool.send(bounds_task(4, 100 * k, 100 * (k + 1)));
        }
        assert_eq!((pool.room(), pool.in_flight()), (0, 3));
        // A budget of nothing still answers one.
        let first = pool.take(0.0);
        assert_eq!(first.len(), 1);
        assert_eq!(pool.in_flight(), 2);
        let rest = pool.take(1000.0);
        assert_eq!(rest.len(), 2);
        assert_eq!(pool.in_flight(), 0);
        for (k, reply) in first.iter().chain(&rest).enumerate() {
            assert_eq!((reply.job, reply.start), (4, 100 * k));
            assert!(matches!(reply.outcome, Ok(Outcome::Bounds { .. })));
        }
        assert!(!pool.lost());
    }

    /// Threads answer the same tasks as the main thread would, byte for byte.
    #[test]
    fn threads_answer_as_the_main_thread_does() {
        let ctx = egui::Context::default();
        let mut threads = Pool::start(&ctx);
        assert!(threads.workers() >= 1);
        let mut inline = Pool::on_main_thread();
        threads.send(bounds_task(9, 0, 500));
        inline.send(bounds_task(9, 0, 500));
        let mut got = Vec::new();
        for _ in 0..2000 {
            got.extend(threads.take(0.0));
            if !got.is_empty() {
                break;
            }
            std::thread::sleep(std::time::Duration::from_millis(2));
        }
        assert_eq!(got, inline.take(1000.0));
    }
}
