//! The command line as a user meets it: outputs, and one message with exit code 2 on bad input.

use std::process::{Command, Output};

fn jetgrout(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_jetgrout"))
        .args(args)
        .output()
        .expect("the jetgrout binary runs")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[test]
fn params_json_has_the_guideline_numbers() {
    let o = jetgrout(&["params", "--qu", "60kPa", "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let get = |k: &str| v[k].as_f64().unwrap_or_else(|| panic!("key {k} missing"));
    assert_eq!(get("yield_value_pa"), 30_000.0);
    assert!((get("plastic_viscosity_pa_s") / 17_000.0 - 1.0).abs() < 0.005);
    assert_eq!(get("yield_parameter"), 1e-4);
    assert!((get("epsilon") - 2e-4 / 1.0002).abs() < 1e-12);
    assert!((get("critical_shear_rate_per_s") - 3.54e-4).abs() < 1e-15);
    assert!((get("rigid_viscosity_pa_s") / 8.476e7 - 1.0).abs() < 1e-3);
}

#[test]
fn params_accepts_a_critical_shear_rate_with_units() {
    let o = jetgrout(&[
        "params",
        "--qu=100 kPa",
        "--critical-shear-rate",
        "0.02124 1/min",
        "--json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    // Table 3, last row: ηp = 28,250 Pa·s.
    let eta = v["plastic_viscosity_pa_s"].as_f64().unwrap();
    assert!((eta / 28_250.0 - 1.0).abs() < 1e-3, "{eta}");
}

/// Table 1 through `jetgrout spray --json`: 18.0 MPa slurry → 155.0 m/s within 0.5 %.
#[test]
fn spray_json_reproduces_table_1() {
    let o = jetgrout(&[
        "spray",
        "--pressure",
        "18MPa",
        "--density",
        "1500",
        "--flow",
        "90L/min",
        "--nozzles",
        "2",
        "--json",
    ]);
    assert_eq!(o.status.code(), Some(0));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let speed = v["velocity_m_per_s"].as_f64().unwrap();
    assert!((speed / 155.0 - 1.0).abs() < 0.005, "{speed}");
    for key in [
        "nozzle_area_m2",
        "nozzle_diameter_mm",
        "momentum_flux_n",
        "power_kw",
    ] {
        assert!(v[key].as_f64().unwrap() > 0.0, "{key}");
    }
    let o = jetgrout(&[
        "estimate",
        "--pressure",
        "18MPa",
        "--density",
        "1500",
        "--flow",
        "90L/min",
        "--qu",
        "60kPa",
        "--json",
    ]);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(v["column_diameter_m"].as_f64().unwrap() > 0.5);
}

/// `demo process-2d` ends with the rod where its stages put it and reports its load.
#[test]
fn process_demo_reports_the_rod() {
    let dir = std::env::temp_dir().join(format!("jetgrout-cli-process-{}", std::process::id()));
    let o = jetgrout(&[
        "demo",
        "process-2d",
        "--out",
        dir.to_str().unwrap(),
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(dir.join("summary.json")).unwrap();
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    let rod = &v["bodies"][0];
    assert_eq!(rod["name"], "rod");
    // 0.5 m − 2 s × 1.5 m/min + 3 s × 0.52 m/min.
    let y = rod["centre_m"][1].as_f64().unwrap();
    assert!((y - 0.476).abs() < 1e-9, "{y}");
    assert!(rod["force_n"][0].as_f64().unwrap().is_finite());
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn bad_values_give_one_message_and_exit_code_2() {
    for (args, expected) in [
        (vec!["params", "--qu=-3kPa"], "--qu must be positive"),
        (vec!["params", "--qu", "-5kPa"], "--qu must be positive"),
        (
            vec!["params", "--qu", "60kPa", "--yield-parameter", "0"],
            "yield parameter (Cy)",
        ),
        (vec!["uct", "--qu", "200MPa"], "above 100 MPa"),
        (
            vec!["run", "--checkpoint-every", "0 s"],
            "--checkpoint-every must be a positive time",
        ),
        (vec!["fit", "--qu", "60"], "has no unit and would be 60 Pa"),
        (
            vec![
                "spray",
                "--pressure",
                "0",
                "--density",
                "1500",
                "--flow",
                "90L/min",
            ],
            "pressure must be a positive number",
        ),
        (
            vec!["spray", "--pressure", "18MPa", "--density", "1500"],
            "give --flow or --nozzle-diameter",
        ),
        (
            vec!["uct", "--qu", "60kPa", "--spacing", "20mm"],
            "too small",
        ),
        (
            vec!["uct", "--qu", "60kPa", "--invariant", "mohr"],
            "--invariant: \"mohr\"",
        ),
        (vec!["uct", "--yield-value", "30kPa"], "give either --qu"),
        (vec!["fit", "--qu", "0"], "--qu must be positive"),
        (
            vec![
                "sweep",
                "--qu",
                "60kPa",
                "--parameter",
                "colour",
                "--values",
                "1",
            ],
            "--parameter: \"colour\"",
        ),
        (
            vec!["params", "--qu", "60kPa", "--critical-shear-rate", "3mm"],
            "--critical-shear-rate: unknown unit",
        ),
        (vec!["params", "--qu", "60 m"], "--qu: unknown unit"),
        (vec!["run", "/nonexistent/case.toml"], "error:"),
        (vec!["case", "show", "no-such-case"], "no embedded case"),
        (
            vec!["case", "scheme", "fast"],
            "no scheme \"fast\" (available: free-surface",
        ),
    ] {
        let o = jetgrout(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        let e = stderr(&o);
        assert!(e.contains(expected), "{args:?}: {e}");
        assert_eq!(
            e.trim().lines().count(),
            1,
            "{args:?}: one line expected, got {e}"
        );
    }
}

#[test]
fn plot_charts_csv_columns_and_names_a_missing_one() {
    let dir = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("plot");
    std::fs::create_dir_all(&dir).unwrap();
    let csv = dir.join("t.csv");
    std::fs::write(&csv, "f,a,b\n1,0.5,\n2,0.7,0.1\n4,,0.3\n").unwrap();
    let png = dir.join("t.png");
    let _ = std::fs::remove_file(&png);
    let ok = jetgrout(&[
        "plot",
        csv.to_str().unwrap(),
        "--x",
        "f",
        "--y",
        "a,b",
        "--out",
        png.to_str().unwrap(),
    ]);
    assert!(ok.status.success(), "{}", stderr(&ok));
    let bytes = std::fs::read(&png).unwrap();
    assert_eq!(&bytes[1..4], b"PNG");
    let missing = jetgrout(&[
        "plot",
        csv.to_str().unwrap(),
        "--x",
        "f",
        "--y",
        "c",
        "--out",
        png.to_str().unwrap(),
    ]);
    assert_eq!(missing.status.code(), Some(2));
    assert!(
        stderr(&missing).contains("no column \"c\" (columns: f, a, b)"),
        "{}",
        stderr(&missing)
    );
    std::fs::write(&csv, "f,a\n1,x\n").unwrap();
    let bad = jetgrout(&[
        "plot",
        csv.to_str().unwrap(),
        "--x",
        "f",
        "--y",
        "a",
        "--out",
        png.to_str().unwrap(),
    ]);
    assert_eq!(bad.status.code(), Some(2));
    assert!(
        stderr(&bad).contains("row 2, column \"a\": \"x\" is not a number"),
        "{}",
        stderr(&bad)
    );
}

/// A fresh folder under the system's temporary directory, and the embedded hydrostatic
/// tank cut to 0.01 s, with `name`, written into it as `case.toml`.
fn short_case(test: &str, name: &str) -> (std::path::PathBuf, std::path::PathBuf) {
    let dir = std::env::temp_dir().join(format!("jetgrout-cli-{test}-{}", std::process::id()));
    std::fs::remove_dir_all(&dir).ok();
    std::fs::create_dir_all(&dir).unwrap();
    let o = jetgrout(&["case", "show", "hydrostatic"]);
    let text = String::from_utf8(o.stdout).unwrap();
    let text = text
        .replace("name = \"hydrostatic\"", &format!("name = {name:?}"))
        .replace("end_time = \"1.5 s\"", "end_time = \"0.01 s\"");
    let case = dir.join("case.toml");
    std::fs::write(&case, text).unwrap();
    (dir, case)
}

/// `jetgrout run CASE --out OUT --quiet` with `extra` flags.
fn run_into(case: &std::path::Path, out: &std::path::Path, extra: &[&str]) -> Output {
    let base = [
        "run",
        case.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ];
    jetgrout(&[&base[..], extra].concat())
}

/// The `error:` line of a command's stderr (after its notes and warnings).
fn error_line(o: &Output) -> String {
    let e = stderr(o);
    e.lines()
        .find(|l| l.starts_with("error:"))
        .unwrap_or_else(|| panic!("no error line in {e}"))
        .to_string()
}

/// A run into a folder that holds an earlier run's outputs is refused with one line that
/// names `--overwrite`, and exit 2; with `--overwrite` it replaces that run's files and
/// keeps the one the user put there.
#[test]
fn a_used_output_folder_is_refused_and_overwrite_keeps_the_users_files() {
    let (dir, case) = short_case("folder", "tank");
    let out = dir.join("out");
    let run = |extra: &[&str]| {
        let base = [
            "run",
            case.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ];
        jetgrout(&[&base[..], &["--quiet"], extra].concat())
    };
    let first = run(&[]);
    assert!(first.status.success(), "{}", stderr(&first));
    let manifest = std::fs::read_to_string(out.join("jetgrout-outputs.txt")).unwrap();
    for f in [
        "summary.json",
        "final.csv",
        "vtk/particles.pvd",
        "vtk/frame_00000.vtu",
    ] {
        assert!(manifest.lines().any(|l| l == f), "{f} not in the manifest");
    }
    std::fs::write(out.join("notes.txt"), "mine").unwrap();
    let second = run(&[]);
    assert_eq!(second.status.code(), Some(2));
    let e = stderr(&second);
    assert!(
        e.contains("--overwrite") && e.contains("earlier run"),
        "{e}"
    );
    assert_eq!(e.trim().lines().count(), 1, "{e}");
    let third = run(&["--overwrite"]);
    assert!(third.status.success(), "{}", stderr(&third));
    assert!(out.join("summary.json").is_file());
    assert_eq!(
        std::fs::read_to_string(out.join("notes.txt")).unwrap(),
        "mine"
    );
    std::fs::remove_dir_all(&dir).ok();
}

/// A case whose `name` is a path is refused before anything is written when it would be
/// the output folder (no `--out`): exit 2, one line naming the key.
#[test]
fn a_case_name_that_is_a_path_is_refused_as_a_folder() {
    let (dir, case) = short_case("name", "../escape");
    let work = dir.join("work");
    std::fs::create_dir_all(&work).unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_jetgrout"))
        .args(["run", case.to_str().unwrap(), "--quiet"])
        .current_dir(&work)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    let e = stderr(&o);
    assert!(e.contains("`name` = \"../escape\""), "{e}");
    assert_eq!(e.trim().lines().count(), 1, "{e}");
    assert!(!work.join("out").exists() && !work.join("escape").exists());
    assert!(!dir.join("escape").exists());
    std::fs::remove_dir_all(&dir).ok();
}

/// A run whose pressure solves stop short of their tolerance (one iteration allowed) ends
/// with status "unconverged" and exit 3, naming the step and the residual, and keeps its
/// outputs; `--accept-unconverged` makes it exit 0.
#[test]
fn unconverged_solves_exit_3_unless_accepted() {
    let (dir, case) = short_case("unconverged", "tank");
    let text = std::fs::read_to_string(&case).unwrap();
    std::fs::write(
        &case,
        text.replace("[numerics]\n", "[numerics]\nppe_max_iterations = 1\n"),
    )
    .unwrap();
    let out = dir.join("out");
    let o = run_into(&case, &out, &[]);
    assert_eq!(o.status.code(), Some(3), "{}", stderr(&o));
    let error = error_line(&o);
    assert!(
        error.contains("at step 1 ") && error.contains("pressure solve, at relative residual"),
        "{error}"
    );
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(v["status"], "unconverged");
    assert_eq!(v["first_unconverged"]["step"], 1);
    assert!(out.join("final.csv").is_file());
    let accepted = run_into(&case, &out, &["--overwrite", "--accept-unconverged"]);
    assert!(accepted.status.success(), "{}", stderr(&accepted));
    std::fs::remove_dir_all(&dir).ok();
}

/// Fluid that leaves the domain is removed and the run completes, but the user is told once,
/// on stderr, how many particles left and the step the first left at; `summary.json` has the
/// same step. Here gravity of 2000 m/s² upwards throws the tank's water out of its open top.
#[test]
fn fluid_leaving_the_domain_is_reported_with_its_first_step() {
    let (dir, case) = short_case("escape", "tank");
    let text = std::fs::read_to_string(&case).unwrap();
    let text = text.replace(
        "end_time = \"0.01 s\"",
        "end_time = \"0.02 s\"\ngravity = [0, \"2000 m/s2\"]",
    );
    std::fs::write(&case, text).unwrap();
    let out = dir.join("out");
    let o = run_into(&case, &out, &[]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let (removed, step) = (&v["removed_particles"], &v["first_escape"]["step"]);
    assert!(removed.as_u64().unwrap() > 0, "{v}");
    let warning = stderr(&o)
        .lines()
        .find(|l| l.starts_with("warning:") && l.contains("left the domain"))
        .unwrap_or_else(|| panic!("no warning in {}", stderr(&o)))
        .to_string();
    assert!(
        warning.contains(&format!("{removed} of the 600 fluid particles"))
            && warning.contains(&format!("at step {step} ")),
        "{warning}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

/// A domain whose neighbour-search grid would not fit in memory is refused before anything
/// is allocated, naming `[domain]`, with exit 2 (it used to abort the process); a spacing
/// whose particles would not fit is refused naming the spacing.
#[test]
fn a_domain_too_large_for_the_cell_grid_is_refused() {
    let (dir, case) = short_case("domain", "tank");
    let text = std::fs::read_to_string(&case).unwrap().replace(
        "min = [\"-40 mm\", \"-40 mm\"]\nmax = [\"0.24 m\", \"0.4 m\"]",
        "min = [\"-1000 km\", \"-1000 km\"]\nmax = [\"1000 km\", \"1000 km\"]",
    );
    std::fs::write(&case, text).unwrap();
    let o = run_into(&case, &dir.join("out"), &[]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let error = error_line(&o);
    assert!(error.contains("[domain] spans 3.46"), "{error}");
    // A spacing too fine for the memory is named as the spacing, with the share a run may take.
    std::fs::remove_dir_all(&dir).ok();
    let (dir, case) = short_case("spacing", "tank");
    let text = std::fs::read_to_string(&case)
        .unwrap()
        .replace("spacing = \"10 mm\"", "spacing = \"0.01 mm\"");
    std::fs::write(&case, text).unwrap();
    let o = run_into(&case, &dir.join("out"), &[]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let error = error_line(&o);
    assert!(
        error.contains("spacing 0.00001 m would create about")
            && error.contains("more than a run may take (80 % of the"),
        "{error}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

/// SIGINT and SIGTERM stop a run after its step: it writes its checkpoint, `final.csv` and
/// `summary.json` with status "interrupted", says so and how to resume, and exits 130 or
/// 143. Resumed, it finishes with the `final.csv` of the run in one go.
#[test]
fn a_signal_stops_the_run_with_its_final_outputs_and_it_resumes() {
    let (dir, _) = short_case("signal", "tank");
    let whole = dir.join("whole");
    let o = jetgrout(&[
        "demo",
        "dam-break",
        "--out",
        whole.to_str().unwrap(),
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    for (signal, code) in [("-INT", 130), ("-TERM", 143)] {
        let out = dir.join(&signal[1..]);
        let mut child = Command::new(env!("CARGO_BIN_EXE_jetgrout"))
            .args([
                "demo",
                "dam-break",
                "--out",
                out.to_str().unwrap(),
                "--quiet",
            ])
            .stderr(std::process::Stdio::piped())
            .spawn()
            .unwrap();
        // Once the second frame is listed the run is well under way.
        let listed =
            || std::fs::read_to_string(out.join("jetgrout-outputs.txt")).unwrap_or_default();
        while !listed().contains("vtk/frame_00002.vtu") {
            let ended = child.try_wait().unwrap();
            assert!(
                ended.is_none(),
                "the run ended before it was signalled: {ended:?}"
            );
            std::thread::sleep(std::time::Duration::from_millis(50));
        }
        let kill = Command::new("kill")
            .args([signal, &child.id().to_string()])
            .status()
            .unwrap();
        assert!(kill.success());
        let o = child.wait_with_output().unwrap();
        assert_eq!(o.status.code(), Some(code), "{}", stderr(&o));
        assert!(stderr(&o).contains("interrupted at step"), "{}", stderr(&o));
        let v: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap())
                .unwrap();
        assert_eq!(v["status"], "interrupted");
        assert!(v["simulated_time_s"].as_f64().unwrap() < 1.0);
        assert!(out.join("final.csv").is_file());
        let hint = format!(
            "to finish it: jetgrout demo dam-break --resume {}",
            out.display()
        );
        assert!(stderr(&o).contains(&hint), "{}", stderr(&o));
        let o = jetgrout(&[
            "demo",
            "dam-break",
            "--resume",
            out.to_str().unwrap(),
            "--quiet",
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
        let read = |d: &std::path::Path| std::fs::read(d.join("final.csv")).unwrap();
        assert!(read(&out) == read(&whole), "{signal}: final.csv differs");
    }
    // Another case's checkpoint is refused, naming both cases.
    let out = dir.join("INT");
    let o = jetgrout(&[
        "demo",
        "hydrostatic",
        "--resume",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        error_line(&o).contains("a checkpoint of the case \"dam-break\", not of \"hydrostatic\""),
        "{}",
        error_line(&o)
    );
    std::fs::remove_dir_all(&dir).ok();
}

/// `bench --quick --json` prints one object a case with the keys of summary.json, from
/// runs that took steps.
#[test]
fn bench_json_has_the_summary_keys() {
    let o = jetgrout(&["bench", "--quick", "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let rows: Vec<serde_json::Value> = serde_json::from_slice(&o.stdout).unwrap();
    let cases: Vec<&str> = rows.iter().map(|r| r["case"].as_str().unwrap()).collect();
    assert_eq!(
        cases,
        [
            "dam-break",
            "dam-break-3d",
            "three-materials-3d",
            "jet-grouting",
            "uct-60kPa"
        ]
    );
    for r in &rows {
        for key in [
            "spacing_m",
            "particle_steps_per_s",
            "mean_cg_iterations",
            "simulated_s_per_wall_s",
        ] {
            assert!(r[key].as_f64().unwrap() > 0.0, "{key} in {r}");
        }
        for key in [
            "particles",
            "steps",
            "max_cg_iterations",
            "max_viscosity_iterations",
        ] {
            assert!(r[key].as_u64().is_some(), "{key} in {r}");
        }
    }
}

/// A run writes report.html (self-contained: the case as read, the run's health, its
/// charts' data and the case file), and `jetgrout report DIR` builds the same page again
/// from the folder.
#[test]
fn a_run_writes_its_report_and_report_builds_it_again() {
    let (dir, case) = short_case("report", "tank");
    let out = dir.join("out");
    let o = run_into(&case, &out, &[]);
    assert!(o.status.success(), "{}", stderr(&o));
    let page = std::fs::read_to_string(out.join("report.html")).unwrap();
    for needed in [
        "<title>jetgrout run: tank</title>",
        "The case as read",
        "Materials (Table 2)",
        "Run health",
        "How to reproduce",
        "data-chart=\"chart-1\"",
        "name = &quot;tank&quot;",
        "uPlot",
    ] {
        assert!(page.contains(needed), "{needed} missing");
    }
    assert!(!page.contains("src=\"http") && !page.contains("href=\"http"));
    let steps = std::fs::read_to_string(out.join("steps.csv")).unwrap();
    assert!(steps.starts_with("steps,t_end_s,dt_min_s"), "{steps}");
    std::fs::remove_file(out.join("report.html")).unwrap();
    let o = jetgrout(&["report", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(
        std::fs::read_to_string(out.join("report.html")).unwrap(),
        page
    );
    let o = jetgrout(&["report", dir.join("nothing").to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        error_line(&o).contains("summary.json"),
        "{}",
        error_line(&o)
    );
    std::fs::remove_dir_all(&dir).ok();
}

/// `uct`, `fit` and `sweep` write their reports: the curve and qu, the fit's history, and
/// the sweep's table beside the paper's Table 3 when the sweep is the paper's (coarse 2D
/// specimens, a fraction of a second each).
#[test]
fn uct_fit_and_sweep_write_their_reports() {
    let (dir, _) = short_case("soil-reports", "tank");
    let coarse = ["--dimension", "2", "--spacing", "10 mm", "--quiet"];
    let values = "23810 Pa s,22730 Pa s,26315 Pa s,27780 Pa s,28250 Pa s";
    let runs: [(&str, Vec<&str>, &[&str]); 3] = [
        (
            "uct",
            vec!["uct", "--qu", "60kPa"],
            &["qu (peak stress)", "Stress against strain"],
        ),
        (
            "fit",
            vec!["fit", "--qu", "60kPa"],
            &["The fit's history", "off target (%)"],
        ),
        (
            "sweep",
            vec![
                "sweep",
                "--yield-value",
                "50kPa",
                "--plastic-viscosity",
                "23810 Pa s",
                "--parameter",
                "plastic-viscosity",
                "--values",
                values,
            ],
            &["The paper's Table 3", "97.29"],
        ),
    ];
    for (name, args, needed) in runs {
        let out = dir.join(name);
        let mut all = args.clone();
        all.extend(coarse);
        all.extend(["--out", out.to_str().unwrap()]);
        let o = jetgrout(&all);
        assert!(o.status.success(), "{name}: {}", stderr(&o));
        let page = std::fs::read_to_string(out.join("report.html")).unwrap();
        for n in needed {
            assert!(page.contains(n), "{name}: {n} missing");
        }
        assert!(page.contains("data-chart=\"chart-0\""), "{name}: no chart");
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// `case scheme NAME` prints the scheme's every setting as a `[numerics]` section.
#[test]
fn case_scheme_prints_every_setting() {
    let o = jetgrout(&["case", "scheme", "creeping-flow"]);
    assert_eq!(o.status.code(), Some(0));
    let text = String::from_utf8(o.stdout).unwrap();
    for line in [
        "[numerics]",
        "scheme = \"creeping-flow\"",
        "pressure_scheme = \"incremental\"",
        "viscous_form = \"stress\"",
        "source_blend = 0.01",
    ] {
        assert!(text.lines().any(|l| l == line), "{line} in\n{text}");
    }
}
