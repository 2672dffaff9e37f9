//! What moves and sprays: rigid bodies, the stages of the schedule and the nozzles.

/// A rigid body: walls that move with a constant velocity and turn about a vertical axis
/// (in 2D, about the axis normal to the plane).
#[derive(Clone, Debug, PartialEq)]
pub struct BodySpec {
    pub name: String,
    /// A point of the rotation axis at t = 0.
    pub centre_m: Vec<f64>,
    pub velocity_m_per_s: Vec<f64>,
    pub angular_velocity_rad_per_s: f64,
}

/// One stage of the process schedule (Table 1): for `duration_s`, the body moves along the
/// vertical axis at `vertical_speed_m_per_s` (negative: boring down) and turns at
/// `angular_velocity_rad_per_s`, and its nozzles spray `spray` (or nothing).
#[derive(Clone, Debug, PartialEq)]
pub struct StageSpec {
    pub name: String,
    pub duration_s: f64,
    /// Index into [`Case::bodies`](super::Case::bodies).
    pub body: usize,
    pub vertical_speed_m_per_s: f64,
    pub angular_velocity_rad_per_s: f64,
    pub spray: Option<SpraySpec>,
}

/// What a stage's nozzles spray: material, jet speed (from the pressure, Eq. 1) and flow.
#[derive(Clone, Debug, PartialEq)]
pub struct SpraySpec {
    /// Index into [`Case::materials`](super::Case::materials).
    pub material: usize,
    pub speed_m_per_s: f64,
    /// Total flow, shared equally by the body's nozzles.
    pub flow_m3_per_s: f64,
}

/// An inflow nozzle: where, which way, how wide, how fast, how much, and when.
#[derive(Clone, Debug, PartialEq)]
pub struct NozzleSpec {
    /// Index into [`Case::materials`](super::Case::materials).
    pub material: usize,
    pub position_m: Vec<f64>,
    /// Unit vector.
    pub direction: Vec<f64>,
    pub diameter_m: f64,
    /// Jet speed: given, or √(2P/ρ) from a pressure (Eq. 1).
    pub speed_m_per_s: f64,
    /// Volume flow (m³/s; m²/s in 2D): given, or A v (Eq. 2).
    pub flow_m3_per_s: f64,
    pub start_s: f64,
    pub end_s: f64,
    /// Index into [`Case::bodies`](super::Case::bodies) of the body it is mounted on.
    pub body: Option<usize>,
}

/// One jet a rod sprays: the key of the case file that sets it, its material and speed.
#[derive(Clone, Debug, PartialEq)]
pub struct RodJet {
    /// `stage[k].pressure` or `nozzle[j].pressure`.
    pub key: String,
    /// Index into [`Case::materials`](super::Case::materials).
    pub material: usize,
    pub speed_m_per_s: f64,
}

/// The jets a rod sprays: those of the spraying stages and those the nozzles mounted on
/// `body` have of their own.
pub fn rod_jets<'a>(
    stages: &'a [StageSpec],
    nozzles: &'a [NozzleSpec],
    body: usize,
) -> impl Iterator<Item = RodJet> + 'a {
    let staged = stages.iter().enumerate().filter_map(|(k, st)| {
        let sp = st.spray.as_ref()?;
        Some(RodJet {
            key: format!("stage[{k}].pressure"),
            material: sp.material,
            speed_m_per_s: sp.speed_m_per_s,
        })
    });
    let own = nozzles
        .iter()
        .enumerate()
        .filter(move |(_, n)| n.body == Some(body))
        .map(|(j, n)| RodJet {
            key: format!("nozzle[{j}].pressure"),
            material: n.material,
            speed_m_per_s: n.speed_m_per_s,
        });
    staged.chain(own)
}
