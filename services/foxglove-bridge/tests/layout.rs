//! The Foxglove layout shipped in `deploy/foxglove/ldvnav-layout.json`
//! refers only to what the bridge serves: every panel of the layout tree is
//! configured, the Map shows LocationFix channels, the 3D panel follows the
//! FrameTransform's child frame, and every Plot or Raw Messages path names
//! a channel and a numeric field of its schema. A renamed field or topic
//! fails here, not in a vehicle team's first hour.
use ldvnav_views::{channel_schema, channels, geo};
use serde_json::Value;

fn layout() -> Value {
    let p = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../deploy/foxglove/ldvnav-layout.json"
    );
    serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap()
}

fn leaves(v: &Value, out: &mut Vec<String>) {
    match v {
        Value::String(s) => out.push(s.clone()),
        Value::Object(m) => {
            for k in ["first", "second"] {
                if let Some(x) = m.get(k) {
                    leaves(x, out);
                }
            }
        }
        _ => panic!("layout tree: {v}"),
    }
}

fn channel(topic: &str) -> (usize, &'static str) {
    let i = channels()
        .iter()
        .position(|c| c.topic == topic)
        .unwrap_or_else(|| panic!("the layout names {topic}, which the bridge does not serve"));
    (i, channels()[i].schema)
}

/// The schema type of `field` (dotted) in channel `topic`.
fn field_type(topic: &str, field: &str) -> String {
    let mut s = channel_schema(channel(topic).0);
    for part in field.split('.') {
        s = s["properties"][part].clone();
        assert!(!s.is_null(), "{topic} has no field {field}");
    }
    s["type"].as_str().unwrap_or_default().to_string()
}

#[test]
fn the_layout_names_only_served_channels_and_numeric_fields() {
    let l = layout();
    let cfg = l["configById"].as_object().unwrap();
    let mut panels = Vec::new();
    leaves(&l["layout"], &mut panels);
    let mut configured: Vec<&String> = cfg.keys().collect();
    let mut used: Vec<&String> = panels.iter().collect();
    configured.sort();
    used.sort();
    assert_eq!(configured, used, "panels in the tree vs configured");

    let (mut plots, mut maps, mut three_d) = (0, 0, 0);
    for (id, c) in cfg {
        match id.split('!').next().unwrap() {
            "Map" => {
                maps += 1;
                let mut topics = vec![c["followTopic"].as_str().unwrap().to_string()];
                topics.extend(c["topicColors"].as_object().unwrap().keys().cloned());
                for t in topics {
                    assert_eq!(channel(&t).1, geo::LOCATION_FIX, "{t}");
                }
            }
            "3D" => {
                three_d += 1;
                assert_eq!(c["followTf"], geo::VEHICLE_FRAME);
                for t in c["topics"].as_object().unwrap().keys() {
                    assert_eq!(channel(t).1, geo::FRAME_TRANSFORM, "{t}");
                }
            }
            "Plot" => {
                for p in c["paths"].as_array().unwrap() {
                    let v = p["value"].as_str().unwrap();
                    let (topic, field) = v.split_once('.').unwrap();
                    let t = field_type(topic, field);
                    assert!(t == "number" || t == "integer", "{v}: {t}");
                    plots += 1;
                }
            }
            "RawMessages" => {
                channel(c["topicPath"].as_str().unwrap());
            }
            other => panic!("unexpected panel {other}"),
        }
    }
    assert_eq!((maps, three_d), (1, 1));
    assert!(plots >= 12, "{plots} plot paths");
    // Both tracks on the map.
    let colors = cfg["Map!ldvnav"]["topicColors"].as_object().unwrap();
    assert!(
        colors.contains_key("/fusiond/location") && colors.contains_key("/deadreckond/location")
    );
}
