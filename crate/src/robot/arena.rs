//! The real arena: a perspective transform (homography) between the simulation's grid frame
//! and the camera frame where the ArUco corner markers are seen, computed as OpenCV's
//! `getPerspectiveTransform` does (the same 8 × 8 linear system), and its inverse.
//!
//! Markers id500 (top left), id501 (top right), id502 (bottom right) and id503 (bottom left)
//! are mapped by default to the simulation points (-1, 10), (10, 10), (10, -1), (-1, -1), as
//! in the lab; both sides can be edited.

use crate::plan::{AgentPlan, Coords, Plan, Waypoint};
use crate::robot::collision::Point;
use nalgebra::{Matrix3, SMatrix, SVector, Vector3};

/// The corner markers' ids, in the order used everywhere here: TL, TR, BR, BL.
pub const CORNER_IDS: [u32; 4] = [500, 501, 502, 503];

/// Where the lab puts the corner markers in simulation (grid) coordinates.
pub const LAB_SIM_CORNERS: [Point; 4] = [(-1.0, 10.0), (10.0, 10.0), (10.0, -1.0), (-1.0, -1.0)];

/// The homography H with dst ~ H·src for four point pairs, normalised so H₂₂ = 1, as
/// OpenCV's getPerspectiveTransform. `None` if the points are degenerate.
pub fn perspective_transform(src: &[Point; 4], dst: &[Point; 4]) -> Option<Matrix3<f64>> {
    // u = (a x + b y + c) / (g x + h y + 1), v = (d x + e y + f) / (g x + h y + 1), each
    // multiplied out into a linear equation in (a..h): OpenCV's row layout.
    let mut a = SMatrix::<f64, 8, 8>::zeros();
    let mut b = SVector::<f64, 8>::zeros();
    for i in 0..4 {
        let ((x, y), (u, v)) = (src[i], dst[i]);
        let r = i;
        a.row_mut(r)
            .copy_from_slice(&[x, y, 1.0, 0.0, 0.0, 0.0, -x * u, -y * u]);
        b[r] = u;
        a.row_mut(r + 4)
            .copy_from_slice(&[0.0, 0.0, 0.0, x, y, 1.0, -x * v, -y * v]);
        b[r + 4] = v;
    }
    let h = a.lu().solve(&b)?;
    if !h.iter().all(|c| c.is_finite()) {
        return None;
    }
    Some(Matrix3::new(
        h[0], h[1], h[2], h[3], h[4], h[5], h[6], h[7], 1.0,
    ))
}

/// Applies a homography to a point.
pub fn apply(h: &Matrix3<f64>, p: Point) -> Point {
    let q = h * Vector3::new(p.0, p.1, 1.0);
    (q.x / q.z, q.y / q.z)
}

/// The lab's real arena: the four corner markers in both frames and the perspective transforms
/// between them.
#[derive(Clone, Debug, PartialEq)]
pub struct Arena {
    /// Corner markers as the camera sees them (metres), TL, TR, BR, BL.
    pub real: [Point; 4],
    /// The same corners in simulation (grid) coordinates.
    pub sim: [Point; 4],
    to_real: Matrix3<f64>,
    to_sim: Matrix3<f64>,
}

impl Arena {
    /// The arena whose markers sit at `real` in the camera frame (m) and at `sim` in the
    /// simulation's; fails if a point is not finite or three corners of a side lie on one line.
    pub fn new(real: [Point; 4], sim: [Point; 4]) -> Result<Arena, String> {
        for (side, pts) in [("marker", &real), ("simulation", &sim)] {
            if let Some(i) = pts
                .iter()
                .position(|p| !(p.0.is_finite() && p.1.is_finite()))
            {
                return Err(format!(
                    "{side} corner id{} is not a finite point",
                    CORNER_IDS[i]
                ));
            }
            // Any three corners on one line leave the transform undefined.
            for skip in 0..4 {
                let three: Vec<Point> = (0..4).filter(|&k| k != skip).map(|k| pts[k]).collect();
                let area = (three[1].0 - three[0].0) * (three[2].1 - three[0].1)
                    - (three[1].1 - three[0].1) * (three[2].0 - three[0].0);
                let scale = three
                    .iter()
                    .map(|p| p.0.abs().max(p.1.abs()))
                    .fold(1e-12, f64::max);
                if area.abs() <= 1e-9 * scale * scale {
                    let ids: Vec<String> = (0..4)
                        .filter(|&k| k != skip)
                        .map(|k| format!("id{}", CORNER_IDS[k]))
                        .collect();
                    return Err(format!(
                        "{side} corners {} lie on one line; check the marker positions",
                        ids.join(", ")
                    ));
                }
            }
        }
        let degenerate = || "the corners do not define a perspective transform".to_string();
        let to_real = perspective_transform(&sim, &real).ok_or_else(degenerate)?;
        let to_sim = perspective_transform(&real, &sim).ok_or_else(degenerate)?;
        Ok(Arena {
            real,
            sim,
            to_real,
            to_sim,
        })
    }

