//! The planner comparator: runs several continuous planners on one scenario with one seed
//! and lays the results side by side: a table (path length, planning time, tree nodes,
//! smoothness as total turning angle) and an SVG with one panel per planner (obstacles,
//! starts, fetch points, goals, paths, trees). The clock is passed in, since library code
//! never reads one (`Instant` natively, `performance.now()` in the browser).

use super::alone::PlanAlone;
use super::ccbs::{Ccbs, Progress};
use super::geometry::Point;
use super::{alone_search, cbs_result, cbs_search, ContinuousAlgo, Params, PlanFailure, Stats};
use crate::palette::robot_colour;
use crate::plan::Plan;
use crate::scenario::Scenario;
use crate::stepper::{Step, Stepper};
use std::collections::VecDeque;
use std::fmt::Write;

/// One planner's result.
#[derive(Clone, Debug)]
pub struct Entry {
    /// The planner that ran.
    pub algo: ContinuousAlgo,
    /// Its wall-clock planning time in milliseconds, by the clock passed in.
    pub millis: f64,
    /// The plan and its figures, or why there is none.
    pub result: Result<(Plan, Stats), String>,
}

/// Runs each of `algos` on `scenario`; `now_ms` reads a clock in milliseconds.
pub fn compare(
    scenario: &Scenario,
    algos: &[ContinuousAlgo],
    params: &Params,
    seed: u64,
    now_ms: &mut dyn FnMut() -> f64,
) -> Vec<Entry> {
    Comparison::new(scenario.clone(), algos, *params, seed, now_ms).run_to_end()
}

/// The comparison as a stepper, so that the page can spread it over frames: one step is one
/// piece of one planner's work — a CBS planner's roadmap piece, low-level search or node
/// ([`Ccbs::advance`]), or 64 tree samples of RRT / RRT* planning each
/// robot alone ([`PlanAlone`]; a whole plan at 10 000 samples per stage was a 100 ms
/// frame) — and the step that finishes a planner carries its [`Entry`]. A planner's time is
/// the sum of its steps' times on the clock `C` (the page's frames in between are not
/// counted), so it matches what [`compare`] measures in one go. The clock only measures:
/// what is planned never depends on it, as with every stepper.
pub struct Comparison<C> {
    scenario: Scenario,
    pending: VecDeque<ContinuousAlgo>,
    /// The planner being stepped, with the time spent on it so far.
    current: Option<(ContinuousAlgo, Search, f64)>,
    entries: Vec<Entry>,
    params: Params,
    seed: u64,
    clock: C,
}

/// Tree samples in one piece of RRT / RRT* work: a fraction of a millisecond, so a frame's
/// budget is kept, and few enough clock reads that they do not add to the time measured.
const SAMPLES_PER_PIECE: u64 = 64;

/// A planner's search, stepped.
enum Search {
    /// The CBS planners: the robots planned together.
    Together(Box<Ccbs>),
    /// RRT and RRT*: each robot on its own.
    Alone(Box<PlanAlone>),
}

impl Search {
    /// One piece of work; the planner's result once it has finished.
    fn advance(&mut self, scenario: &Scenario) -> Option<Result<(Plan, Stats), PlanFailure>> {
        match self {
            Search::Together(cbs) => match cbs.advance() {
                Progress::Step(Step::Finished(outcome)) => Some(cbs_result(scenario, cbs, outcome)),
                Progress::Step(Step::Working(_)) | Progress::Partial => None,
            },
            Search::Alone(alone) => alone.run_steps(SAMPLES_PER_PIECE),
        }
    }
}

impl<C: FnMut() -> f64> Comparison<C> {
    /// Compares `algos` in that order on `scenario`, with `params` and `seed` for each.
    pub fn new(
        scenario: Scenario,
        algos: &[ContinuousAlgo],
        params: Params,
        seed: u64,
        clock: C,
    ) -> Self {
        Comparison {
            scenario,
            pending: algos.iter().cloned().collect(),
            current: None,
            entries: Vec::new(),
            params,
            seed,
            clock,
        }
    }

