//! The report of a run: built from its folder (`summary.json`, `case.toml`, `steps.csv`,
//! `column.csv` and the pictures), so that `jetgrout report DIR` gives the page the run
//! wrote.

use crate::html::{Chart, Page, sig};
use crate::model::Case;
use mps::Rheology;
use serde_json::Value;
use std::path::Path;

/// The report's file name in a run folder.
pub const REPORT: &str = "report.html";
/// The copy of the case file a run keeps in its folder.
pub const CASE_COPY: &str = "case.toml";
/// The step history a run keeps in its folder.
pub const STEPS: &str = "steps.csv";

/// The embedded cases of the paper's Table 1 process, whose column the paper reports:
/// about 1 m across (the field benchmark it cites) and 0.79 m high (its simulation).
const PAPER_CASES: [&str; 3] = ["jet-grouting", "paper-table1", "paper-table1-faithful"];
const PAPER_DIAMETER_M: f64 = 1.0;
const PAPER_HEIGHT_M: f64 = 0.79;

/// Builds the page of the run in `dir`. `case` is the case the run read; without it the
/// copy in the folder is read again.
pub fn page(dir: &Path, case: Option<&Case>) -> Result<String, String> {
    let read = |name: &str| {
        std::fs::read_to_string(dir.join(name))
            .map_err(|e| format!("cannot read {}: {e}", dir.join(name).display()))
    };
    let summary: Value = serde_json::from_str(&read("summary.json")?)
        .map_err(|e| format!("{}: {e}", dir.join("summary.json").display()))?;
    let case_text = read(CASE_COPY).ok();
    let source = summary["case_source"].as_str().unwrap_or(CASE_COPY);
    let reread;
    let case = match (case, &case_text) {
        (Some(c), _) => Some(c),
        (None, Some(text)) => {
            reread = Case::from_toml(text, source).ok();
            reread.as_ref()
        }
        (None, None) => None,
    };
    let name = summary["case"].as_str().unwrap_or("?");
    let status = summary["status"].as_str().unwrap_or("?");
    let mut p = Page::new(
        &format!("jetgrout run: {name}"),
        case.map_or("", |c| c.description.as_str()),
    );
    headline(&mut p, &summary, name, status);
    match case {
        Some(c) => inputs(&mut p, c, &summary),
        None => p.note("The case file could not be read back, so its tables are left out."),
    }
    results(&mut p, dir, &summary, name);
    health(&mut p, dir, &summary);
    p.heading("How to reproduce");
    let command = summary["command"]
        .as_str()
        .unwrap_or("(run through the library)");
    p.facts(&[
        ("command", command.to_string()),
        (
            "jetgrout version",
            summary["version"].as_str().unwrap_or("?").into(),
        ),
        ("case file", source.to_string()),
    ]);
    match &case_text {
        Some(text) => p.code(text),
        None => p.note("This run did not keep a copy of its case file."),
    }
    Ok(p.html())
}

fn num(v: &Value) -> f64 {
    v.as_f64().unwrap_or(f64::NAN)
}

fn headline(p: &mut Page, s: &Value, name: &str, status: &str) {
    let class = if status == "completed" { "ok" } else { "bad" };
    let mut cards = vec![("status", status.to_string(), class)];
    if let Some(d) = s["column_diameter_m"].as_f64() {
        cards.push((
            "column diameter (largest slice)",
            format!("{} m", sig(d, 3)),
            "",
        ));
        cards.push((
            "column height",
            format!("{} m", sig(num(&s["column_height_m"]), 3)),
            "",
        ));
    }
    if let Some(e) = s["estimate"]["column_diameter_m"].as_f64() {
        cards.push((
            "analytical estimate of the diameter",
            format!("{} m", sig(e, 3)),
            "",
        ));
    }
    if PAPER_CASES.contains(&name) {
        let bench = format!("{PAPER_DIAMETER_M} m × {PAPER_HEIGHT_M} m");
        cards.push(("the paper's column (diameter × height)", bench, ""));
    }
    cards.push((
        "simulated",
        format!("{} s", sig(num(&s["simulated_time_s"]), 4)),
        "",
    ));
    cards.push(("wall time", format!("{:.1} s", num(&s["wall_time_s"])), ""));
    p.cards(&cards);
    if let Some(e) = s["error"].as_str() {
        p.paragraph(&format!("The run stopped: {e}"));
    }
}

