//! VirtualHome environment-graph importer: a small hand-written fixture and malformed inputs.

use nopa::world::vh::{import_vh, VhError, VhImport};
use nopa::world::{FurnId, Placement, RoomId, RoomKind, Scene, Vec2};

const SMALL: &str = include_str!("../fixtures/vh_small.json");

fn small() -> VhImport {
    match import_vh(SMALL) {
        Ok(i) => i,
        Err(e) => panic!("fixture failed to import: {e}"),
    }
}

fn furn(imp: &VhImport, class: &str) -> FurnId {
    let ids = imp.scene.apartment.furniture_named(class);
    assert_eq!(ids.len(), 1, "expected exactly one {class}, got {ids:?}");
    ids[0]
}

fn place_of(imp: &VhImport, class: &str) -> Placement {
    let objs: Vec<_> = imp.scene.object_ids().filter(|&o| imp.scene.class(o) == class).collect();
    assert_eq!(objs.len(), 1, "expected exactly one {class} object");
    imp.state.objects[objs[0].index()]
}

fn err(json: &str) -> String {
    match import_vh(json) {
        Ok(_) => panic!("expected an error for {json}"),
        Err(e) => e.to_string(),
    }
}

fn has_line(imp: &VhImport, line: &str) -> bool {
    imp.report.skipped.iter().any(|l| l == line)
}

#[test]
fn fixture_rooms_and_doors() {
    let imp = small();
    let apt = &imp.scene.apartment;
    assert_eq!(apt.name(), "VirtualHome import");
    assert_eq!(imp.report.rooms, ["kitchen (11)", "livingroom (20)", "bedroom (30)", "bathroom (40)"]);
    let kinds: Vec<RoomKind> = apt.rooms().iter().map(|r| r.kind).collect();
    assert_eq!(kinds, [RoomKind::Kitchen, RoomKind::Livingroom, RoomKind::Bedroom, RoomKind::Bathroom]);
    // x = VH x, y = VH z.
    let k = apt.rooms()[0].rect;
    assert_eq!([k.x0, k.y0, k.x1, k.y1], [-3.0, -3.0, 3.0, 3.0]);
    let b = apt.rooms()[2].rect;
    assert_eq!([b.x0, b.y0, b.x1, b.y1], [3.0, 3.0, 9.0, 9.0]);

    // door + doorjamb merged, one snapped from z 3.1 onto the wall, one exterior dropped,
    // the bathroom joined through the shared wall.
    assert_eq!(imp.report.doors, 3);
    let doors: Vec<([u16; 2], Vec2)> =
        apt.doors().iter().map(|d| ([d.rooms[0].0, d.rooms[1].0], d.at)).collect();
    assert_eq!(
        doors,
        [([0, 1], Vec2::new(3.0, 0.0)), ([1, 2], Vec2::new(6.0, 3.0)), ([0, 3], Vec2::new(0.0, 3.0))]
    );
    assert!(has_line(&imp, "1 door nodes merged into a door node within 0.5 m"), "{:?}", imp.report.skipped);
    assert!(has_line(&imp, "1 doors not on a wall between two rooms (exterior doors)"));
    assert!(has_line(&imp, "1 doors added in the middle of shared walls to connect rooms"));
}

