//! The 7 canonical apartments (ids 0–6) with the original split: train 0, 1, 2, 4, 5;
//! test 3, 6. They were made once by [`super::gen::generate`] (seeds and layouts in docs/world.md, "Apartments")
//! and are committed as data so later changes to the generator cannot move them.

use super::apartment::{Apartment, ApartmentSpec};

const FILES: [&str; 7] = [
    include_str!("../../data/apartments/apartment_0.json"),
    include_str!("../../data/apartments/apartment_1.json"),
    include_str!("../../data/apartments/apartment_2.json"),
    include_str!("../../data/apartments/apartment_3.json"),
    include_str!("../../data/apartments/apartment_4.json"),
    include_str!("../../data/apartments/apartment_5.json"),
    include_str!("../../data/apartments/apartment_6.json"),
];

pub const COUNT: u32 = 7;
pub const TRAIN: [u32; 5] = [0, 1, 2, 4, 5];
pub const TEST: [u32; 2] = [3, 6];

/// A canonical apartment as menus list it.
#[derive(Clone, Debug, serde::Serialize, ts_rs::TS)]
pub struct ApartmentInfo {
    pub id: u32,
    pub name: String,
    /// "train" or "test".
    pub split: &'static str,
}

/// Every canonical apartment, by id.
pub fn list() -> Vec<ApartmentInfo> {
    (0..COUNT).map(|id| ApartmentInfo { id, name: format!("Apartment {id}"), split: split(id) }).collect()
}

pub fn split(id: u32) -> &'static str {
    if TEST.contains(&id) {
        "test"
    } else {
        "train"
    }
}

/// Canonical apartment `id`, or an error naming the valid range.
pub fn canonical(id: u32) -> Result<Apartment, String> {
    let src = FILES.get(id as usize).ok_or_else(|| format!("no apartment {id}: canonical apartments are 0–{}", COUNT - 1))?;
    let spec: ApartmentSpec = serde_json::from_str(src).map_err(|e| format!("apartment {id} data: {e}"))?;
    Apartment::new(spec).map_err(|e| format!("apartment {id} data: {e}"))
}
