//! The rules of an O-WAH episode (paper §V-A; original code: docs/original.md §2.4, §7), in
//! one place for every surface that plays one: the evaluation, the page, the npm package,
//! GPN data generation.

/// Step limit; a failed episode counts as this many steps in the speedup.
pub const MAX_STEPS: u32 = 250;
/// Steps at the start in which only the main agent acts (the original NOPA loop).
pub const WARMUP: u32 = 2;
/// The main agent repeating the same grab/put this many times in a row ends the episode
/// (it is stuck, e.g. putting into a container someone keeps closing).
pub const STUCK_REPEATS: u32 = 10;