    /// The lab's setup: markers seen at `real`, mapped to [`LAB_SIM_CORNERS`].
    pub fn lab(real: [Point; 4]) -> Result<Arena, String> {
        Arena::new(real, LAB_SIM_CORNERS)
    }

    /// The 3 × 3 homography from simulation to camera coordinates.
    pub fn sim_to_real_matrix(&self) -> &Matrix3<f64> {
        &self.to_real
    }

    /// The 3 × 3 homography from camera to simulation coordinates (the inverse of the other).
    pub fn real_to_sim_matrix(&self) -> &Matrix3<f64> {
        &self.to_sim
    }

    /// The camera-frame point (m) of the simulation point `sim`.
    pub fn to_real(&self, sim: Point) -> Point {
        apply(&self.to_real, sim)
    }

    /// The simulation point of the camera-frame point `real` (m).
    pub fn to_sim(&self, real: Point) -> Point {
        apply(&self.to_sim, real)
    }

    /// Metres per simulation unit: the mean ratio of the four sides' lengths, so a rollout
    /// can run at the real arena's scale.
    pub fn cell_size_m(&self) -> f64 {
        self.side_ratios().sum::<f64>() / 4.0
    }

    /// The shortest and longest metres per simulation unit along the four sides: equal for
    /// a square marker set, apart for a skewed one.
    pub fn cell_size_range_m(&self) -> (f64, f64) {
        self.side_ratios()
            .fold((f64::INFINITY, 0.0), |(lo, hi), r| (lo.min(r), hi.max(r)))
    }

    /// Each side's length in metres over its length in simulation units.
    fn side_ratios(&self) -> impl Iterator<Item = f64> + '_ {
        let side = |p: &[Point; 4], k: usize| {
            let (a, b) = (p[k], p[(k + 1) % 4]);
            (a.0 - b.0).hypot(a.1 - b.1)
        };
        (0..4).map(move |k| side(&self.real, k) / side(&self.sim, k))
    }

    /// The plan's waypoints in the camera frame (floats, times kept), for the robots.
    pub fn plan_to_real(&self, plan: &Plan) -> Plan {
        Plan {
            coords: Coords::Continuous,
            agents: plan
                .agents
                .iter()
                .map(|a| AgentPlan {
                    name: a.name.clone(),
                    waypoints: a
                        .waypoints
                        .iter()
                        .map(|w| {
                            let (x, y) = self.to_real((w.x, w.y));
                            Waypoint { t: w.t, x, y }
                        })
                        .collect(),
                })
                .collect(),
        }
    }
}

/// Reads corner positions from pasted text: either a small YAML file
///
/// ```yaml
/// id500: [-0.52, 0.41]          # or {x: -0.52, y: 0.41}; keys 500 or "id500" alike
/// id501: [0.55, 0.43]
/// id502: [0.57, -0.38]
/// id503: [-0.50, -0.40]
/// ```
///
/// optionally as `real:` and `sim:` sections to move the simulation side too, or the `x:` /
/// `y:` lines of the four markers' pose messages (`rostopic echo /id500/aruco_single/pose`),
/// in the order TL, TR, BR, BL unless an `id500`…`id503` line comes before each. Returns
/// (real, sim) corners; sim is the lab's default unless given.
pub fn parse_markers(text: &str) -> Result<([Point; 4], [Point; 4]), String> {
    // Read as YAML only what passes the readers' guard (one document, shallow nesting, few
    // aliases), so a hostile file cannot stall the parser; pasted pose messages, whose
    // `---` separators make several documents, are read line by line below.
    crate::io::guard::check_size(text.len()).map_err(|e| e.to_string())?;
    let yaml = crate::io::guard::prepare(text)
        .ok()
        .and_then(|t| serde_yaml::from_str::<serde_yaml::Value>(t).ok());
    if let Some(value) = yaml {
        if let Some(map) = value.as_mapping() {
            let has = |k: &str| map.contains_key(serde_yaml::Value::from(k));
            if has("real") {
                let real = corners_from_yaml(&map[&serde_yaml::Value::from("real")], "real")?;
                let sim = match map.get(serde_yaml::Value::from("sim")) {
                    Some(s) => corners_from_yaml(s, "sim")?,
                    None => LAB_SIM_CORNERS,
                };
                return Ok((real, sim));
            }
            if map.keys().any(|k| marker_id(k).is_some()) {
                return Ok((corners_from_yaml(&value, "")?, LAB_SIM_CORNERS));
            }
        }
    }
    Ok((corners_from_pose_lines(text)?, LAB_SIM_CORNERS))
}