#[test]
fn fixture_furniture() {
    let imp = small();
    let apt = &imp.scene.apartment;
    assert_eq!(imp.report.furniture, 11);
    assert_eq!(apt.furniture().len(), 11);
    let classes: Vec<&str> = apt.furniture().iter().map(|f| f.class.as_str()).collect();
    assert_eq!(
        classes,
        [
            "fridge",
            "kitchentable",
            "dishwasher",
            "kitchencabinet",
            "stove",
            "sofa",
            "coffeetable",
            "bed",
            "cabinet",
            "bathroomcabinet",
            "toilet"
        ]
    );
    assert_eq!(imp.report.furniture_by_class.get("fridge"), Some(&1));
    assert_eq!(imp.report.furniture_by_class.values().sum::<usize>(), 11);
    let flags = |c: &str| {
        let f = apt.furn(furn(&imp, c)).expect("furniture");
        (f.surface, f.container, f.openable)
    };
    assert_eq!(flags("fridge"), (false, true, true));
    assert_eq!(flags("kitchentable"), (true, false, false));
    assert_eq!(flags("dishwasher"), (false, true, true));
    // No properties: furniture_caps fallback.
    assert_eq!(flags("kitchencabinet"), (false, true, true));
    assert_eq!(flags("sofa"), (true, false, false));
    // SURFACES + CAN_OPEN, container from its class.
    assert_eq!(flags("stove"), (true, true, true));
    assert_eq!(flags("cabinet"), (true, true, true));
    assert_eq!(flags("toilet"), (false, true, true));

    let fridge = apt.furn(furn(&imp, "fridge")).expect("fridge");
    assert_eq!(fridge.room, RoomId(0));
    let r = fridge.rect;
    for (got, want) in [(r.x0, -2.9), (r.y0, -2.9), (r.x1, -2.1), (r.y1, -2.1)] {
        assert!((got - want).abs() < 1e-12, "fridge footprint {r:?}");
    }
    assert_eq!(fridge.stand, None);
    let toilet = apt.furn(furn(&imp, "toilet")).expect("toilet");
    assert_eq!(toilet.room, RoomId(3));
    assert!((toilet.rect.width() - 0.2).abs() < 1e-12 && (toilet.rect.height() - 0.2).abs() < 1e-12);
    assert_eq!(apt.furn(furn(&imp, "sofa")).map(|f| f.room), Some(RoomId(1)));
    assert_eq!(apt.furn(furn(&imp, "bed")).map(|f| f.room), Some(RoomId(2)));

    for c in [
        "floor",
        "wall",
        "ceiling",
        "tv",
        "lightswitch",
        "kitchencounterdrawer",
        "garbagecan",
        "ceilinglamp",
        "door",
    ] {
        assert!(apt.furniture_named(c).is_empty(), "{c} should not be furniture");
    }
    assert!(has_line(&imp, "2 garbagecan/clothespile nodes dropped (as the O-WAH episode loader does)"));
    assert!(has_line(&imp, "4 floor/wall/ceiling/window nodes ignored"));
    assert!(has_line(
        &imp,
        "3 furniture nodes that are neither surface nor container (kitchencounterdrawer 1, lightswitch 1, tv 1)"
    ));
    assert!(has_line(&imp, "1 non-grabbable nodes that are not furniture ignored (Lamps 1)"));
    assert!(has_line(&imp, "1 furniture footprints enlarged to at least 0.2 m"));
}

#[test]
fn fixture_objects_and_state() {
    let imp = small();
    let f = |c: &str| furn(&imp, c);
    assert_eq!(imp.report.objects, 11);
    assert_eq!(imp.scene.num_objects(), 11);
    assert_eq!(place_of(&imp, "plate"), Placement::On(f("kitchentable")));
    assert_eq!(place_of(&imp, "apple"), Placement::In(f("fridge")));
    // ON kitchentable and INSIDE fridge: INSIDE wins.
    assert_eq!(place_of(&imp, "salmon"), Placement::In(f("fridge")));
    assert_eq!(place_of(&imp, "remotecontrol"), Placement::On(f("sofa")));
    assert_eq!(place_of(&imp, "waterglass"), Placement::In(f("dishwasher")));
    assert_eq!(place_of(&imp, "cupcake"), Placement::On(f("coffeetable")));
    assert_eq!(place_of(&imp, "book"), Placement::In(f("cabinet")));
    assert_eq!(place_of(&imp, "chips"), Placement::In(f("kitchencabinet")));
    assert_eq!(place_of(&imp, "condimentbottle"), Placement::On(f("stove")));
    assert_eq!(place_of(&imp, "toothbrush"), Placement::On(f("bathroomcabinet")));
    // ON a container-only fridge: placed inside it.
    assert_eq!(place_of(&imp, "cellphone"), Placement::In(f("fridge")));
    for c in ["cutleryfork", "pillow", "pudding", "wineglass", "clothespile"] {
        assert!(imp.scene.object_ids().all(|o| imp.scene.class(o) != c), "{c} should be skipped");
    }
    assert_eq!(imp.report.objects_by_class.get("apple"), Some(&1));
    assert_eq!(imp.report.objects_by_class.values().sum::<usize>(), 11);
    for line in [
        "1 objects ON/INSIDE another object",
        "1 objects ON/INSIDE furniture that was not kept",
        "1 objects with no ON/INSIDE furniture parent",
        "1 objects only ON dishwasher/kitchencounterdrawer/mousemat (edges dropped as O-WAH clean_house_obj does)",
        "1 objects ON container-only furniture placed INSIDE it",
        "2 BETWEEN edges ignored",
        "3 CLOSE edges ignored",
        "1 FACING edges ignored",
    ] {
        assert!(has_line(&imp, line), "missing {line:?} in {:?}", imp.report.skipped);
    }

    // Open states: OPEN only counts for openables.
    let open: Vec<&str> = (0..imp.state.open.len())
        .filter(|&i| imp.state.open[i])
        .map(|i| imp.scene.apartment.furniture()[i].class.as_str())
        .collect();
    assert_eq!(open, ["dishwasher", "cabinet"]);

    // Both agents in the kitchen (character 1), 0.6 m apart around its centre.
    for (a, x) in imp.state.agents.iter().zip([-0.3, 0.3]) {
        assert_eq!(a.room, RoomId(0));
        assert_eq!(a.pos, Vec2::new(x, 0.0));
        assert_eq!(a.near, None);
    }
    assert_eq!(imp.state.step, 0);
    assert!(imp.state.validate(&imp.scene).is_ok());

    // The scene is a valid scene file: it survives a JSON round trip.
    let text = serde_json::to_string(&imp.scene).expect("serialise");
    let back: Scene = serde_json::from_str(&text).expect("deserialise");
    assert_eq!(back, imp.scene);
    // The report serialises.
    let rep = serde_json::to_value(&imp.report).expect("report");
    assert_eq!(rep["objects"], 11);
}

