//! Degrees of freedom: modes 1..6 of each body (MODEL.md §0, §6).

use std::fmt;

/// A rigid-body mode; numbering 1..6 = surge, sway, heave, roll, pitch, yaw (MODEL.md §0).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Mode {
    /// Translation along x [m].
    Surge,
    /// Translation along y [m].
    Sway,
    /// Translation along z, up [m].
    Heave,
    /// Rotation about x [rad].
    Roll,
    /// Rotation about y [rad].
    Pitch,
    /// Rotation about z [rad].
    Yaw,
}

impl Mode {
    /// All six modes in the standard order.
    pub const ALL: [Mode; 6] = [
        Mode::Surge,
        Mode::Sway,
        Mode::Heave,
        Mode::Roll,
        Mode::Pitch,
        Mode::Yaw,
    ];

    /// Index 0..6 (surge = 0).
    pub fn index(self) -> usize {
        self as usize
    }

    /// Mode from a 0-based index 0..6.
    pub fn from_index(i: usize) -> Option<Mode> {
        Mode::ALL.get(i).copied()
    }

    /// Lower-case name ("surge", …, "yaw").
    pub fn name(self) -> &'static str {
        match self {
            Mode::Surge => "surge",
            Mode::Sway => "sway",
            Mode::Heave => "heave",
            Mode::Roll => "roll",
            Mode::Pitch => "pitch",
            Mode::Yaw => "yaw",
        }
    }

    /// Parse a lower-case mode name.
    pub fn parse(s: &str) -> Option<Mode> {
        Mode::ALL.iter().copied().find(|m| m.name() == s)
    }

    /// True for roll, pitch and yaw (rotations, unit rad; forces are moments in N m).
    pub fn is_rotation(self) -> bool {
        self.index() >= 3
    }
}

impl fmt::Display for Mode {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// One degree of freedom: a mode of a body (body index into [`crate::HydroData::bodies`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Dof {
    /// 0-based body index.
    pub body: usize,
    /// The mode.
    pub mode: Mode,
}

impl Dof {
    /// A degree of freedom of body `body`.
    pub fn new(body: usize, mode: Mode) -> Self {
        Dof { body, mode }
    }

    /// Heave of body 0, the single-body case of the chapter.
    pub fn heave() -> Self {
        Dof::new(0, Mode::Heave)
    }

    /// WAMIT-style 1-based mode number: 1..6 for body 0, 7..12 for body 1, …
    pub fn wamit_index(self) -> usize {
        6 * self.body + self.mode.index() + 1
    }
}

/// Geometric facts about one body that models may need (all optional but the name).
#[derive(Clone, Debug, PartialEq, Default)]
pub struct BodyInfo {
    /// Body name, used in DOF labels ("float", "spar").
    pub name: String,
    /// Displaced volume [m³].
    pub volume: Option<f64>,
    /// Centre of gravity [m], in the global frame (origin on the still water line).
    pub centre_of_gravity: Option<[f64; 3]>,
    /// Centre of buoyancy [m].
    pub centre_of_buoyancy: Option<[f64; 3]>,
    /// Reference point about which rotations and moments are taken [m].
    pub reference_point: [f64; 3],
}

impl BodyInfo {
    /// A body with only a name; reference point at the origin.
    pub fn named(name: &str) -> Self {
        BodyInfo {
            name: name.to_string(),
            ..Default::default()
        }
    }
}

/// Label of a DOF for output: the bare mode name for a single body, `body_mode` otherwise.
pub fn dof_label(bodies: &[BodyInfo], dof: Dof) -> String {
    if bodies.len() <= 1 {
        dof.mode.name().to_string()
    } else {
        let name = bodies
            .get(dof.body)
            .map(|b| b.name.clone())
            .unwrap_or_else(|| format!("body{}", dof.body + 1));
        format!("{}_{}", name, dof.mode.name())
    }
}
