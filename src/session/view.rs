//! Everything the page draws, as plain data.

use super::Session;
use crate::task::describe;
use crate::agents::HelperKind;
use crate::world::{AgentId, FurnId, Placement, RoomId};
use serde::Serialize;

impl Session {
    /// Everything the page draws for the main agent's seat (and the teacher), goal
    /// included, as plain data.
    pub fn view(&self) -> View {
        let sc = self.scene();
        let s = self.state();
        View {
            scene: self.scene_view(),
            helper: self.helper_kind(),
            autopilot: self.autopilot(),
            task: self.episode().task,
            task_title: self.episode().task.title().into(),
            goal_text: describe(sc, self.goal()),
            goal: (0..self.goal().preds.len())
                .map(|k| {
                    let p = self.goal().preds[k];
                    GoalView {
                        text: format!("{} {} {}", p.obj.words().1, if p.rel == crate::task::Rel::On { "on" } else { "in" }, self.furniture_label(p.container)),
                        have: self.goal().satisfied_count(sc, s, k).min(p.count),
                        need: p.count,
                        class: p.obj.name().into(),
                        furniture: p.container.0,
                        rel: p.rel,
                        missing: sc
                            .object_ids()
                            .filter(|&o| sc.goal_class(o) == Some(p.obj) && !p.rel.holds(s.objects[o.index()], p.container))
                            .map(|o| o.0)
                            .collect(),
                    }
                })
                .collect(),
        }
    }

    /// What a person in the helper seat is shown: the scene and the main agent's actions.
    /// It is built without the goal (no [`View`] goes into it), so no goal text,
    /// predicate or count can reach that seat's page.
    pub fn helper_view(&self) -> HelperView {
        HelperView { scene: self.scene_view(), partner: self.partner_log().to_vec() }
    }

    /// The goal in words, once the episode is over: what the helper seat is told at the end
    /// (never before, so it cannot be read during play).
    pub fn revealed_goal(&self) -> Option<String> {
        self.finished().then(|| describe(self.scene(), self.goal()))
    }

    /// The house, the objects and both agents now: what either seat may see.
    fn scene_view(&self) -> SceneView {
        let sc = self.scene();
        let apt = &sc.apartment;
        let s = self.state();
        SceneView {
            step: s.step,
            max_steps: self.max_steps(),
            success: self.success(),
            finished: self.finished(),
            busy: self.busy(),
            external_helper: self.external_helper(),
            hash: s.hash_hex(),
            apartment: ApartmentView {
                name: apt.name().into(),
                bounds: apt.bounds().into(),
                rooms: apt
                    .rooms()
                    .iter()
                    .enumerate()
                    .map(|(i, r)| RoomView { id: i as u16, label: self.room_label(RoomId(i as u16)), rect: r.rect.into() })
                    .collect(),
                doors: apt.doors().iter().map(|d| d.at.into()).collect(),
                furniture: apt
                    .furniture()
                    .iter()
                    .enumerate()
                    .map(|(i, f)| {
                        let id = FurnId(i as u16);
                        FurnitureView {
                            id: i as u16,
                            class: f.class.clone(),
                            label: self.furniture_label(id),
                            rect: f.rect.into(),
                            stand: apt.stand(id).into(),
                            openable: f.openable,
                            open: s.is_open(id),
                        }
                    })
                    .collect(),
            },
            objects: sc
                .object_ids()
                .map(|o| ObjectView { id: o.0, class: sc.class(o).into(), label: self.object_label(o), place: s.objects[o.index()] })
                .collect(),
            agents: AgentId::BOTH
                .map(|a| {
                    let st = s.agent(a);
                    AgentView {
                        id: a,
                        pos: st.pos.into(),
                        room: st.room.0,
                        near: st.near.map(|f| f.0),
                        hands: s.hands(a).map(|h| h.map(|o| o.0)),
                        last: self.now.last()[a.index()].map(|(act, out)| LastView {
                            text: self.action_text(&act),
                            ok: out.is_ok(),
                            why: out.err().map(|e| e.to_string()),
                        }),
                    }
                })
                .to_vec(),
        }
    }

}

/// What either seat may see: the clock, the house, the objects, both agents and their
/// last actions. Nothing of the goal.
#[derive(Clone, Debug, Serialize, ts_rs::TS)]
pub struct SceneView {
    pub step: u32,
    pub max_steps: u32,
    /// The episode ended with the goal done (the only thing the helper seat learns of it).
    pub success: bool,
    pub finished: bool,
    /// The next tick plays a step (see `Session::busy`).
    pub busy: bool,
    /// A person or a script plays the helper seat.
    pub external_helper: bool,
    pub hash: String,
    pub apartment: ApartmentView,
    pub objects: Vec<ObjectView>,
    pub agents: Vec<AgentView>,
}

/// The main agent's seat (and the teacher's): the scene, the helper used, and the goal.
#[derive(Clone, Debug, Serialize, ts_rs::TS)]
pub struct View {
    #[serde(flatten)]
    pub scene: SceneView,
    pub helper: HelperKind,
    pub autopilot: bool,
    pub task: crate::task::TaskType,
    pub task_title: String,
    pub goal_text: String,
    pub goal: Vec<GoalView>,
}

/// The helper seat's view, as `Observation` is a helper policy's: the scene and what the
/// main agent did, in words. It has no goal, task or belief field, so a page drawing
/// it cannot show one by mistake.
#[derive(Clone, Debug, Serialize, ts_rs::TS)]
pub struct HelperView {
    #[serde(flatten)]
    pub scene: SceneView,
    /// The main agent's events, oldest first ("Your partner grabbed the plate.").
    pub partner: Vec<super::LogEntry>,
}
#[derive(Clone, Debug, Serialize, ts_rs::TS)]
pub struct GoalView {
    pub text: String,
    pub have: u8,
    pub need: u8,
    /// The goal object class (as in `ObjectView::class`), so the page can find the objects.
    pub class: String,
    /// The goal's furniture.
    pub furniture: u16,
    pub rel: crate::task::Rel,
    /// The objects of the goal's class that are not where this part wants them (ids): what
    /// the page's `G` key visits.
    pub missing: Vec<u16>,
}
#[derive(Clone, Debug, Serialize, ts_rs::TS)]
pub struct ApartmentView {
    pub name: String,
    pub bounds: [f64; 4],
    pub rooms: Vec<RoomView>,
    pub doors: Vec<[f64; 2]>,
    pub furniture: Vec<FurnitureView>,
}
#[derive(Clone, Debug, Serialize, ts_rs::TS)]
pub struct RoomView {
    pub id: u16,
    pub label: String,
    pub rect: [f64; 4],
}
#[derive(Clone, Debug, Serialize, ts_rs::TS)]
pub struct FurnitureView {
    pub id: u16,
    pub class: String,
    pub label: String,
    pub rect: [f64; 4],
    pub stand: [f64; 2],
    pub openable: bool,
    pub open: bool,
}
#[derive(Clone, Debug, Serialize, ts_rs::TS)]
pub struct ObjectView {
    pub id: u16,
    pub class: String,
    pub label: String,
    pub place: Placement,
}
#[derive(Clone, Debug, Serialize, ts_rs::TS)]
pub struct AgentView {
    pub id: AgentId,
    pub pos: [f64; 2],
    pub room: u16,
    pub near: Option<u16>,
    pub hands: [Option<u16>; 2],
    pub last: Option<LastView>,
}
#[derive(Clone, Debug, Serialize, ts_rs::TS)]
pub struct LastView {
    pub text: String,
    pub ok: bool,
    pub why: Option<String>,
}