    /// The entries of the planners finished so far, in order.
    pub fn entries(&self) -> &[Entry] {
        &self.entries
    }

    /// The planners not finished yet, the one being stepped first.
    pub fn pending(&self) -> impl Iterator<Item = &ContinuousAlgo> {
        self.current
            .iter()
            .map(|(algo, ..)| algo)
            .chain(&self.pending)
    }

    fn record(
        &mut self,
        algo: ContinuousAlgo,
        millis: f64,
        result: Result<(Plan, Stats), PlanFailure>,
    ) -> Entry {
        let entry = Entry {
            algo,
            millis,
            result: result.map_err(|e| e.to_string()),
        };
        self.entries.push(entry.clone());
        entry
    }
}

impl<C: FnMut() -> f64> Stepper for Comparison<C> {
    /// The planner finished by this step, if one was.
    type Event = Option<Entry>;
    type Outcome = Vec<Entry>;

    fn step(&mut self) -> Step<Option<Entry>, Vec<Entry>> {
        let started = (self.clock)();
        if let Some((algo, mut search, spent)) = self.current.take() {
            let finished = search.advance(&self.scenario);
            let spent = spent + (self.clock)() - started;
            return match finished {
                Some(result) => Step::Working(Some(self.record(algo, spent, result))),
                None => {
                    self.current = Some((algo, search, spent));
                    Step::Working(None)
                }
            };
        }
        let Some(algo) = self.pending.pop_front() else {
            return Step::Finished(self.entries.clone());
        };
        let search = match algo.stage_choice() {
            Some(choice) => cbs_search(&self.scenario, &choice, &self.params, self.seed)
                .map(|cbs| Search::Together(Box::new(cbs))),
            None => alone_search(&self.scenario, &algo, &self.params, self.seed)
                .map(|alone| Search::Alone(Box::new(alone))),
        };
        let spent = (self.clock)() - started;
        match search {
            Ok(search) => {
                self.current = Some((algo, search, spent));
                Step::Working(None)
            }
            Err(failure) => Step::Working(Some(self.record(algo, spent, Err(failure)))),
        }
    }
}

/// A plain-text table, one row per planner.
pub fn table(entries: &[Entry]) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "{:<14} {:>10} {:>10} {:>8} {:>9} {:>12} {:>9}",
        "planner", "length", "time ms", "nodes", "samples", "turning deg", "CBS nodes"
    );
    for e in entries {
        match &e.result {
            Ok((_, s)) => {
                let _ = writeln!(
                    out,
                    "{:<14} {:>10.3} {:>10.1} {:>8} {:>9} {:>12.1} {:>9}",
                    e.algo.name(),
                    s.path_length,
                    e.millis,
                    s.nodes,
                    s.samples,
                    s.turning.to_degrees(),
                    s.cbs_nodes
                );
            }
            Err(why) => {
                let _ = writeln!(out, "{:<14} failed: {why}", e.algo.name());
            }
        }
    }
    out
}

/// Pixels per panel side.
const PANEL: f64 = 320.0;
const MARGIN: f64 = 12.0;
const TITLE: f64 = 36.0;