fn rheology(r: &Rheology) -> (String, String) {
    match r {
        Rheology::Newtonian { viscosity_pa_s } => (
            "Newtonian".into(),
            format!("η = {} Pa·s", sig(*viscosity_pa_s, 4)),
        ),
        Rheology::Bingham {
            yield_stress_pa,
            plastic_viscosity_pa_s,
            yield_parameter,
        } => (
            "Bingham bi-viscosity (Eqs. 5–10)".into(),
            format!(
                "τy = {} Pa, ηp = {} Pa·s, Cy = {}, γ̇c = {} 1/s",
                sig(*yield_stress_pa, 4),
                sig(*plastic_viscosity_pa_s, 4),
                sig(*yield_parameter, 3),
                sig(r.critical_shear_rate_per_s().unwrap_or(f64::NAN), 4)
            ),
        ),
    }
}

fn inputs(p: &mut Page, c: &Case, s: &Value) {
    p.heading("The case as read");
    let vec = |v: &[f64]| {
        let parts: Vec<String> = v.iter().map(|x| sig(*x, 4)).collect();
        format!("({})", parts.join(", "))
    };
    p.facts(&[
        ("dimension", format!("{}D", c.dimension)),
        (
            "particle spacing l0",
            format!("{} mm", sig(c.spacing_m * 1e3, 4)),
        ),
        ("end time", format!("{} s", sig(c.end_time_s, 4))),
        (
            "domain",
            format!("{} to {} m", vec(&c.domain_min), vec(&c.domain_max)),
        ),
        ("gravity", format!("{} m/s²", vec(&c.gravity_m_per_s2))),
        (
            "time step",
            format!(
                "at most {} s, Courant number {}",
                sig(c.time.max_step_s, 3),
                c.time.courant
            ),
        ),
    ]);
    p.subheading("Materials (Table 2)");
    let rows: Vec<Vec<String>> = c
        .materials
        .iter()
        .map(|m| {
            let (law, params) = rheology(&m.rheology);
            vec![
                m.name.clone(),
                sig(m.density_kg_per_m3, 4),
                law,
                params,
                sig(m.surface_tension_n_per_m, 3),
            ]
        })
        .collect();
    p.table(
        &[
            "material",
            "density (kg/m³)",
            "law",
            "parameters",
            "surface tension (N/m)",
        ],
        &rows,
    );
    if !c.stages.is_empty() {
        p.subheading("Process stages (Table 1) and their spray settings (Eqs. 1–2)");
        // Q/v is a slot width (m) in 2D, a nozzle area (m²) in 3D.
        let width_scale = if c.dimension == 2 { 1e3 } else { 1e6 };
        let rows: Vec<Vec<String>> = c
            .stages
            .iter()
            .map(|st| {
                let mut row = vec![
                    st.name.clone(),
                    sig(st.duration_s, 4),
                    sig(st.vertical_speed_m_per_s * 60.0, 4),
                    sig(
                        st.angular_velocity_rad_per_s * 60.0 / std::f64::consts::TAU,
                        4,
                    ),
                ];
                match &st.spray {
                    Some(spray) => {
                        let m = &c.materials[spray.material];
                        let v = spray.speed_m_per_s;
                        let pressure = 0.5 * m.density_kg_per_m3 * v * v;
                        row.extend([
                            m.name.clone(),
                            sig(pressure / 1e6, 4),
                            sig(v, 4),
                            sig(spray.flow_m3_per_s * 6e4, 4),
                            sig(spray.flow_m3_per_s / v * width_scale, 4),
                        ]);
                    }
                    None => row.extend(["none".into(), "".into(), "".into(), "".into(), "".into()]),
                }
                row
            })
            .collect();
        let flow = if c.dimension == 2 {
            "flow (L/min per m)"
        } else {
            "flow (L/min)"
        };
        let area = if c.dimension == 2 {
            "slot width Q/v (mm)"
        } else {
            "nozzle area Q/v (mm²)"
        };
        p.table(
            &[
                "stage",
                "duration (s)",
                "vertical speed (m/min)",
                "rotation (rpm)",
                "spray",
                "pressure ρv²/2 (MPa, Eq. 1)",
                "jet speed (m/s)",
                flow,
                area,
            ],
            &rows,
        );
    }
    if !c.nozzles.is_empty() {
        p.subheading("Nozzles");
        let rows: Vec<Vec<String>> = c
            .nozzles
            .iter()
            .map(|n| {
                vec![
                    c.materials[n.material].name.clone(),
                    vec(&n.position_m),
                    vec(&n.direction),
                    sig(n.diameter_m * 1e3, 3),
                    n.body.map_or("fixed".into(), |b| c.bodies[b].name.clone()),
                ]
            })
            .collect();
        p.table(
            &[
                "material",
                "position (m)",
                "direction",
                "diameter (mm)",
                "mounted on",
            ],
            &rows,
        );
    }
    p.subheading("Numerics");
    let overrides = s["numerics_overrides"]
        .as_array()
        .map(|a| {
            a.iter()
                .filter_map(|v| v.as_str())
                .collect::<Vec<_>>()
                .join(", ")
        })
        .unwrap_or_default();
    p.facts(&[
        ("scheme", c.scheme.name().to_string()),
        (
            "[numerics] keys overridden",
            if overrides.is_empty() {
                "none".into()
            } else {
                overrides
            },
        ),
    ]);
    if let Some(r) = &c.reduction {
        p.note(&format!(
            "Reduced model: jets {} times wider and slower (same momentum flux), time {} times shorter.",
            r.jet_factor, r.time_factor
        ));
    }
}

