//! Continuous CBS (CCBS) in the page: CBS-RRT, CBS-RRT* or hybrid (grid A* to the fetch
//! points, RRT* after) on the current scenario, one constraint-tree node per Step, or nodes
//! one after another while running. Either way the work goes through
//! [`Ccbs::advance`] a piece at a time (500 samples of one stage's tree, or one robot's
//! low-level search) with a time budget per animation frame, so no frame waits for a whole
//! node's replanning or a whole tree. The constraint tree is drawn by the same [`CtTree`] as grid CBS; clicking a
//! node draws that node's continuous paths on an arena of its own, with its conflict (the
//! two robots' actions, where, when) and the constraints it holds (a forbidden move as a
//! dashed arrow, an unsafe vertex as a dashed ring). The plan found is handed up to be
//! played back on the main grid like any other plan.
//!
//! A seed gives the same tree as `planlab plan --algo <algo> --seed N --samples M`.

use crate::browser::now_ms;
use crate::components::ct_tree::{CtNode, CtTree};
use crate::components::grid_view::{FLOOR, WALL};
use crate::components::marker::{fmt, Marker, Role};
use crate::frame_budget::{run_slice, Flow, FRAME_BUDGET_MS};
use crate::frame_loop::FrameLoop;
use crate::palette::robot_style;
use crate::planner::DRAWN_NODES;
use planlab::continuous::ccbs::{CbsEvent, CbsNode, CbsSolution, Ccbs, Conflict, Progress};
use planlab::continuous::geometry::Point;
use planlab::continuous::sipp::Constraint;
use planlab::continuous::{
    agent_names, cbs_search, plan_from_motions, ContinuousAlgo, Params, PlanFailure,
};
use planlab::plan::Plan;
use planlab::scenario::Scenario;
use planlab::stepper::Step;
use std::rc::Rc;
use web_sys::{HtmlInputElement, HtmlSelectElement};
use yew::prelude::*;

/// The planners offered, by their command-line names.
const ALGOS: [&str; 3] = ["cbs-rrt-star", "cbs-rrt", "hybrid"];
/// Samples per stage tree to start with: fewer than the command line's default, so that a
/// high-level node takes a fraction of a second in the browser.
const DEFAULT_SAMPLES: u32 = 2_000;
const CONFLICT: &str = "#c62828";

#[derive(Clone, Copy, Debug, PartialEq)]
struct Settings {
    /// Index into [`ALGOS`].
    algo: usize,
    seed: u64,
    samples: u32,
    node_limit: u32,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            algo: 0,
            seed: 0,
            samples: DEFAULT_SAMPLES,
            node_limit: Params::default().cbs_node_limit,
        }
    }
}

impl Settings {
    fn params(&self) -> Params {
        Params {
            samples: self.samples,
            cbs_node_limit: self.node_limit,
            ..Params::default()
        }
    }
}

/// Whether the frame loop is driving the search, and for how long.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Run {
    Paused,
    /// Until the search ends.
    ToEnd,
    /// Until one more high-level step is complete (the Step button).
    OneStep,
}

/// One search and what it was built from.
struct Session {
    scenario: Rc<Scenario>,
    settings: Settings,
    generation: u32,
    search: Result<Ccbs, String>,
    /// How the search ended: the plan, or why there is none.
    outcome: Option<Result<Rc<Plan>, String>>,
    expanded: Option<u32>,
    elapsed_ms: f64,
}

impl Session {
    fn new(scenario: &Rc<Scenario>, settings: Settings, generation: u32) -> Session {
        let algo = ContinuousAlgo::parse(ALGOS[settings.algo]).and_then(|a| a.stage_choice());
        let search = match algo {
            Some(choice) => cbs_search(scenario, &choice, &settings.params(), settings.seed)
                .map_err(|f| f.to_string()),
            None => Err(format!("{} is not a CBS planner", ALGOS[settings.algo])),
        };
        Session {
            scenario: scenario.clone(),
            settings,
            generation,
            search,
            outcome: None,
            expanded: None,
            elapsed_ms: 0.0,
        }
    }

    fn is_finished(&self) -> bool {
        self.search.is_err() || self.outcome.is_some()
    }