#[test]
fn wrapped_graph_form() {
    let plain = small();
    let wrapped = format!("{{\"instruction\": [], \"graph\": {SMALL}}}");
    let imp = import_vh(&wrapped).expect("wrapped form imports");
    assert_eq!(imp.scene, plain.scene);
    assert_eq!(imp.state, plain.state);
    assert_eq!(imp.report.skipped, plain.report.skipped);
}

/// A two-room graph: `rooms` gives (id, class, [cx, cz, sx, sz]).
fn graph(rooms: &[(i64, &str, [f64; 4])], extra_nodes: &str, edges: &str) -> String {
    let mut nodes: Vec<String> = rooms
        .iter()
        .map(|(id, c, b)| {
            format!(
                r#"{{"id": {id}, "class_name": "{c}", "category": "Rooms", "bounding_box": {{"center": [{}, 1.25, {}], "size": [{}, 2.5, {}]}}}}"#,
                b[0], b[1], b[2], b[3]
            )
        })
        .collect();
    if !extra_nodes.is_empty() {
        nodes.push(extra_nodes.to_string());
    }
    format!(r#"{{"nodes": [{}], "edges": [{edges}]}}"#, nodes.join(", "))
}

#[test]
fn minimal_graph_and_room_names() {
    // Touching rooms without door nodes are joined through their shared wall; no objects
    // or furniture is fine.
    let g =
        graph(&[(5, "living_room", [0.0, 0.0, 4.0, 4.0]), (6, "dining_room", [4.0, 0.0, 4.0, 4.0])], "", "");
    let imp = import_vh(&g).expect("imports");
    assert_eq!(imp.report.rooms, ["livingroom (5)", "livingroom (6)"]);
    assert!(has_line(&imp, "room 5 \"living_room\" imported as livingroom"), "{:?}", imp.report.skipped);
    assert!(has_line(&imp, "room 6 \"dining_room\" imported as livingroom"));
    assert!(has_line(&imp, "no character node; agents start in livingroom (5)"));
    assert_eq!(imp.report.doors, 1);
    assert_eq!(imp.scene.apartment.doors()[0].at, Vec2::new(2.0, 0.0));
    assert_eq!((imp.report.furniture, imp.report.objects), (0, 0));
    let kid = graph(&[(5, "kids_bedroom", [0.0, 0.0, 4.0, 4.0])], "", "");
    let imp = import_vh(&kid).expect("imports");
    assert_eq!(imp.scene.apartment.rooms()[0].kind, RoomKind::Bedroom);
    // Missing properties/states and unknown fields are fine.
    let g = graph(
        &[(5, "kitchen", [0.0, 0.0, 4.0, 4.0])],
        r#"{"id": 7, "class_name": "fridge", "category": "Appliances", "whatever": {"x": 1}, "bounding_box": {"center": [1, 1, 1], "size": [0.5, 2, 0.5]}},
           {"id": 8, "class_name": "apple", "properties": ["GRABBABLE"]}"#,
        r#"{"from_id": 7, "relation_type": "INSIDE", "to_id": 5}, {"from_id": 8, "relation_type": "INSIDE", "to_id": 7, "weight": 3}"#,
    );
    let imp = import_vh(&g).expect("imports");
    assert_eq!(imp.report.furniture, 1);
    assert_eq!(imp.state.objects, [Placement::In(FurnId(0))]);
}

#[test]
fn error_invalid_json() {
    let m = err("{\"nodes\": [");
    assert!(m.contains("not a valid VirtualHome graph JSON"), "{m}");
    assert!(m.contains("line 1"), "{m}");
    let m = err("not json at all");
    assert!(m.contains("not a valid VirtualHome graph JSON"), "{m}");
    let m = err("[1, 2, 3]");
    assert!(m.contains("not a valid VirtualHome graph JSON"), "{m}");
    let m = err(r#"{"nodes": [{"id": "one", "class_name": "kitchen"}], "edges": []}"#);
    assert!(m.contains("invalid type") && m.contains("line 1"), "{m}");
}

#[test]
fn error_missing_lists() {
    let m = err(r#"{"edges": []}"#);
    assert!(m.contains("\"nodes\""), "{m}");
    let m = err(r#"{"nodes": []}"#);
    assert!(m.contains("\"edges\""), "{m}");
    let m = err(r#"{"graph": {"edges": []}}"#);
    assert!(m.contains("\"nodes\""), "{m}");
    let m = err(r#"{}"#);
    assert!(m.contains("\"nodes\""), "{m}");
}

#[test]
fn error_bad_nodes_and_edges() {
    let m = err(r#"{"nodes": [{"class_name": "kitchen"}], "edges": []}"#);
    assert!(m.contains("node #0") && m.contains("\"id\""), "{m}");
    let m = err(r#"{"nodes": [{"id": 3}], "edges": []}"#);
    assert!(m.contains("node #0") && m.contains("\"class_name\""), "{m}");
    let m = err(r#"{"nodes": [{"id": 3, "class_name": "a"}, {"id": 3, "class_name": "b"}], "edges": []}"#);
    assert!(m.contains("node id 3 appears twice"), "{m}");
    let room = [(5, "kitchen", [0.0, 0.0, 4.0, 4.0])];
    let m = err(&graph(&room, "", r#"{"from_id": 5, "relation_type": "ON", "to_id": 999}"#));
    assert!(m.contains("edge #0") && m.contains("unknown node id 999") && m.contains("to_id"), "{m}");
    let m = err(&graph(&room, "", r#"{"from_id": 5, "to_id": 5}"#));
    assert!(m.contains("edge #0") && m.contains("relation_type"), "{m}");
}

#[test]
fn error_no_rooms() {
    let m =
        err(r#"{"nodes": [{"id": 1, "class_name": "character", "category": "Characters"}], "edges": []}"#);
    assert!(m.contains("no room nodes"), "{m}");
    let m = err(r#"{"nodes": [], "edges": []}"#);
    assert!(m.contains("no room nodes"), "{m}");
}

#[test]
fn error_room_bounding_box() {
    let m = err(r#"{"nodes": [{"id": 7, "class_name": "kitchen", "category": "Rooms"}], "edges": []}"#);
    assert!(m.contains("room node 7 (kitchen) has no bounding_box"), "{m}");
    let m = err(
        r#"{"nodes": [{"id": 7, "class_name": "kitchen", "category": "Rooms", "bounding_box": {"center": [0, 0], "size": [1, 1, 1]}}], "edges": []}"#,
    );
    assert!(m.contains("room node 7 (kitchen) has an invalid bounding_box"), "{m}");
    let m = err(&graph(&[(7, "kitchen", [0.0, 0.0, 0.0, 4.0])], "", ""));
    assert!(m.contains("room node 7 (kitchen) has an invalid bounding_box"), "{m}");
}

#[test]
fn error_disconnected_rooms() {
    let g = graph(
        &[
            (5, "kitchen", [0.0, 0.0, 4.0, 4.0]),
            (6, "bedroom", [10.0, 0.0, 4.0, 4.0]),
            (8, "bathroom", [14.0, 0.0, 4.0, 4.0]),
        ],
        "",
        "",
    );
    let m = err(&g);
    assert!(m.contains("bedroom (6), bathroom (8)") && m.contains("kitchen (5)"), "{m}");
    assert!(matches!(import_vh(&g), Err(VhError::Disconnected { .. })));
}

#[test]
fn truncated_inputs_never_panic() {
    for k in (0..SMALL.len()).step_by(37) {
        assert!(import_vh(&SMALL[..k]).is_err(), "prefix of {k} bytes imported");
    }
    // Odd but well-formed values.
    for g in [
        "null",
        "\"nodes\"",
        r#"{"nodes": null, "edges": null}"#,
        r#"{"nodes": [{"id": 1, "class_name": "kitchen", "category": "Rooms", "bounding_box": null}], "edges": []}"#,
        r#"{"nodes": [{"id": 1, "class_name": "kitchen", "category": "Rooms", "bounding_box": {"center": [0, 0, 0], "size": [1e308, 1, 1e308]}}], "edges": []}"#,
        r#"{"nodes": [{"id": 1, "class_name": " ", "category": "Rooms"}], "edges": []}"#,
    ] {
        let _ = import_vh(g);
    }
}

/// `SMALL` with extra `(from, relation, to)` edges.
fn small_with_edges(extra: &[(i64, &str, i64)]) -> String {
    let mut g: serde_json::Value = serde_json::from_str(SMALL).expect("fixture parses");
    let edges = g["edges"].as_array_mut().expect("edges");
    for &(f, r, t) in extra {
        edges.push(serde_json::json!({"from_id": f, "relation_type": r, "to_id": t}));
    }
    g.to_string()
}

fn cycle_ids(json: &str) -> Vec<i64> {
    match import_vh(json) {
        Err(VhError::ContainmentCycle { ids, .. }) => ids,
        Err(e) => panic!("expected a containment cycle, got: {e}"),
        Ok(_) => panic!("expected a containment cycle, got an import"),
    }
}

/// A kitchen (5) with a kitchentable (7), a kitchencabinet (8), a plate (9) and an apple (10)
/// and the given ON/INSIDE edges on top of the two furniture being INSIDE the kitchen.
fn kitchen(edges: &str) -> String {
    let extra = r#"{"id": 7, "class_name": "kitchentable", "category": "Furniture", "properties": ["SURFACES"], "bounding_box": {"center": [1, 0.4, 1], "size": [1, 0.8, 1]}},
        {"id": 8, "class_name": "kitchencabinet", "category": "Furniture", "properties": ["CONTAINERS", "CAN_OPEN"], "bounding_box": {"center": [-1, 0.4, 1], "size": [1, 0.8, 1]}},
        {"id": 9, "class_name": "plate", "category": "Props", "properties": ["GRABBABLE", "SURFACES"]},
        {"id": 10, "class_name": "apple", "category": "Food", "properties": ["GRABBABLE"]}"#;
    let base = r#"{"from_id": 7, "relation_type": "INSIDE", "to_id": 5}, {"from_id": 8, "relation_type": "INSIDE", "to_id": 5}"#;
    let edges = if edges.is_empty() { base.to_string() } else { format!("{base}, {edges}") };
    graph(&[(5, "kitchen", [0.0, 0.0, 4.0, 4.0])], extra, &edges)
}

#[test]
fn error_containment_cycle_of_two() {
    // Furniture and object: used to import with the table's INSIDE-plate edge silently dropped.
    let g = kitchen(
        r#"{"from_id": 9, "relation_type": "ON", "to_id": 7}, {"from_id": 7, "relation_type": "INSIDE", "to_id": 9}"#,
    );
    assert_eq!(cycle_ids(&g), [7, 9]);
    assert_eq!(
        err(&g),
        "ON/INSIDE edges form a containment cycle: node 7 (kitchentable) INSIDE node 9 (plate) ON node 7 (kitchentable)"
    );
    // Two pieces of furniture.
    let g = kitchen(
        r#"{"from_id": 8, "relation_type": "INSIDE", "to_id": 7}, {"from_id": 7, "relation_type": "ON", "to_id": 8}"#,
    );
    assert_eq!(cycle_ids(&g), [7, 8]);
    let m = err(&g);
    assert!(m.contains("node 7 (kitchentable)") && m.contains("node 8 (kitchencabinet)"), "{m}");
    // Two objects, and a node inside itself.
    let g = kitchen(
        r#"{"from_id": 9, "relation_type": "INSIDE", "to_id": 10}, {"from_id": 10, "relation_type": "ON", "to_id": 9}"#,
    );
    assert_eq!(cycle_ids(&g), [9, 10]);
    let g = kitchen(r#"{"from_id": 10, "relation_type": "INSIDE", "to_id": 10}"#);
    assert_eq!(cycle_ids(&g), [10]);
    assert!(err(&g).ends_with("node 10 (apple) INSIDE node 10 (apple)"), "{}", err(&g));
    // In the fixture: plate (200) ON kitchentable (101), which is put INSIDE the plate.
    let g = small_with_edges(&[(101, "INSIDE", 200)]);
    assert_eq!(cycle_ids(&g), [101, 200]);
    let m = err(&g);
    assert!(m.contains("node 101 (kitchentable)") && m.contains("node 200 (plate)"), "{m}");
}

#[test]
fn error_containment_cycle_of_three() {
    // plate ON table INSIDE cabinet ON plate; the edges are listed so that the DFS meets the
    // cycle from the plate, yet the message starts at the first node in node order.
    let g = kitchen(
        r#"{"from_id": 9, "relation_type": "ON", "to_id": 7}, {"from_id": 7, "relation_type": "INSIDE", "to_id": 8}, {"from_id": 8, "relation_type": "ON", "to_id": 9}"#,
    );
    assert_eq!(cycle_ids(&g), [7, 8, 9]);
    assert_eq!(
        err(&g),
        "ON/INSIDE edges form a containment cycle: node 7 (kitchentable) INSIDE node 8 (kitchencabinet) \
         ON node 9 (plate) ON node 7 (kitchentable)"
    );
    // In the fixture, behind an acyclic prefix: salmon (203) INSIDE fridge (100) INSIDE
    // pillow (208) ON cupcake (206) INSIDE fridge.
    let g = small_with_edges(&[(100, "INSIDE", 208), (208, "ON", 206), (206, "INSIDE", 100)]);
    assert_eq!(cycle_ids(&g), [100, 208, 206]);
    let m = err(&g);
    for part in ["node 100 (fridge)", "node 208 (pillow)", "node 206 (cupcake)"] {
        assert!(m.contains(part), "{part} missing in {m}");
    }
    assert!(!m.contains("salmon"), "{m}");
}

#[test]
fn acyclic_graphs_import_as_before() {
    // Shared targets reached along several paths (a DAG, not a cycle).
    let g = kitchen(
        r#"{"from_id": 9, "relation_type": "ON", "to_id": 7}, {"from_id": 9, "relation_type": "INSIDE", "to_id": 8},
           {"from_id": 10, "relation_type": "ON", "to_id": 9}, {"from_id": 10, "relation_type": "ON", "to_id": 7},
           {"from_id": 7, "relation_type": "ON", "to_id": 8}, {"from_id": 9, "relation_type": "INSIDE", "to_id": 5}"#,
    );
    let imp = import_vh(&g).expect("a DAG imports");
    assert_eq!(imp.state.objects, [Placement::In(FurnId(1)), Placement::On(FurnId(0))]);
    assert_eq!(imp.report.skipped, ["no character node; agents start in kitchen (5)"]);
    let imp = small();
    assert!(imp.report.skipped.iter().all(|l| !l.contains("cycle")), "{:?}", imp.report.skipped);
}

#[test]
fn cycle_through_ignored_nodes_is_reported() {
    // VH TestScene graphs have overlapping curtains INSIDE each other; both are ignored
    // (Decor), so the import goes on and says so.
    let curtains = r#"{"id": 23, "class_name": "curtains", "category": "Decor", "properties": ["CAN_OPEN", "COVER_OBJECT"]},
        {"id": 24, "class_name": "curtains", "category": "Decor", "properties": ["CAN_OPEN", "COVER_OBJECT"]}"#;
    let edges = r#"{"from_id": 23, "relation_type": "INSIDE", "to_id": 5}, {"from_id": 24, "relation_type": "INSIDE", "to_id": 5},
        {"from_id": 23, "relation_type": "INSIDE", "to_id": 24}, {"from_id": 24, "relation_type": "INSIDE", "to_id": 23}"#;
    let imp = import_vh(&graph(&[(5, "kitchen", [0.0, 0.0, 4.0, 4.0])], curtains, edges)).expect("imports");
    let line = "ON/INSIDE cycles through ignored nodes left as they are \
                (e.g. node 23 (curtains) INSIDE node 24 (curtains) INSIDE node 23 (curtains))";
    assert!(has_line(&imp, line), "{:?}", imp.report.skipped);
    // A cycle through the dropped garbagecan (142) in the fixture: the rest imports as before.
    let plain = small();
    let imp = import_vh(&small_with_edges(&[(142, "INSIDE", 215), (215, "INSIDE", 142)])).expect("imports");
    assert_eq!(imp.scene, plain.scene);
    assert_eq!(imp.state, plain.state);
    assert_eq!(imp.report.skipped.len(), plain.report.skipped.len() + 1);
}