/// Side-by-side plots, one panel per planner.
pub fn svg(scenario: &Scenario, entries: &[Entry]) -> String {
    let (w, h) = (scenario.grid.width() as f64, scenario.grid.height() as f64);
    let cell = (PANEL - 2.0 * MARGIN) / w.max(h);
    let panel_w = w * cell + 2.0 * MARGIN;
    let panel_h = h * cell + 2.0 * MARGIN + TITLE;
    let total_w = panel_w * entries.len().max(1) as f64;
    let mut out = String::new();
    let _ = writeln!(
        out,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{total_w:.0}" height="{panel_h:.0}" viewBox="0 0 {total_w:.1} {panel_h:.1}" font-family="sans-serif">"#
    );
    let _ = writeln!(out, r#"<rect width="100%" height="100%" fill="white"/>"#);
    for (k, e) in entries.iter().enumerate() {
        let ox = k as f64 * panel_w + MARGIN;
        let oy = TITLE + MARGIN;
        // Cell (x, y) centre → pixels; y up in the arena, down in SVG.
        let px = |p: Point| (ox + (p.x + 0.5) * cell, oy + (h - 0.5 - p.y) * cell);
        let _ = writeln!(out, r#"<g id="panel-{}">"#, e.algo.name());
        let title = match &e.result {
            Ok((_, s)) => format!(
                "{}: length {:.2}, {:.0} ms, {} nodes, turning {:.0}°",
                e.algo.name(),
                s.path_length,
                e.millis,
                s.nodes,
                s.turning.to_degrees()
            ),
            Err(_) => format!("{}: failed", e.algo.name()),
        };
        let _ = writeln!(
            out,
            r#"<text x="{ox:.1}" y="{:.1}" font-size="11">{}</text>"#,
            TITLE - 12.0,
            xml_escape(&title)
        );
        let _ = writeln!(
            out,
            r##"<rect x="{ox:.1}" y="{oy:.1}" width="{:.1}" height="{:.1}" fill="#fafafa" stroke="black"/>"##,
            w * cell,
            h * cell
        );
        for c in scenario.grid.obstacles() {
            let (x, y) = px(Point::new(c.x as f64 - 0.5, c.y as f64 + 0.5));
            let _ = writeln!(
                out,
                r##"<rect x="{x:.1}" y="{y:.1}" width="{cell:.1}" height="{cell:.1}" fill="#444"/>"##
            );
        }
        match &e.result {
            Ok((plan, stats)) => {
                let mut d = String::new();
                for t in &stats.trees {
                    for &(a, b) in &t.edges {
                        let ((x0, y0), (x1, y1)) = (px(a), px(b));
                        let _ = write!(d, "M{x0:.1} {y0:.1}L{x1:.1} {y1:.1}");
                    }
                }
                if !d.is_empty() {
                    let _ = writeln!(
                        out,
                        r##"<path d="{d}" stroke="#9ab" stroke-width="0.4" fill="none"/>"##
                    );
                }
                for (i, a) in plan.agents.iter().enumerate() {
                    let colour = robot_colour(i);
                    let pts: Vec<String> = a
                        .waypoints
                        .iter()
                        .map(|wp| {
                            let (x, y) = px(Point::new(wp.x, wp.y));
                            format!("{x:.1},{y:.1}")
                        })
                        .collect();
                    let _ = writeln!(
                        out,
                        r#"<polyline points="{}" stroke="{colour}" stroke-width="2.5" fill="none"/>"#,
                        pts.join(" ")
                    );
                }
            }
            Err(why) => {
                let _ = writeln!(
                    out,
                    r##"<text x="{:.1}" y="{:.1}" font-size="10" fill="#b00">{}</text>"##,
                    ox + 4.0,
                    oy + 14.0,
                    xml_escape(&truncate(why, 60))
                );
            }
        }
        for (i, agent) in scenario.agents.iter().enumerate() {
            let colour = robot_colour(i);
            let centre = |c: crate::grid::Cell| px(Point::new(c.x as f64, c.y as f64));
            let (sx, sy) = centre(agent.start);
            let _ = writeln!(
                out,
                r#"<circle cx="{sx:.1}" cy="{sy:.1}" r="{:.1}" fill="{colour}"/>"#,
                cell * 0.25
            );
            for &f in &agent.fetch {
                let (fx, fy) = centre(f);
                let s = cell * 0.22;
                let _ = writeln!(
                    out,
                    r#"<rect x="{:.1}" y="{:.1}" width="{:.1}" height="{:.1}" fill="none" stroke="{colour}" stroke-width="2" transform="rotate(45 {fx:.1} {fy:.1})"/>"#,
                    fx - s,
                    fy - s,
                    2.0 * s,
                    2.0 * s
                );
            }
            let (gx, gy) = centre(agent.goal);
            let s = cell * 0.25;
            let _ = writeln!(
                out,
                r#"<path d="M{:.1} {:.1}L{:.1} {:.1}M{:.1} {:.1}L{:.1} {:.1}" stroke="{colour}" stroke-width="2.5"/>"#,
                gx - s,
                gy - s,
                gx + s,
                gy + s,
                gx - s,
                gy + s,
                gx + s,
                gy - s
            );
        }
        let _ = writeln!(out, "</g>");
    }
    out.push_str("</svg>\n");
    out
}

fn truncate(s: &str, n: usize) -> String {
    if s.chars().count() <= n {
        s.to_owned()
    } else {
        s.chars().take(n).chain("…".chars()).collect()
    }
}

fn xml_escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::continuous::plan;
    use crate::continuous::test_support::lab_grid;
    use crate::grid::Cell;
    use crate::scenario::Agent;

    #[test]
    fn stepping_a_comparison_gives_each_planners_own_plan_a_piece_at_a_time() {
        let scenario = Scenario::new(
            lab_grid(),
            vec![
                Agent::new(1, Cell::new(9, 9), Cell::new(3, 0)),
                Agent::new(2, Cell::new(0, 9), Cell::new(6, 0)),
            ],
        );
        let params = Params {
            samples: 600,
            ..Params::default()
        };
        let algos = [ContinuousAlgo::CbsRrt, ContinuousAlgo::Rrt];
        let mut comparison = Comparison::new(scenario.clone(), &algos, params, 3, || 0.0);
        assert_eq!(comparison.pending().count(), 2);
        // The steps each planner took, and the planners in the order they finished.
        let (mut steps, mut finished) = (vec![0], Vec::new());
        let entries = loop {
            *steps.last_mut().unwrap() += 1;
            match comparison.step() {
                Step::Working(Some(entry)) => {
                    finished.push(entry.algo.clone());
                    steps.push(0);
                }
                Step::Working(None) => {}
                Step::Finished(entries) => break entries,
            }
        };
        // CBS over RRT took many pieces (roadmaps, low-level searches, nodes), not one; RRT
        // a piece per 64 of its 2 × 600 tree samples (two robots, one stage each).
        assert!(steps[0] > 4, "{steps:?} steps");
        assert_eq!(steps[1], (2 * 600usize).div_ceil(64), "{steps:?} steps");
        assert_eq!(finished, algos);
        assert_eq!(comparison.pending().count(), 0);
        for (entry, algo) in entries.iter().zip(&algos) {
            let alone = plan(&scenario, algo, &params, 3).map(|(p, _)| p);
            assert_eq!(
                entry.result.as_ref().map(|(p, _)| p).ok(),
                alone.as_ref().ok(),
                "{}",
                algo.name()
            );
        }
    }

    #[test]
    fn compares_planners_in_a_table_and_side_by_side() {
        let scenario = Scenario::new(
            lab_grid(),
            vec![Agent::new(1, Cell::new(9, 9), Cell::new(6, 0)).with_fetch(vec![Cell::new(9, 6)])],
        );
        let params = Params {
            samples: 800,
            ..Params::default()
        };
        let algos = [ContinuousAlgo::Rrt, ContinuousAlgo::RrtStar];
        let mut tick = 0.0;
        let mut clock = || {
            tick += 1.0;
            tick
        };
        let entries = compare(&scenario, &algos, &params, 2, &mut clock);
        let t = table(&entries);
        assert_eq!(t.lines().count(), 3, "{t}");
        assert!(t.lines().nth(2).unwrap().starts_with("rrt-star"), "{t}");
        let (Ok((_, rrt)), Ok((_, star))) = (&entries[0].result, &entries[1].result) else {
            panic!("both planners found a path: {t}");
        };
        assert!(
            star.path_length < rrt.path_length,
            "RRT* shortens RRT's path"
        );
        let s = svg(&scenario, &entries);
        assert_eq!(s.matches("<g id=\"panel-").count(), 2);
        assert_eq!(s.matches("<polyline").count(), 2);
        assert_eq!(
            s.matches("fill=\"#444\"").count(),
            2 * scenario.grid.obstacle_count()
        );
    }
}