    /// Pieces of work until `max_steps` high-level steps are complete or `budget_ms` is
    /// spent (after at least one piece); a step cut short goes on at the next call. Returns
    /// the plan if the search has just found it, and how many steps were completed.
    fn advance(&mut self, max_steps: u32, budget_ms: f64) -> (Option<Rc<Plan>>, u32) {
        let Ok(search) = &mut self.search else {
            return (None, 0);
        };
        if self.outcome.is_some() || max_steps == 0 {
            return (None, 0);
        }
        let mut found = None;
        let mut steps = 0;
        let slice = run_slice(u64::MAX, budget_ms, &mut now_ms, || {
            match search.advance() {
                Progress::Partial => {}
                Progress::Step(Step::Working(CbsEvent::Root { .. })) => {
                    self.expanded = None;
                    steps += 1;
                }
                Progress::Step(Step::Working(CbsEvent::Expanded { node, .. })) => {
                    self.expanded = Some(node);
                    steps += 1;
                }
                Progress::Step(Step::Finished(outcome)) => {
                    steps += 1;
                    let result = outcome
                        .map(|s: CbsSolution| {
                            Rc::new(plan_from_motions(&self.scenario, &s.motions()))
                        })
                        .map_err(|failure| {
                            PlanFailure::Cbs {
                                failure,
                                names: agent_names(&self.scenario),
                            }
                            .to_string()
                        });
                    found = result.as_ref().ok().cloned();
                    self.outcome = Some(result);
                    return Flow::Stop;
                }
            }
            if steps < max_steps {
                Flow::More
            } else {
                Flow::Stop
            }
        });
        self.elapsed_ms += slice.elapsed_ms;
        (found, steps)
    }

    fn nodes(&self) -> &[CbsNode] {
        self.search.as_ref().map_or(&[], |s| s.nodes())
    }

    /// Steps that took a bypass (a node kept, its robot's path replaced) instead of growing
    /// the tree.
    fn bypasses(&self) -> u32 {
        self.search.as_ref().map_or(0, Ccbs::bypasses)
    }
}

fn robot_name(scenario: &Scenario, i: usize) -> String {
    scenario
        .agents
        .get(i)
        .map_or_else(|| i.to_string(), |a| a.name.to_string())
}

/// "(5.2, 9.8)" or "(5.2, …)": a constraint's interval.
fn interval(c: &Constraint) -> String {
    let hi = c.hi.map_or("…".to_string(), |h| format!("{h:.1}"));
    if c.is_vertex() {
        format!("({:.1}, {hi})", c.lo)
    } else {
        format!("[{:.0}, {hi})", c.lo)
    }
}

/// "R1 ↛ (2.0, 3.0)→(2.5, 3.0) @[5, 9)", "R1 ∉ (2.0, 3.0) @(5.2, 9.8)", or for a positive
/// constraint (disjoint splitting) "R1 → (2.0, 3.0)→(2.5, 3.0) @[5, 9)", for an edge label.
fn constraint_label(scenario: &Scenario, c: &Constraint) -> String {
    let robot = robot_name(scenario, c.agent);
    if c.keep_clear {
        // A keep-clear constraint: clear of another robot's move over [lo, hi].
        return format!(
            "R{robot} ⊥ ({:.1}, {:.1})→({:.1}, {:.1}) @[{:.0}, {}]",
            c.from.x,
            c.from.y,
            c.to.x,
            c.to.y,
            c.lo,
            c.hi.map_or("…".to_string(), |h| format!("{h:.0}"))
        );
    }
    if c.is_vertex() {
        format!(
            "R{robot} ∉ ({:.1}, {:.1}) @{}",
            c.from.x,
            c.from.y,
            interval(c)
        )
    } else {
        format!(
            "R{robot} {} ({:.1}, {:.1})→({:.1}, {:.1}) @{}",
            if c.positive { "→" } else { "↛" },
            c.from.x,
            c.from.y,
            c.to.x,
            c.to.y,
            interval(c)
        )
    }
}