fn marker_id(key: &serde_yaml::Value) -> Option<usize> {
    let n = match key {
        serde_yaml::Value::Number(n) => n.as_u64()?,
        serde_yaml::Value::String(s) => s.strip_prefix("id").unwrap_or(s).parse().ok()?,
        _ => return None,
    };
    CORNER_IDS.iter().position(|&id| id as u64 == n)
}

fn corners_from_yaml(value: &serde_yaml::Value, section: &str) -> Result<[Point; 4], String> {
    let at = |id: u32| {
        if section.is_empty() {
            format!("id{id}")
        } else {
            format!("{section}.id{id}")
        }
    };
    let map = value
        .as_mapping()
        .ok_or_else(|| format!("{section}: expected a mapping of id500..id503 to [x, y]"))?;
    let mut found: [Option<Point>; 4] = [None; 4];
    for (k, v) in map {
        let Some(i) = marker_id(k) else {
            return Err(format!(
                "{}: unknown marker {k:?}; expected id500, id501, id502 or id503",
                if section.is_empty() {
                    "markers"
                } else {
                    section
                }
            ));
        };
        let number = |v: Option<&serde_yaml::Value>| v.and_then(serde_yaml::Value::as_f64);
        let point = match v {
            serde_yaml::Value::Sequence(s) if s.len() == 2 => {
                number(s.first()).zip(number(s.get(1)))
            }
            serde_yaml::Value::Mapping(m) => number(m.get("x")).zip(number(m.get("y"))),
            _ => None,
        };
        found[i] = Some(point.ok_or_else(|| {
            format!(
                "{}: expected [x, y] or {{x: .., y: ..}} numbers",
                at(CORNER_IDS[i])
            )
        })?);
    }
    let mut out = [(0.0, 0.0); 4];
    for i in 0..4 {
        out[i] = found[i].ok_or_else(|| format!("{}: missing", at(CORNER_IDS[i])))?;
    }
    Ok(out)
}

fn corners_from_pose_lines(text: &str) -> Result<[Point; 4], String> {
    let uses_position = text.lines().any(|l| l.trim() == "position:");
    let mut in_position = !uses_position;
    let mut current_id: Option<usize> = None;
    let mut pending_x: Option<(f64, usize)> = None;
    let mut points: Vec<(Option<usize>, Point, usize)> = Vec::new();
    for (n, line) in text.lines().enumerate() {
        let line_no = n + 1;
        let t = line.trim();
        if let Some(i) = CORNER_IDS
            .iter()
            .position(|id| t.contains(&format!("id{id}")))
        {
            current_id = Some(i);
            continue;
        }
        if uses_position && t.ends_with(':') && !t.contains(' ') {
            in_position = t == "position:";
            continue;
        }
        if !in_position {
            continue;
        }
        let value = |rest: &str| {
            rest.trim()
                .parse::<f64>()
                .map_err(|_| format!("line {line_no}: {:?} is not a number", rest.trim()))
        };
        if let Some(rest) = t.strip_prefix("x:") {
            pending_x = Some((value(rest)?, line_no));
        } else if let Some(rest) = t.strip_prefix("y:") {
            let y = value(rest)?;
            let Some((x, _)) = pending_x.take() else {
                return Err(format!(
                    "line {line_no}: a y: line without an x: line before it"
                ));
            };
            points.push((current_id.take(), (x, y), line_no));
        }
    }
    if let Some((_, line)) = pending_x {
        return Err(format!(
            "line {line}: an x: line without a y: line after it"
        ));
    }
    if points.len() != 4 {
        return Err(format!(
            "found {} marker positions (x:/y: pairs); expected 4, for id500, id501, id502, id503",
            points.len()
        ));
    }
    let mut out: [Option<Point>; 4] = [None; 4];
    let named = points.iter().any(|p| p.0.is_some());
    for (k, (id, p, line)) in points.iter().enumerate() {
        let slot = if named {
            id.ok_or_else(|| {
                format!("line {line}: this position has no id500..id503 line before it")
            })?
        } else {
            k
        };
        if out[slot].is_some() {
            return Err(format!(
                "line {line}: id{} is given twice",
                CORNER_IDS[slot]
            ));
        }
        out[slot] = Some(*p);
    }
    Ok(out.map(|p| p.expect("four distinct slots for four points")))
}

