//! The Web Worker the grid planners run in (the `planlab-worker` binary, built by trunk from
//! index.html's `data-type="worker"` link): the same wasm core as the page, driven by a
//! [`PlannerSession`]. It works in slices and yields to its message queue between them, so
//! Pause, Step and a click on the tree are answered within a slice, and it posts at most
//! one [`Update`] per [`UPDATE_EVERY_MS`] while it runs, so the page only renders.
//!
//! Messages cross as JSON text: gloo-worker's default codec (bincode) cannot read the
//! scenario's robot names, which serde reads untagged (`name: 1` or `name: agent0`).

use crate::browser::now_ms;
use crate::planner::Link;
use crate::session::{Pace, PlannerSession, Request, Update};
use gloo_timers::callback::Timeout;
use gloo_worker::{Codec, HandlerId, Registrable, Spawnable, Worker, WorkerScope};
use serde::{Deserialize, Serialize};
use std::rc::Rc;
use wasm_bindgen::closure::Closure;
use wasm_bindgen::{JsCast, JsValue};
use web_sys::MessageChannel;

/// The worker's script beside the page, under the name trunk gives it (the binary's).
const SCRIPT: &str = "planlab-worker.js";

/// Least time between two updates while running, in ms. Every update redraws the tree's
/// expanded node, its details and its paths, which on a loaded machine takes tens of ms;
/// ten a second keep the counts moving and leave most of the page's thread to its frames
/// and clicks.
pub const UPDATE_EVERY_MS: f64 = 100.0;

/// A tick of Watch, in ms: about an animation frame, as the page used to step.
const WATCH_TICK_MS: u32 = 16;

/// serde_json over the worker boundary.
pub struct Json;

impl Codec for Json {
    fn encode<I: Serialize>(input: I) -> JsValue {
        // Our own types, which serde_json always writes.
        JsValue::from_str(&serde_json::to_string(&input).expect("a planner message is JSON"))
    }

    fn decode<O: for<'de> Deserialize<'de>>(input: JsValue) -> O {
        let text = input.as_string().unwrap_or_default();
        serde_json::from_str(&text).expect("the other end wrote a planner message")
    }
}

/// Starts the worker; `on_update` gets what it sends. The worker ends when the last clone
/// of the link is dropped.
pub fn connect(on_update: impl Fn(Update) + 'static) -> Link {
    let bridge = PlannerWorker::spawner()
        .encoding::<Json>()
        .callback(on_update)
        .spawn(SCRIPT);
    Link::new(move |request| bridge.send(request))
}

/// The worker binary's whole work: answer the page.
pub fn register() {
    PlannerWorker::registrar().encoding::<Json>().register();
}

/// The worker's state: the session, and how its next slice is scheduled.
pub struct PlannerWorker {
    session: PlannerSession,
    /// The page (the one bridge), once it has asked something.
    page: Option<HandlerId>,
    last_post_ms: f64,
    /// A tick is on its way: a message on `channel`, or `timer`.
    scheduled: bool,
    timer: Option<Timeout>,
    /// A message posted to oneself comes back after the messages already queued, with no
    /// timer's 4 ms clamp: the way to yield between slices of Run.
    channel: MessageChannel,
    _on_yield: Closure<dyn FnMut()>,
    tick: Rc<dyn Fn(())>,
}

/// Time for the next slice.
pub struct Tick;

impl Worker for PlannerWorker {
    type Message = Tick;
    type Input = Request;
    type Output = Update;

    fn create(scope: &WorkerScope<Self>) -> Self {
        let tick = scope.callback(|()| Tick);
        let channel = MessageChannel::new().expect("a worker makes message channels");
        let on_yield = {
            let tick = tick.clone();
            Closure::<dyn FnMut()>::new(move || tick(()))
        };
        channel
            .port1()
            .set_onmessage(Some(on_yield.as_ref().unchecked_ref()));
        PlannerWorker {
            session: PlannerSession::default(),
            page: None,
            last_post_ms: 0.0,
            scheduled: false,
            timer: None,
            channel,
            _on_yield: on_yield,
            tick,
        }
    }

    fn update(&mut self, scope: &WorkerScope<Self>, _: Tick) {
        self.scheduled = false;
        // Paused (or restarted and done) since the tick was asked for: nothing new to say.
        if !self.session.is_working() {
            return;
        }
        self.session.work(&mut now_ms);
        let due = now_ms() - self.last_post_ms >= UPDATE_EVERY_MS;
        if due || self.session.pace() != Pace::Run || !self.session.is_working() {
            self.post(scope);
        }
        self.schedule();
    }

    fn received(&mut self, scope: &WorkerScope<Self>, request: Request, page: HandlerId) {
        self.page = Some(page);
        if let Some(update) = self.session.handle(request, &mut now_ms) {
            scope.respond(page, update);
            self.last_post_ms = now_ms();
        }
        self.schedule();
    }
}

impl PlannerWorker {
    fn post(&mut self, scope: &WorkerScope<Self>) {
        if let Some(page) = self.page {
            scope.respond(page, self.session.update());
            self.last_post_ms = now_ms();
        }
    }

    /// Asks for the next tick while the session has work: at once for Run (after the
    /// messages waiting), a frame later for Watch.
    fn schedule(&mut self) {
        if self.scheduled || !self.session.is_working() {
            return;
        }
        self.scheduled = true;
        if let Pace::Watch(_) = self.session.pace() {
            let tick = self.tick.clone();
            self.timer = Some(Timeout::new(WATCH_TICK_MS, move || tick(())));
        } else if self.channel.port2().post_message(&JsValue::NULL).is_err() {
            self.scheduled = false;
        }
    }
}