fn constraint_text(scenario: &Scenario, c: &Constraint) -> String {
    let robot = robot_name(scenario, c.agent);
    let until = |h: Option<f64>, unit: &str| {
        h.map_or(" on, for ever".to_string(), |h| format!(" to {unit}{h:.2}"))
    };
    if c.keep_clear {
        return format!(
            "robot {robot} must keep clear of the other robot's move ({:.2}, {:.2}) → ({:.2}, {:.2}) from step {:.0}{}",
            c.from.x,
            c.from.y,
            c.to.x,
            c.to.y,
            c.lo,
            until(c.hi, "step ")
        );
    }
    if c.is_vertex() {
        format!(
            "robot {robot} may not be on ({:.2}, {:.2}) from t = {:.2}{}",
            c.from.x,
            c.from.y,
            c.lo,
            until(c.hi, "t = ")
        )
    } else {
        // A positive constraint (disjoint splitting) obliges the move, a negative one forbids it.
        let (rule, from) = if c.positive {
            ("must start", "at a step from")
        } else {
            ("may not start", "from step")
        };
        format!(
            "robot {robot} {rule} the move ({:.2}, {:.2}) → ({:.2}, {:.2}) {from} {:.0}{} (exclusive)",
            c.from.x,
            c.from.y,
            c.to.x,
            c.to.y,
            c.lo,
            until(c.hi, "")
        )
    }
}

/// Where the conflict happens: midway between the two robots at their closest.
fn conflict_place(c: &Conflict) -> Point {
    c.action_a.position(c.t).lerp(c.action_b.position(c.t), 0.5)
}

fn conflict_text(scenario: &Scenario, c: &Conflict, radius: f64) -> String {
    let at = conflict_place(c);
    format!(
        "robots {} and {} come within {:.3} (less than 2r = {:.2}) at t = {:.2}, near ({:.2}, {:.2})",
        robot_name(scenario, c.a),
        robot_name(scenario, c.b),
        c.distance,
        2.0 * radius,
        c.t,
        at.x,
        at.y
    )
}

fn ct_nodes(scenario: &Scenario, nodes: &[CbsNode]) -> Vec<CtNode> {
    nodes
        .iter()
        .take(DRAWN_NODES)
        .map(|n| CtNode {
            id: n.id,
            parent: n.parent,
            cost: n.cost,
            // A multi-constraint shows its conflicting move and how many similar ones.
            constraint: match n.added.as_slice() {
                [] => String::new(),
                [c] => constraint_label(scenario, c),
                [c, more @ ..] => format!("{} +{}", constraint_label(scenario, c), more.len()),
            },
            title: format!(
                "node {}: cost {}, {}",
                n.id,
                n.cost,
                if n.conflicts.is_empty() {
                    "conflict-free"
                } else {
                    "has a conflict"
                }
            ),
        })
        .collect()
}

#[derive(Properties, PartialEq)]
pub struct ContinuousCbsPanelProps {
    pub scenario: Rc<Scenario>,
    /// The plan found, with the scenario it was planned for, to play back on the main grid.
    pub on_plan: Callback<(Rc<Plan>, Rc<Scenario>)>,
}