fn results(p: &mut Page, dir: &Path, s: &Value, name: &str) {
    let column = &s["column"];
    if column.is_null() {
        return;
    }
    p.heading("The soilcrete column");
    let e = &s["estimate"];
    let mut rows = vec![
        vec![
            "diameter, largest slice (m)".into(),
            sig(num(&column["column_diameter_m"]), 3),
            sig(num(&e["column_diameter_m"]), 3),
        ],
        vec![
            "diameter, formed slices: mean ± spread (m)".into(),
            format!(
                "{} ± {}",
                sig(num(&column["mean_diameter_m"]), 3),
                sig(num(&column["diameter_spread_m"]), 2)
            ),
            String::new(),
        ],
        vec![
            "diameter, farthest particles (m)".into(),
            sig(num(&column["calliper_diameter_m"]), 3),
            String::new(),
        ],
        vec![
            "height (m)".into(),
            sig(num(&column["column_height_m"]), 3),
            String::new(),
        ],
        vec![
            "volume (m³; m² per m in 2D)".into(),
            sig(num(&column["volume_m3"]), 3),
            String::new(),
        ],
        vec![
            "grout fraction of soilcrete: threshold, mean".into(),
            format!(
                "{}, {}",
                sig(num(&column["grout_fraction_threshold"]), 2),
                sig(num(&column["mean_grout_fraction"]), 2)
            ),
            String::new(),
        ],
        vec![
            "soilcrete particles".into(),
            column["soilcrete_particles"].to_string(),
            String::new(),
        ],
    ];
    let paper = PAPER_CASES.contains(&name);
    if paper {
        rows[0].push(sig(PAPER_DIAMETER_M, 3));
        rows[3].push(sig(PAPER_HEIGHT_M, 3));
    }
    let mut header = vec!["", "this run", "analytical estimate"];
    if paper {
        header.push("the paper");
    }
    p.table(&header, &rows);
    if let Ok(text) = std::fs::read_to_string(dir.join("column.csv")) {
        let mut equivalent = Vec::new();
        let mut calliper = Vec::new();
        for line in text.lines().skip(1) {
            let f: Vec<f64> = line.split(',').filter_map(|x| x.parse().ok()).collect();
            if f.len() >= 3 {
                equivalent.push((f[0], f[1]));
                calliper.push((f[0], f[2]));
            }
        }
        let mut chart = Chart::new("Diameter against depth", "z (m)", "diameter (m)")
            .series("area-equivalent", equivalent)
            .series("farthest particles", calliper);
        chart.points = true;
        p.chart(&chart);
    }
    for picture in s["pictures"].as_array().into_iter().flatten() {
        let Some(file) = picture.as_str().and_then(|f| Path::new(f).file_name()) else {
            continue;
        };
        if let Ok(png) = std::fs::read(dir.join(file)) {
            p.image(&png, &file.to_string_lossy());
        }
    }
}

