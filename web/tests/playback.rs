//! Play-back state and the positions it draws, in headless Chromium (wasm-bindgen-test).

use planlab::grid::{Cell, Grid};
use planlab::plan::{AgentPlan, Plan};
use planlab::scenario::{AgentName, Scenario};
use planlab_web::playback::{figures, position, trail, Playback, PlaybackAction, SPEEDS};
use std::rc::Rc;
use wasm_bindgen_test::*;

wasm_bindgen_test_configure!(run_in_browser);

fn plan() -> Plan {
    let names = [AgentName::Int(1), AgentName::Int(2)];
    Plan::from_cell_paths(
        &names,
        &[
            vec![
                Cell::new(0, 0),
                Cell::new(1, 0),
                Cell::new(1, 1),
                Cell::new(1, 1),
            ],
            vec![Cell::new(3, 3), Cell::new(3, 3), Cell::new(2, 3)],
        ],
    )
}

fn shown() -> Playback {
    Playback::default().apply(PlaybackAction::Show {
        plan: Rc::new(plan()),
        source: "p".into(),
        scenario: Rc::new(Scenario::new(Grid::new(4, 4).unwrap(), vec![])),
    })
}

#[wasm_bindgen_test]
fn robots_move_in_straight_lines_between_waypoints_and_stay_at_the_end() {
    let p = plan();
    let a: &AgentPlan = &p.agents[0];
    assert_eq!(position(a, 0.0), Some((0.0, 0.0)));
    assert_eq!(position(a, 0.5), Some((0.5, 0.0)));
    assert_eq!(position(a, 1.25), Some((1.0, 0.25)));
    assert_eq!(position(a, 99.0), Some((1.0, 1.0)));
    assert_eq!(trail(a, 1.5), vec![(0.0, 0.0), (1.0, 0.0), (1.0, 0.5)]);
    // Sum of costs counts up to the arrival (1 at (1, 1) from t = 2; 2 arrives at t = 2).
    assert_eq!(figures(&p), (4, 7, 3));
}

#[wasm_bindgen_test]
fn frames_advance_time_at_the_speed_and_stop_at_the_end() {
    let p = shown().apply(PlaybackAction::TogglePlay);
    assert!(p.playing);
    let p = p.apply(PlaybackAction::Frame(1000.0));
    assert_eq!(p.time, 0.0, "the first frame only starts the clock");
    let p = p.apply(PlaybackAction::Frame(1200.0));
    assert!((p.time - 0.2 * SPEEDS[2]).abs() < 1e-9, "{}", p.time);
    // A long gap (a hidden tab) counts as a quarter second at most.
    let p = p.apply(PlaybackAction::Frame(60_000.0));
    assert!((p.time - 0.45).abs() < 1e-9, "{}", p.time);
    let mut p = p;
    for k in 0..40 {
        p = p.apply(PlaybackAction::Frame(60_000.0 + 200.0 * f64::from(k + 1)));
    }
    assert_eq!(p.time, 3.0);
    assert!(!p.playing, "play-back stops at the end");
    // Play at the end starts over.
    let again = p.apply(PlaybackAction::TogglePlay);
    assert!(again.playing);
    assert_eq!(again.time, 0.0);
}

#[wasm_bindgen_test]
fn steps_go_to_whole_time_steps_and_seek_is_clamped() {
    let p = shown().apply(PlaybackAction::Seek(1.4));
    assert_eq!(p.apply(PlaybackAction::Step(1)).time, 2.0);
    assert_eq!(p.apply(PlaybackAction::Step(-1)).time, 1.0);
    let at_two = p.apply(PlaybackAction::Seek(2.0));
    assert_eq!(at_two.apply(PlaybackAction::Step(1)).time, 3.0);
    assert_eq!(at_two.apply(PlaybackAction::Step(-1)).time, 1.0);
    assert_eq!(p.apply(PlaybackAction::Seek(-5.0)).time, 0.0);
    assert_eq!(p.apply(PlaybackAction::Seek(50.0)).time, 3.0);
    assert_eq!(p.apply(PlaybackAction::Reset).time, 0.0);
    let fastest = (0..20).fold(p.clone(), |p, _| p.apply(PlaybackAction::Faster));
    assert_eq!(fastest.speed(), *SPEEDS.last().unwrap());
    // Without a plan there is nothing to play.
    assert!(
        !Playback::default()
            .apply(PlaybackAction::TogglePlay)
            .playing
    );
}