#[function_component]
pub fn ContinuousCbsPanel(props: &ContinuousCbsPanelProps) -> Html {
    let settings = use_state(Settings::default);
    let generation = use_state(|| 0u32);
    let running = use_state(|| Run::Paused);
    let picked = use_state(|| None::<u32>);
    let held = use_mut_ref(|| None::<Session>);
    let redraw = use_force_update();

    {
        let mut slot = held.borrow_mut();
        let fresh = slot.as_ref().is_some_and(|s| {
            s.settings == *settings
                && s.generation == *generation
                && (Rc::ptr_eq(&s.scenario, &props.scenario) || *s.scenario == *props.scenario)
        });
        if !fresh {
            *slot = Some(Session::new(&props.scenario, *settings, *generation));
        }
    }

    let found = {
        let on_plan = props.on_plan.clone();
        let held = held.clone();
        move |plan: Option<Rc<Plan>>| {
            if let (Some(plan), Some(s)) = (plan, held.borrow().as_ref()) {
                on_plan.emit((plan, s.scenario.clone()));
            }
        }
    };
    {
        let (held, redraw, running_setter, found) = (
            held.clone(),
            redraw.clone(),
            running.setter(),
            found.clone(),
        );
        use_effect_with(*running, move |&run| {
            let frames = (run != Run::Paused).then(|| {
                let mut steps_left = if run == Run::OneStep { 1 } else { u32::MAX };
                FrameLoop::start(move |_| {
                    let (plan, done) = match held.borrow_mut().as_mut() {
                        Some(s) => {
                            let (plan, steps) = s.advance(steps_left, FRAME_BUDGET_MS);
                            steps_left = steps_left.saturating_sub(steps);
                            (plan, s.is_finished() || steps_left == 0)
                        }
                        None => (None, true),
                    };
                    found(plan);
                    if done {
                        running_setter.set(Run::Paused);
                    }
                    redraw.force_update();
                })
            });
            move || drop(frames)
        });
    }

    let on_algo = {
        let current = *settings;
        let (settings, running, picked) = (settings.setter(), running.setter(), picked.setter());
        Callback::from(move |e: Event| {
            let select: HtmlSelectElement = e.target_unchecked_into();
            if let Ok(algo) = select.value().parse::<usize>() {
                running.set(Run::Paused);
                picked.set(None);
                settings.set(Settings { algo, ..current });
            }
        })
    };
    let number_input = |apply: fn(Settings, u64) -> Settings| {
        let current = *settings;
        let (settings, running, picked) = (settings.setter(), running.setter(), picked.setter());
        Callback::from(move |e: Event| {
            let input: HtmlInputElement = e.target_unchecked_into();
            if let Ok(v) = input.value().trim().parse::<u64>() {
                running.set(Run::Paused);
                picked.set(None);
                settings.set(apply(current, v));
            }
        })
    };
    let on_seed = number_input(|s, v| Settings { seed: v, ..s });
    let on_samples = number_input(|s, v| Settings {
        samples: v.min(u32::MAX as u64) as u32,
        ..s
    });
    let on_limit = number_input(|s, v| Settings {
        node_limit: v.min(u32::MAX as u64) as u32,
        ..s
    });
    let on_step = {
        let running = running.clone();
        Callback::from(move |_: MouseEvent| {
            if *running == Run::Paused {
                running.set(Run::OneStep);
            }
        })
    };
    let on_run = {
        let running = running.clone();
        Callback::from(move |_: MouseEvent| {
            running.set(if *running == Run::ToEnd {
                Run::Paused
            } else {
                Run::ToEnd
            })
        })
    };
    let on_reset = {
        let (generation, running, picked) = (generation.clone(), running.setter(), picked.setter());
        Callback::from(move |_: MouseEvent| {
            running.set(Run::Paused);
            picked.set(None);
            generation.set(generation.wrapping_add(1));
        })
    };
    let on_pick = {
        let picked = picked.setter();
        Callback::from(move |id: u32| picked.set(Some(id)))
    };

    let held_ref = held.borrow();
    let session = held_ref.as_ref().expect("built above");
    let scenario = &props.scenario;
    let nodes = session.nodes();
    let radius = session.settings.params().radius;
    let shown = (*picked)
        .filter(|&id| (id as usize) < nodes.len())
        .or(session.expanded)
        .or_else(|| nodes.len().checked_sub(1).map(|i| i as u32))
        .map(|id| &nodes[id as usize]);
    let status = match (&session.search, &session.outcome) {
        (Err(m), _) => m.clone(),
        (Ok(_), None) if nodes.is_empty() => {
            "not started: Step plans every robot alone (the root)".into()
        }
        (Ok(_), None) => "searching".into(),
        (Ok(_), Some(Ok(_))) => "found a conflict-free plan: it plays on the arena".into(),
        (Ok(_), Some(Err(m))) => m.clone(),
    };
    let finished = session.is_finished();
    let algos: Html = ALGOS
        .iter()
        .enumerate()
        .map(|(i, a)| html! { <option value={i.to_string()} selected={i == settings.algo}>{ *a }</option> })
        .collect();

    html! {
        <section class="panel continuous-cbs-panel" aria-label="Continuous CBS">
            <h2>{ "CBS-RRT / CBS-RRT* constraint tree" }</h2>
            <div class="ccbs-controls">
                <label>{ "Planner " }<select id="ccbs-algo" onchange={on_algo}>{ algos }</select></label>
                <label>{ "Seed " }<input id="ccbs-seed" type="number" min="0" value={settings.seed.to_string()} onchange={on_seed} /></label>
                <label>{ "Samples per stage " }<input id="ccbs-samples" type="number" min="1" value={settings.samples.to_string()} onchange={on_samples} /></label>
                <label>{ "Node limit " }<input id="ccbs-limit" type="number" min="1" value={settings.node_limit.to_string()} onchange={on_limit} /></label>
            </div>
            <div class="ccbs-buttons" role="group" aria-label="Stepping">
                <button id="ccbs-step" onclick={on_step} disabled={finished}
                        title="One high-level step: the root, or one node split on its conflict">{ "Step" }</button>
                <button id="ccbs-run" onclick={on_run} disabled={finished} aria-pressed={(*running == Run::ToEnd).to_string()}>
                    { if *running == Run::ToEnd { "Pause" } else { "Run" } }</button>
                <button id="ccbs-reset" onclick={on_reset}>{ "Reset" }</button>
            </div>
            <p class="ccbs-status" aria-live="polite">
                <span class="ccbs-nodes" data-nodes={nodes.len().to_string()}>{ format!("{} nodes", nodes.len()) }</span>
                <span class="ccbs-bypasses" data-bypasses={session.bypasses().to_string()}
                      title="a bypass keeps the node and replaces one robot's path with an equally short one that conflicts less">
                    { format!(" · {} bypass{}", session.bypasses(), if session.bypasses() == 1 { "" } else { "es" }) }</span>
                { format!(" · {:.0} ms · {status}", session.elapsed_ms) }
            </p>
            if !nodes.is_empty() {
                <div class="ccbs-view">
                    <div class="ccbs-tree">
                        <CtTree tree={Rc::new(ct_nodes(scenario, nodes))} total={nodes.len()}
                                expanded={session.expanded.filter(|&id| (id as usize) < DRAWN_NODES)}
                                picked={*picked} {on_pick} />
                    </div>
                    if let Some(node) = shown {
                        <div class="ccbs-node">
                            { node_view(scenario, node, radius) }
                            { node_details(scenario, node, radius) }
                        </div>
                    }
                </div>
            }
        </section>
    }
}

