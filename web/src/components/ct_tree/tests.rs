//! The constraint tree's scene, view and picture, in headless Chromium (the front end's
//! unit tests run there: a plain #[test] is never run on wasm32).

use super::canvas::{draw, hit, Drawn, Hit, Marks, Scene, Towards, View, BOX_HEIGHT, TOP_ROOM_PX};
use super::CtNode;
use std::collections::BTreeSet;
use wasm_bindgen::JsCast;
use wasm_bindgen_test::wasm_bindgen_test as test;

wasm_bindgen_test::wasm_bindgen_test_configure!(run_in_browser);

/// A CBS-shaped tree: the root split into 1 and 2, node 1 into 3 and 4, node 3 into 5 and 6.
fn tree() -> Vec<CtNode> {
    let parents = [None, Some(0), Some(0), Some(1), Some(1), Some(3), Some(3)];
    parents
        .iter()
        .enumerate()
        .map(|(id, &parent)| CtNode {
            id: id as u32,
            parent,
            cost: 10 + id as u64,
            constraint: parent.map_or_else(String::new, |_| format!("R1 ∉ (0, {id}) @{id}")),
            title: format!("node {id}"),
        })
        .collect()
}

fn ids(scene: &Scene) -> Vec<u32> {
    scene.nodes.iter().map(|n| n.id).collect()
}

#[test]
fn folding_a_node_hides_its_subtree_and_counts_it() {
    let tree = tree();
    let open = Scene::new(&tree, &BTreeSet::new());
    assert_eq!(ids(&open), [0, 1, 2, 3, 4, 5, 6]);
    let below: Vec<usize> = open.nodes.iter().map(|n| n.below).collect();
    assert_eq!(below, [6, 4, 0, 2, 0, 0, 0]);
    let folded = Scene::new(&tree, &BTreeSet::from([1]));
    assert_eq!(ids(&folded), [0, 1, 2]);
    assert!(folded.nodes[1].folded);
    assert_eq!(folded.nodes[1].below, 4, "the fold says how many it hides");
    assert!(folded.width < open.width && folded.height < open.height);
}

#[test]
fn the_keyboard_cursor_moves_to_parent_child_and_row_neighbours() {
    let scene = Scene::new(&tree(), &BTreeSet::new());
    let id = |k: Option<usize>| k.map(|k| scene.nodes[k].id);
    let at = |id: u32| scene.find(id).unwrap();
    assert_eq!(id(scene.step(at(0), Towards::Parent)), None);
    assert_eq!(id(scene.step(at(0), Towards::Child)), Some(1));
    assert_eq!(id(scene.step(at(1), Towards::Right)), Some(2));
    assert_eq!(id(scene.step(at(2), Towards::Left)), Some(1));
    assert_eq!(id(scene.step(at(2), Towards::Right)), None);
    assert_eq!(id(scene.step(at(4), Towards::Left)), Some(3));
    assert_eq!(id(scene.step(at(6), Towards::Parent)), Some(3));
    assert_eq!(id(scene.step(at(2), Towards::Child)), None, "a leaf");
}