#[cfg(test)]
// The OpenCV reference values are pasted digit for digit as numpy printed them.
#[allow(clippy::excessive_precision)]
mod tests {
    use super::*;

    /// Marker positions exactly representable in f32, because OpenCV takes float32 points.
    const REAL: [Point; 4] = [
        (-0.5234375, 0.4140625),
        (0.5546875, 0.4296875),
        (0.5703125, -0.3828125),
        (-0.501953125, -0.404296875),
    ];

    // Computed once with OpenCV 5.1.0 (python: cv2.getPerspectiveTransform(sim, real) and
    // cv2.perspectiveTransform); the tests need no OpenCV.
    const OPENCV_SIM_TO_REAL: [[f64; 3]; 3] = [
        [
            9.7840242142018224e-02,
            -1.6992470060685839e-03,
            -4.0572155587089137e-01,
        ],
        [
            1.6982824663093609e-03,
            7.4182332441142307e-02,
            -3.2834330749883661e-01,
        ],
        [6.6479048020032347e-04, -4.8434734986023572e-04, 1.0],
    ];
    const OPENCV_REAL_TO_SIM: [[f64; 3]; 3] = [
        [
            1.0194778596574784e+01,
            2.6109109597317315e-01,
            4.2219689479719111e+00,
        ],
        [
            -2.6395641512822843e-01,
            1.3512087914079329e+01,
            4.3295108294959368e+00,
        ],
        [-6.9052383488991858e-03, 6.3709730971945964e-03, 1.0],
    ];
    const OPENCV_SIM_POINTS: [(Point, Point); 6] = [
        ((0.0, 0.0), (-0.40572155587089137, -0.3283433074988366)),
        ((9.0, 9.0), (0.4588023108261008, 0.35400732296256027)),
        ((3.0, 7.0), (-0.12426904553206873, 0.19630191624293067)),
        ((4.5, 2.25), (0.030677885549610952, -0.15349886800243925)),
        ((-1.0, 10.0), (-0.5234374999999999, 0.4140625000000001)),
        ((10.0, -1.0), (0.5703124999999997, -0.38281250000000006)),
    ];
    const OPENCV_REAL_POINTS: [(Point, Point); 3] = [
        ((0.0, 0.0), (4.221968947971911, 4.329510829495937)),
        ((0.25, -0.125), (6.755068093567973, 2.5810218317686666)),
        ((-0.4, 0.3), (0.2213503820764274, 8.449233230759964)),
    ];

    #[test]
    fn matches_opencv_get_perspective_transform() {
        let arena = Arena::lab(REAL).unwrap();
        for (m, want) in [
            (arena.sim_to_real_matrix(), OPENCV_SIM_TO_REAL),
            (arena.real_to_sim_matrix(), OPENCV_REAL_TO_SIM),
        ] {
            for r in 0..3 {
                for c in 0..3 {
                    let tol = 1e-9 * want[r][c].abs().max(1.0);
                    assert!(
                        (m[(r, c)] - want[r][c]).abs() < tol,
                        "H[{r}][{c}] = {}",
                        m[(r, c)]
                    );
                }
            }
        }
        for (sim, real) in OPENCV_SIM_POINTS {
            let got = arena.to_real(sim);
            assert!(
                (got.0 - real.0).abs() < 1e-9 && (got.1 - real.1).abs() < 1e-9,
                "{got:?}"
            );
        }
        for (real, sim) in OPENCV_REAL_POINTS {
            let got = arena.to_sim(real);
            assert!(
                (got.0 - sim.0).abs() < 1e-9 && (got.1 - sim.1).abs() < 1e-9,
                "{got:?}"
            );
        }
    }