/// Point in the arena → SVG user units (one per cell, y down).
fn to_svg(height: f64, p: Point) -> (f64, f64) {
    (p.x, height - 1.0 - p.y)
}

fn points(height: f64, motion: &[Point]) -> String {
    motion
        .iter()
        .map(|&p| {
            let (x, y) = to_svg(height, p);
            format!("{x:.3},{y:.3}")
        })
        .collect::<Vec<_>>()
        .join(" ")
}

/// The node's paths on the arena, its conflict in red (each robot's disk at the start of the
/// conflicting step and its move during it) and its constraint disks dashed in the colour of
/// the robot they bind.
fn node_view(scenario: &Scenario, node: &CbsNode, radius: f64) -> Html {
    let grid = &scenario.grid;
    let (w, h) = (grid.width() as f64, grid.height() as f64);
    let walls: Html = grid
        .obstacles()
        .map(|c| {
            let (x, y) = to_svg(h, Point::new(c.x as f64, c.y as f64));
            html! { <rect x={fmt(x - 0.5)} y={fmt(y - 0.5)} width="1.01" height="1.01" fill={WALL}
            shape-rendering="crispEdges" /> }
        })
        .collect();
    let markers: Html = scenario
        .agents
        .iter()
        .enumerate()
        .flat_map(|(i, a)| {
            let style = robot_style(i);
            let marker = move |role: Role, c: planlab::grid::Cell, label: String| {
                let (x, y) = to_svg(h, Point::new(c.x as f64, c.y as f64));
                html! { <Marker {style} {role} cx={x} cy={y} label={label} /> }
            };
            std::iter::once(marker(Role::Start, a.start, a.name.to_string()))
                .chain(
                    a.fetch
                        .iter()
                        .enumerate()
                        .map(move |(k, &f)| marker(Role::Fetch, f, (k + 1).to_string())),
                )
                .chain(std::iter::once(marker(
                    Role::Goal,
                    a.goal,
                    a.name.to_string(),
                )))
        })
        .collect();
    let paths: Html = node
        .motions()
        .iter()
        .enumerate()
        .map(|(i, m)| {
            html! {
                <polyline class="ccbs-path" data-agent={i.to_string()} points={points(h, m)}
                          stroke={robot_style(i).colour} stroke-width="3" stroke-linejoin="round"
                          vector-effect="non-scaling-stroke" fill="none" opacity="0.85" />
            }
        })
        .collect();
    let constraints: Html = node
        .constraints
        .iter()
        .map(|c| {
            let colour = robot_style(c.agent).colour;
            let (x0, y0) = to_svg(h, c.from);
            let (x1, y1) = to_svg(h, c.to);
            if c.is_vertex() {
                html! {
                    <circle class="ccbs-constraint vertex" data-agent={c.agent.to_string()} cx={fmt(x0)} cy={fmt(y0)}
                            r={fmt(radius)} fill="none" stroke={colour}
                            stroke-width="2" stroke-dasharray="4 3" vector-effect="non-scaling-stroke" />
                }
            } else {
                html! {
                    <line class="ccbs-constraint move" data-agent={c.agent.to_string()} x1={fmt(x0)} y1={fmt(y0)}
                          x2={fmt(x1)} y2={fmt(y1)} stroke={colour} stroke-width="3"
                          stroke-dasharray="4 3" vector-effect="non-scaling-stroke" />
                }
            }
        })
        .collect();
    let conflict = node.conflict().map(|c| {
        let robots: Html = [(c.a, c.action_a), (c.b, c.action_b)]
            .iter()
            .map(|&(i, action)| {
                // The robot's disk at the closest approach, on the action it was doing.
                let (x0, y0) = to_svg(h, action.position(c.t));
                let (x1, y1) = to_svg(h, action.to);
                html! {
                    <g data-agent={i.to_string()}>
                        <circle cx={fmt(x0)} cy={fmt(y0)} r={fmt(radius)} fill={CONFLICT} fill-opacity="0.25"
                                stroke={CONFLICT} stroke-width="2" vector-effect="non-scaling-stroke" />
                        <line x1={fmt(x0)} y1={fmt(y0)} x2={fmt(x1)} y2={fmt(y1)} stroke={CONFLICT}
                              stroke-width="4" stroke-linecap="round" vector-effect="non-scaling-stroke" />
                    </g>
                }
            })
            .collect();
        html! { <g class="ccbs-conflict" data-t={c.t.to_string()}>{ robots }</g> }
    });
    html! {
        <svg class="ccbs-arena" role="img" aria-label={format!("Paths of constraint-tree node {}", node.id)}
             data-node={node.id.to_string()}
             viewBox={format!("-0.7 -0.7 {:.1} {:.1}", w + 0.4, h + 0.4)} preserveAspectRatio="xMidYMid meet">
            <rect x="-0.5" y="-0.5" width={w.to_string()} height={h.to_string()} fill={FLOOR}
                  stroke={WALL} stroke-width="0.06" />
            { walls }
            <g opacity="0.5">{ markers }</g>
            { constraints }
            { paths }
            { conflict }
        </svg>
    }
}

fn node_details(scenario: &Scenario, node: &CbsNode, radius: f64) -> Html {
    html! {
        <div class="node-details ccbs-details" data-node={node.id.to_string()}>
            <p><strong>{ format!("Node {}", node.id) }</strong>
               { format!(" · cost {} (time steps, summed over robots)", node.cost) }
               { node.parent.map(|p| format!(" · child of node {p}")).unwrap_or_default() }</p>
            if let Some(c) = &node.conflict() {
                <p class="node-conflict">{ format!("conflict: {}", conflict_text(scenario, c, radius)) }</p>
            } else {
                <p class="node-conflict none">{ "no conflict: the robots keep at least 2r apart at all times" }</p>
            }
            if node.constraints.is_empty() {
                <p class="note">{ "no constraints (the root: every robot planned alone)" }</p>
            } else {
                <ul class="constraints">
                    { for node.constraints.iter().map(|c| html! { <li>{ constraint_text(scenario, c) }</li> }) }
                </ul>
            }
        </div>
    }
}