fn health(p: &mut Page, dir: &Path, s: &Value) {
    p.heading("Run health");
    let text = |k: &str| s[k].to_string();
    let resumed = s["resumed_at_steps"].as_array().map_or(0, Vec::len);
    let first = match &s["first_unconverged"] {
        Value::Null => "none".to_string(),
        u => format!(
            "step {} (t = {} s), the {} solve at residual {}",
            u["step"],
            u["time_s"],
            u["solve"].as_str().unwrap_or("?"),
            u["relative_residual"]
        ),
    };
    p.facts(&[
        ("steps", text("steps")),
        (
            "particles (fluid / wall / dummy)",
            format!(
                "{} ({} / {} / {})",
                s["particles"], s["fluid_particles"], s["wall_particles"], s["dummy_particles"]
            ),
        ),
        ("wall time (s)", format!("{:.1}", num(&s["wall_time_s"]))),
        (
            "particle-steps per second",
            format!("{:.3e}", num(&s["particle_steps_per_s"])),
        ),
        ("threads", text("threads")),
        (
            "PPE iterations, mean / max",
            format!(
                "{:.1} / {}",
                num(&s["mean_cg_iterations"]),
                s["max_cg_iterations"]
            ),
        ),
        (
            "largest PPE relative residual",
            text("max_cg_relative_residual"),
        ),
        (
            "viscosity iterations, mean / max",
            format!(
                "{:.1} / {}",
                num(&s["mean_viscosity_iterations"]),
                s["max_viscosity_iterations"]
            ),
        ),
        ("unconverged solves", text("unconverged_solves")),
        ("first unconverged solve", first),
        (
            "particles emitted / removed (left the domain)",
            format!(
                "{} / {}{}",
                s["emitted_particles"],
                s["removed_particles"],
                s["first_escape"]
                    .as_object()
                    .map_or(String::new(), |e| format!(
                        ", the first at step {} (t = {:.6} s)",
                        e["step"],
                        num(&e["time_s"])
                    ))
            ),
        ),
        (
            "volume the nozzles gave up (m³; m² in 2D)",
            text("nozzle_volume_lost_m3"),
        ),
        ("neighbour-list builds", text("neighbour_list_builds")),
        (
            "resumed from a checkpoint",
            if resumed == 0 {
                "no".into()
            } else {
                format!("{resumed} times, at steps {}", s["resumed_at_steps"])
            },
        ),
    ]);
    let Ok(steps) = std::fs::read_to_string(dir.join(STEPS)) else {
        return;
    };
    let rows: Vec<Vec<f64>> = steps
        .lines()
        .skip(1)
        .map(|l| l.split(',').filter_map(|x| x.parse().ok()).collect())
        .filter(|f: &Vec<f64>| f.len() >= 8)
        .collect();
    let column = |k: usize| rows.iter().map(|f| (f[1], f[k])).collect::<Vec<_>>();
    let mut dt = Chart::new("Time step", "t (s)", "Δt (s)")
        .series("smallest", column(2))
        .series("mean", column(3));
    dt.log_y = true;
    p.chart(&dt);
    p.chart(
        &Chart::new("Solver iterations", "t (s)", "iterations")
            .series("PPE, mean", column(4))
            .series("PPE, max", column(5))
            .series("viscosity, mean", column(6))
            .series("viscosity, max", column(7)),
    );
    p.note("Each point stands for a run of consecutive steps (at most 2,048 points in all).");
}
