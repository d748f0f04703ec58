//! The fixed vocabularies of O-WAH: the 12 goal object classes, the 11 predicate
//! containers and the 4 room kinds, each in the original's sorted order (docs/original.md §3.3).

use serde::{Deserialize, Serialize};

macro_rules! vocab {
    ($(#[$m:meta])* $name:ident { $($var:ident = $s:literal),* $(,)? }) => {
        $(#[$m])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize, ts_rs::TS)]
        #[serde(rename_all = "lowercase")]
        pub enum $name { $($var),* }
        impl $name {
            pub const ALL: &'static [$name] = &[$($name::$var),*];
            pub fn name(self) -> &'static str { match self { $($name::$var => $s),* } }
            pub fn from_name(s: &str) -> Option<Self> { match s { $($s => Some($name::$var),)* _ => None } }
            pub fn index(self) -> usize { self as usize }
        }
    };
}

vocab!(
    /// The 12 object classes that goals are about ("grab objects" in the original).
    GoalClass {
        Apple = "apple", Chips = "chips", Condimentbottle = "condimentbottle",
        Condimentshaker = "condimentshaker", Cupcake = "cupcake", Cutleryfork = "cutleryfork",
        Plate = "plate", Pudding = "pudding", Remotecontrol = "remotecontrol", Salmon = "salmon",
        Waterglass = "waterglass", Wineglass = "wineglass",
    }
);

vocab!(
    /// The 11 predicate containers; `Character` stands for "held by an agent".
    ContainerClass {
        Bathroomcabinet = "bathroomcabinet", Cabinet = "cabinet", Character = "character",
        Coffeetable = "coffeetable", Dishwasher = "dishwasher", Fridge = "fridge",
        Kitchencabinet = "kitchencabinet", Kitchentable = "kitchentable", Microwave = "microwave",
        Sofa = "sofa", Stove = "stove",
    }
);

vocab!(
    /// The room kinds of the WAH apartments.
    RoomKind { Bathroom = "bathroom", Bedroom = "bedroom", Kitchen = "kitchen", Livingroom = "livingroom" }
);

impl GoalClass {
    /// Words for the task text: (singular, plural).
    pub fn words(self) -> (&'static str, &'static str) {
        use GoalClass::*;
        match self {
            Apple => ("apple", "apples"),
            Chips => ("bag of chips", "bags of chips"),
            Condimentbottle => ("condiment bottle", "condiment bottles"),
            Condimentshaker => ("condiment shaker", "condiment shakers"),
            Cupcake => ("cupcake", "cupcakes"),
            Cutleryfork => ("fork", "forks"),
            Plate => ("plate", "plates"),
            Pudding => ("pudding", "puddings"),
            Remotecontrol => ("remote control", "remote controls"),
            Salmon => ("salmon", "salmon"),
            Waterglass => ("water glass", "water glasses"),
            Wineglass => ("wine glass", "wine glasses"),
        }
    }
}

impl ContainerClass {
    /// Whether goals about this container are ON (surfaces) rather than INSIDE.
    pub fn is_surface_goal(self) -> bool {
        matches!(self, ContainerClass::Coffeetable | ContainerClass::Kitchentable | ContainerClass::Sofa)
    }
    /// Words for the task text, e.g. "kitchen table".
    pub fn words(self) -> &'static str {
        use ContainerClass::*;
        match self {
            Bathroomcabinet => "bathroom cabinet",
            Cabinet => "cabinet",
            Character => "hands",
            Coffeetable => "coffee table",
            Dishwasher => "dishwasher",
            Fridge => "fridge",
            Kitchencabinet => "kitchen cabinet",
            Kitchentable => "kitchen table",
            Microwave => "microwave",
            Sofa => "sofa",
            Stove => "stove",
        }
    }
}

/// Default capabilities of a furniture class: (surface, container, openable).
/// Used by the generator and by the VirtualHome importer when properties are missing.
pub fn furniture_caps(class: &str) -> (bool, bool, bool) {
    match class {
        "fridge" | "dishwasher" | "microwave" | "kitchencabinet" | "cabinet" | "bathroomcabinet" => {
            (false, true, true)
        }
        "stove" => (true, true, true),
        "kitchentable" | "coffeetable" | "sofa" | "kitchencounter" | "desk" | "bed" | "tvstand"
        | "nightstand" | "bookshelf" | "bathroomcounter" | "sidetable" | "chair" => (true, false, false),
        "sink" | "bathtub" => (false, true, false),
        _ => (false, false, false),
    }
}
