//! `jetgrout plot`: a chart of columns of a CSV file (a run's `column.csv`, a UCT's
//! `stress_strain.csv`, a study's table), so that the figures in docs/ come from a command
//! anyone can rerun. Empty cells are gaps: a series may have fewer points than the x column.

use jetgrout::plots::{Plot, Series, Style, write_png};
use std::path::{Path, PathBuf};

#[derive(clap::Args)]
pub struct PlotArgs {
    /// The CSV file, with a header row naming its columns.
    pub file: PathBuf,
    /// The column on the x axis.
    #[arg(long)]
    pub x: String,
    /// The columns to draw against it, comma-separated.
    #[arg(long)]
    pub y: String,
    /// The PNG to write.
    #[arg(long)]
    pub out: PathBuf,
    #[arg(long, default_value = "")]
    pub title: String,
    /// Axis labels (default: the column names).
    #[arg(long)]
    pub x_label: Option<String>,
    #[arg(long)]
    pub y_label: Option<String>,
    /// Lines through the points instead of markers.
    #[arg(long)]
    pub lines: bool,
}

/// Reads the columns `x` and `ys` of `path`: one (x, y) list per y column, empty cells left out.
fn read(path: &Path, x: &str, ys: &[&str]) -> Result<Vec<Vec<(f64, f64)>>, String> {
    let mut reader =
        csv::Reader::from_path(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let header = reader
        .headers()
        .map_err(|e| format!("{}: {e}", path.display()))?
        .clone();
    let column = |name: &str| {
        header.iter().position(|h| h.trim() == name).ok_or_else(|| {
            format!(
                "{}: no column \"{name}\" (columns: {})",
                path.display(),
                header.iter().collect::<Vec<_>>().join(", ")
            )
        })
    };
    let xi = column(x)?;
    let yi = ys
        .iter()
        .map(|y| column(y))
        .collect::<Result<Vec<_>, _>>()?;
    let mut series = vec![Vec::new(); ys.len()];
    for (row, record) in reader.records().enumerate() {
        let record = record.map_err(|e| format!("{}: {e}", path.display()))?;
        let cell = |i: usize| -> Result<Option<f64>, String> {
            let text = record.get(i).unwrap_or("").trim();
            if text.is_empty() {
                return Ok(None);
            }
            text.parse().map(Some).map_err(|_| {
                format!(
                    "{}: row {}, column \"{}\": \"{text}\" is not a number",
                    path.display(),
                    row + 2,
                    &header[i]
                )
            })
        };
        let Some(xv) = cell(xi)? else { continue };
        for (s, &i) in series.iter_mut().zip(&yi) {
            if let Some(yv) = cell(i)? {
                s.push((xv, yv));
            }
        }
    }
    Ok(series)
}

pub fn plot(a: &PlotArgs) -> Result<(), String> {
    let ys: Vec<&str> = a.y.split(',').map(str::trim).collect();
    let points = read(&a.file, &a.x, &ys)?;
    let style = if a.lines { Style::Line } else { Style::Markers };
    let series = ys
        .iter()
        .zip(points)
        .map(|(name, pts)| Series {
            label: name.to_string(),
            points: pts,
            style,
        })
        .collect();
    let chart = Plot {
        title: a.title.clone(),
        x_label: a.x_label.clone().unwrap_or_else(|| a.x.clone()),
        y_label: a.y_label.clone().unwrap_or_else(|| ys.join(", ")),
        series,
        x_range: None,
        y_range: None,
    };
    write_png(&chart, &a.out).map_err(|e| format!("{}: {e}", a.out.display()))?;
    println!("wrote {}", a.out.display());
    Ok(())
}
