//! Shared by the native and wasm GPN tests: the shipped weights' probabilities on a fixed
//! Δs (a plate and a fork newly on the kitchen table, the agent now in the kitchen).
use nopa::gpn::Gpn;
use nopa::task::{pred_index, room_pred_index, N_PRED};
use nopa::world::{ContainerClass, GoalClass, RoomKind};

pub fn input() -> [u8; N_PRED] {
    let mut d = [0u8; N_PRED];
    d[pred_index(GoalClass::Plate, ContainerClass::Kitchentable)] = 1;
    d[pred_index(GoalClass::Cutleryfork, ContainerClass::Kitchentable)] = 1;
    d[room_pred_index(RoomKind::Kitchen)] = 1;
    d
}

/// (computed, golden) flattened probabilities.
pub fn run() -> (Vec<f32>, Vec<f32>) {
    let model = Gpn::load(include_bytes!("../../assets/gpn.safetensors")).expect("weights load");
    let got: Vec<f32> = model.probs(&input()).expect("forward").into_iter().flatten().collect();
    let want: Vec<f32> = serde_json::from_str(include_str!("gpn_forward.json")).expect("golden parses");
    assert_eq!(got.len(), want.len(), "golden file has {} values", want.len());
    (got, want)
}