#[test]
fn the_view_moves_only_for_a_point_out_of_view_and_centres_what_fits() {
    let wide: Vec<CtNode> = (0..40)
        .map(|id| CtNode {
            id,
            parent: (id > 0).then_some(0),
            cost: 1,
            constraint: "R1 ∉ (1, 2) @3".into(),
            title: String::new(),
        })
        .collect();
    let scene = Scene::new(&wide, &BTreeSet::new());
    let size = (400.0, 200.0);
    let view = View {
        origin: (0.0, 0.0),
        scale: 40.0,
    };
    // In view (with room): it stays across; down, the scene fits under the zoom buttons'
    // band, so it is placed just below it.
    let top = TOP_ROOM_PX / 40.0;
    let stays = view.showing(&scene, (4.0, 2.0), 2.0, size);
    assert_eq!(stays.origin, (0.0, -top));
    // Far right: centred on it.
    let last = scene.nodes.last().unwrap();
    let moved = view.showing(&scene, (last.x, last.y), 2.0, size);
    assert!((moved.origin.0 - (last.x - 5.0)).abs() < 1e-9);
    // The scene is 3.85 units high: it fits down the 4 units below the band.
    assert_eq!(moved.origin.1, -top);
    // A scene narrower than the canvas is centred across.
    let small = Scene::new(&tree()[..1], &BTreeSet::new());
    let centred = view.showing(&small, (small.nodes[0].x, small.nodes[0].y), 2.0, size);
    assert!((centred.origin.0 - (small.width - 10.0) / 2.0).abs() < 1e-9);
    // Fit: the whole scene, centred, as large as fits.
    let fitted = View::fitting(&scene, size, (0.01, 3.0 * 40.0));
    let (left, upper) = fitted.to_screen((0.0, 0.0));
    let (right, bottom) = fitted.to_screen((scene.width, scene.height));
    assert!(left >= -1e-9 && upper >= TOP_ROOM_PX - 1e-9);
    assert!(right <= 400.0 + 1e-9 && bottom <= 200.0 + 1e-9);
    assert!((right - left - 400.0).abs() < 1e-9 || (bottom - upper - 160.0).abs() < 1e-9);
    // Zooming keeps the point under the pointer where it is.
    let zoomed = view.zoomed(80.0, (100.0, 50.0));
    let (a, b) = (
        zoomed.to_layout((100.0, 50.0)),
        view.to_layout((100.0, 50.0)),
    );
    assert!((a.0 - b.0).abs() < 1e-9 && (a.1 - b.1).abs() < 1e-9);
}

/// A canvas of `width` × `height` CSS px in the page, for drawing on.
fn canvas(width: u32, height: u32) -> web_sys::HtmlCanvasElement {
    let document = web_sys::window().unwrap().document().unwrap();
    let canvas: web_sys::HtmlCanvasElement =
        document.create_element("canvas").unwrap().unchecked_into();
    canvas
        .set_attribute(
            "style",
            &format!("display: block; width: {width}px; height: {height}px"),
        )
        .unwrap();
    document.body().unwrap().append_child(&canvas).unwrap();
    canvas
}

#[test]
fn what_is_drawn_is_what_clicks_find() {
    let tree = tree();
    let scene = Scene::new(&tree, &BTreeSet::new());
    let el = canvas(600, 300);
    let view = View {
        origin: (-1.0, 0.0),
        scale: 40.0,
    };
    let marks = Marks {
        expanded: Some(3),
        shown: Some(3),
        solution: Some(6),
        focal: vec![],
        ring: Some(2),
    };
    let drawn: Drawn = draw(&el, (600.0, 300.0), &tree, &scene, &view, &marks);
    assert_eq!((drawn.width, drawn.height), (600.0, 300.0));
    let dpr = web_sys::window().unwrap().device_pixel_ratio();
    assert_eq!(
        el.width(),
        (600.0 * dpr).round() as u32,
        "drawn at the screen's density"
    );
    assert_eq!(drawn.boxes.len(), 7);
    assert_eq!(drawn.edges.len(), 6);
    assert_eq!(drawn.folds.len(), 3, "one fold button per split node");
    let b = |id: u32| drawn.boxes.iter().find(|b| b.id == id).unwrap();
    assert!(b(3).expanded && b(3).shown && !b(2).expanded);
    assert!(b(6).solution && b(6).head.ends_with('✓') && b(6).title.ends_with("(the solution)"));
    assert!(b(2).ring && !b(1).ring);
    assert!(b(0).text, "40 px per unit is legible");
    assert_eq!(b(0).h, BOX_HEIGHT * 40.0);
    // The middle of a box picks it; its fold button folds; between boxes, nothing.
    assert_eq!(
        hit(&drawn, (b(4).x + b(4).w / 2.0, b(4).y + b(4).h / 2.0)),
        Some(Hit::Node(4))
    );
    let fold = drawn.folds.iter().find(|f| f.node == 1).unwrap();
    assert_eq!(hit(&drawn, (fold.x, fold.y)), Some(Hit::Fold(1)));
    assert_eq!(hit(&drawn, (b(0).x - 5.0, b(0).y)), None);
    // Zoomed far out the boxes are drawn without their text.
    let far = draw(
        &el,
        (600.0, 300.0),
        &tree,
        &scene,
        &View {
            origin: (0.0, 0.0),
            scale: 4.0,
        },
        &marks,
    );
    assert!(far.boxes.iter().all(|b| !b.text));
    el.remove();
}
