//! The `validity` object of gait.json and its warnings (docs/gait-json.md#validity): a gait
//! far beyond the small-amplitude assumption warns, one within it does not, and a search
//! whose range ends below the optimum says the optimum sits at the range end.

mod common;

use common::{code, json, num, wingc};
use serde_json::Value;

fn warnings(g: &Value) -> Vec<String> {
    g["validity"]["warnings"].as_array().expect("warnings").iter().map(|w| w.as_str().expect("text").to_string()).collect()
}

#[test]
fn large_gaits_warn_and_small_ones_do_not() {
    let slow = json(&wingc(&["gait", "optimal", "triangular", "--omega", "0.3", "--json"]));
    let v = &slow["validity"];
    // metres of deflection on a wing of 0.2 m span
    assert!((num(&v["span"]) - 0.2).abs() < 1e-12, "{v}");
    assert!(num(&v["deflection_ratio"]) > 5.0 && num(&v["max_joint_angle"]) > 1.0, "{v}");
    let w = warnings(&slow);
    assert!(w.iter().any(|x| x.contains("times the span")) && w.iter().any(|x| x.contains("joint angle")), "{w:?}");
    assert_eq!(v["optimum_at_range_end"], Value::Null);
    // the global optimum of the triangular model: small deflection, moderate joint angles
    let fast = json(&wingc(&["gait", "optimal", "triangular", "--omega", "39.88", "--json"]));
    assert!(warnings(&fast).is_empty(), "{:?}", warnings(&fast));
    assert!(num(&fast["validity"]["deflection_ratio"]) < 0.5);
    // the table prints the figures and the warnings
    let table = wingc(&["gait", "optimal", "triangular", "--omega", "0.3"]);
    assert_eq!(code(&table), 0);
    let text = String::from_utf8_lossy(&table.stdout);
    assert!(text.contains("deflection / span") && text.contains("warning:"), "{text}");
}

#[test]
fn a_search_ending_below_the_optimum_warns_at_the_range_end() {
    // gamma(w) of the triangular model falls from 1 rad/s up to its first minimum near 4.1 rad/s
    let g = json(&wingc(&["gait", "optimal", "triangular", "--search", "1..3", "--grid", "8", "--json"]));
    assert_eq!(g["validity"]["optimum_at_range_end"], Value::Bool(true), "{}", g["validity"]);
    assert!(warnings(&g).iter().any(|w| w.contains("end of the searched range")), "{:?}", warnings(&g));
    let inside = json(&wingc(&["gait", "optimal", "triangular", "--search", "2..6", "--grid", "12", "--json"]));
    assert_eq!(inside["validity"]["optimum_at_range_end"], Value::Bool(false), "{}", inside["validity"]);
}