    #[test]
    fn the_inverse_undoes_the_transform() {
        let arena = Arena::lab(REAL).unwrap();
        for x in -1..=10 {
            for y in -1..=10 {
                let p = (x as f64, y as f64);
                let back = arena.to_sim(arena.to_real(p));
                assert!((back.0 - p.0).abs() < 1e-9 && (back.1 - p.1).abs() < 1e-9);
            }
        }
        // About 1.08 m across and 0.82 m up for 11 units each: 8.6 cm per unit on average.
        let s = arena.cell_size_m();
        assert!((0.085..0.087).contains(&s), "{s}");
    }

    #[test]
    fn collinear_corners_are_refused() {
        let mut bad = REAL;
        bad[2] = (0.0, 0.0);
        bad[1] = (1.0, 1.0);
        bad[3] = (-1.0, -1.0);
        let err = Arena::lab(bad).unwrap_err();
        assert!(err.contains("lie on one line"), "{err}");
    }

    #[test]
    fn markers_from_yaml_in_either_shape() {
        let (real, sim) = parse_markers(
            "id500: [-0.5234375, 0.4140625]\n501: {x: 0.5546875, y: 0.4296875}\n\
             id502: [0.5703125, -0.3828125]\n\"id503\": [-0.501953125, -0.404296875]\n",
        )
        .unwrap();
        assert_eq!(real, REAL);
        assert_eq!(sim, LAB_SIM_CORNERS);
        let (_, sim) = parse_markers(
            "real: {id500: [0, 1], id501: [1, 1], id502: [1, 0], id503: [0, 0]}\n\
             sim: {id500: [0, 9], id501: [9, 9], id502: [9, 0], id503: [0, 0]}\n",
        )
        .unwrap();
        assert_eq!(sim[1], (9.0, 9.0));
        assert_eq!(
            parse_markers("id500: [0, 1]\nid501: [1, 1]\nid502: [1, 0]\n").unwrap_err(),
            "id503: missing"
        );
        assert_eq!(
            parse_markers("id500: [0, a]\nid501: [1, 1]\nid502: [1, 0]\nid503: [0,0]\n")
                .unwrap_err(),
            "id500: expected [x, y] or {x: .., y: ..} numbers"
        );
    }

    #[test]
    fn markers_from_pasted_pose_messages() {
        let one = |id: u32, x: f64, y: f64| {
            format!(
                "/id{id}/aruco_single/pose\nheader:\n  seq: 1\n  frame_id: \"camera\"\npose:\n  \
                 position:\n    x: {x}\n    y: {y}\n    z: 1.2\n  orientation:\n    x: 0.7\n    \
                 y: -0.1\n    z: 0.0\n    w: 0.7\n---\n"
            )
        };
        // Out of order, but each with its id line.
        let text = [
            one(502, REAL[2].0, REAL[2].1),
            one(500, REAL[0].0, REAL[0].1),
            one(503, REAL[3].0, REAL[3].1),
            one(501, REAL[1].0, REAL[1].1),
        ]
        .concat();
        assert_eq!(parse_markers(&text).unwrap().0, REAL);
        // Bare x:/y: lines, in TL, TR, BR, BL order.
        let bare = "x: 0\ny: 1\nx: 1\ny: 1\nx: 1\ny: 0\nx: 0\ny: 0\n";
        assert_eq!(parse_markers(bare).unwrap().0[2], (1.0, 0.0));
        assert_eq!(
            parse_markers("x: 0\ny: 1\nx: 1\n").unwrap_err(),
            "line 3: an x: line without a y: line after it"
        );
        assert_eq!(
            parse_markers("x: 0\ny: 1\n").unwrap_err(),
            "found 1 marker positions (x:/y: pairs); expected 4, for id500, id501, id502, id503"
        );
    }

    #[test]
    fn plans_are_exported_as_floats_with_times_kept() {
        let arena = Arena::lab(REAL).unwrap();
        let plan = Plan::from_cell_paths(
            &[crate::scenario::AgentName::Int(1)],
            &[vec![
                crate::grid::Cell::new(0, 0),
                crate::grid::Cell::new(9, 9),
            ]],
        );
        let real = arena.plan_to_real(&plan);
        assert_eq!(real.coords, Coords::Continuous);
        let w = real.agents[0].waypoints[1];
        assert_eq!(w.t, 1);
        assert!((w.x - 0.4588023108261008).abs() < 1e-9);
    }
}
