#![allow(dead_code)]

pub mod sweep;

use capsim::model::Model;
use capsim::trace::{Summary, Trace};

pub fn model(scene: &str, sets: &[&str]) -> Model {
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    capsim::scene::load(scene, &sets).unwrap_or_else(|e| panic!("{scene}: {e}"))
}

pub fn ode(scene: &str, sets: &[&str]) -> (Trace, Summary) {
    let m = model(scene, sets);
    let t = capsim::ode::run(&m).unwrap_or_else(|e| panic!("{scene}: {e}"));
    let s = Summary::of(&t);
    (t, s)
}
