//! Quantities with units in case files: a plain number is SI; a string is a number followed
//! by a unit ("10 mm", "0.52 m/min", "18 MPa", "90 L/min", "20 rpm"). Each key expects one
//! dimension, and a unit of another dimension is an error that names it.

use serde::Deserialize;

/// The physical dimension a key expects.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Dimension {
    Length,
    Time,
    Velocity,
    Acceleration,
    Pressure,
    Density,
    Viscosity,
    FlowRate,
    AngularVelocity,
    Compressibility,
    /// Shear or strain rate.
    Rate,
    SurfaceTension,
    Dimensionless,
}

impl Dimension {
    /// Units accepted for this dimension, with their factor to SI.
    fn units(self) -> &'static [(&'static str, f64)] {
        use std::f64::consts::PI;
        match self {
            Dimension::Length => &[
                ("m", 1.0),
                ("cm", 1e-2),
                ("mm", 1e-3),
                ("um", 1e-6),
                ("km", 1e3),
            ],
            Dimension::Time => &[
                ("s", 1.0),
                ("ms", 1e-3),
                ("us", 1e-6),
                ("min", 60.0),
                ("h", 3600.0),
            ],
            Dimension::Velocity => &[
                ("m/s", 1.0),
                ("mm/s", 1e-3),
                ("cm/s", 1e-2),
                ("m/min", 1.0 / 60.0),
                ("cm/min", 1e-2 / 60.0),
                ("mm/min", 1e-3 / 60.0),
                ("km/h", 1.0 / 3.6),
            ],
            Dimension::Acceleration => &[("m/s2", 1.0), ("m/s^2", 1.0), ("g", 9.80665)],
            Dimension::Pressure => &[
                ("Pa", 1.0),
                ("kPa", 1e3),
                ("MPa", 1e6),
                ("GPa", 1e9),
                ("bar", 1e5),
                ("N/m2", 1.0),
            ],
            Dimension::Density => &[
                ("kg/m3", 1.0),
                ("kg/m^3", 1.0),
                ("g/cm3", 1e3),
                ("t/m3", 1e3),
            ],
            Dimension::Viscosity => &[
                ("Pa s", 1.0),
                ("Pa.s", 1.0),
                ("Pa*s", 1.0),
                ("mPa s", 1e-3),
                ("mPa.s", 1e-3),
                ("cP", 1e-3),
                ("P", 0.1),
            ],
            Dimension::FlowRate => &[
                ("m3/s", 1.0),
                ("m^3/s", 1.0),
                ("L/min", 1e-3 / 60.0),
                ("l/min", 1e-3 / 60.0),
                ("L/s", 1e-3),
                ("m3/min", 1.0 / 60.0),
                ("m3/h", 1.0 / 3600.0),
            ],
            Dimension::AngularVelocity => &[
                ("rad/s", 1.0),
                ("rpm", 2.0 * PI / 60.0),
                ("deg/s", PI / 180.0),
            ],
            Dimension::Compressibility => &[("1/Pa", 1.0), ("1/MPa", 1e-6), ("1/GPa", 1e-9)],
            Dimension::Rate => &[("1/s", 1.0), ("1/min", 1.0 / 60.0), ("%/min", 1e-2 / 60.0)],
            Dimension::SurfaceTension => &[("N/m", 1.0), ("mN/m", 1e-3)],
            Dimension::Dimensionless => &[("", 1.0), ("%", 1e-2)],
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Dimension::Length => "a length",
            Dimension::Time => "a time",
            Dimension::Velocity => "a velocity",
            Dimension::Acceleration => "an acceleration",
            Dimension::Pressure => "a pressure",
            Dimension::Density => "a density",
            Dimension::Viscosity => "a dynamic viscosity",
            Dimension::FlowRate => "a flow rate",
            Dimension::AngularVelocity => "a rotation speed",
            Dimension::Compressibility => "a compressibility",
            Dimension::Rate => "a rate",
            Dimension::SurfaceTension => "a surface tension",
            Dimension::Dimensionless => "a pure number",
        }
    }

    fn unit_list(self) -> String {
        self.units()
            .iter()
            .map(|(u, _)| *u)
            .filter(|u| !u.is_empty())
            .collect::<Vec<_>>()
            .join(", ")
    }
}

/// A quantity as written in a case file: a number (SI) or a string with a unit.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(untagged)]
pub enum Quantity {
    Number(f64),
    Text(String),
}

impl From<f64> for Quantity {
    fn from(v: f64) -> Self {
        Quantity::Number(v)
    }
}

/// Converts a quantity to SI, or says what is wrong with it.
pub fn to_si(q: &Quantity, dim: Dimension) -> Result<f64, String> {
    match q {
        Quantity::Number(v) => Ok(*v),
        Quantity::Text(s) => parse(s, dim),
    }
}

/// Parses "number unit" (the space is optional) into SI.
pub fn parse(text: &str, dim: Dimension) -> Result<f64, String> {
    let t = text.trim();
    let split = t
        .char_indices()
        .find(|&(i, c)| {
            !(c.is_ascii_digit()
                || c == '.'
                || c == '-'
                || c == '+'
                || ((c == 'e' || c == 'E')
                    && i > 0
                    && t[i + 1..]
                        .starts_with(|d: char| d.is_ascii_digit() || d == '-' || d == '+')))
        })
        .map_or(t.len(), |(i, _)| i);
    let (num, unit) = t.split_at(split);
    let value: f64 = num
        .trim()
        .parse()
        .map_err(|_| format!("\"{text}\" does not start with a number"))?;
    let unit = unit.trim();
    dim.units()
        .iter()
        .find(|(u, _)| *u == unit)
        .map(|(_, f)| value * f)
        .ok_or_else(|| {
            if unit.is_empty() {
                format!(
                    "\"{text}\" has no unit; write {} with a unit ({}) or a plain number in SI",
                    dim.name(),
                    dim.unit_list()
                )
            } else {
                format!(
                    "unknown unit \"{unit}\" in \"{text}\" for {} (use one of: {})",
                    dim.name(),
                    dim.unit_list()
                )
            }
        })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn converts_the_units_of_table_1() {
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b.abs().max(1.0);
        assert!(close(parse("10 mm", Dimension::Length).unwrap(), 0.01));
        assert!(close(
            parse("0.52 m/min", Dimension::Velocity).unwrap(),
            0.52 / 60.0
        ));
        assert!(close(parse("18 MPa", Dimension::Pressure).unwrap(), 18e6));
        assert!(close(
            parse("90 L/min", Dimension::FlowRate).unwrap(),
            1.5e-3
        ));
        assert!(close(
            parse("20 rpm", Dimension::AngularVelocity).unwrap(),
            20.0 * std::f64::consts::TAU / 60.0
        ));
        assert!(close(
            parse("1e-3 Pa s", Dimension::Viscosity).unwrap(),
            1e-3
        ));
        assert!(close(parse("2.5e-4s", Dimension::Time).unwrap(), 2.5e-4));
        assert!(close(
            parse("-9.81 m/s2", Dimension::Acceleration).unwrap(),
            -9.81
        ));
    }

    #[test]
    fn wrong_or_missing_units_are_named() {
        let e = parse("18 MPa", Dimension::Length).unwrap_err();
        assert!(e.contains("\"MPa\"") && e.contains("a length"), "{e}");
        assert!(
            parse("12", Dimension::Length)
                .unwrap_err()
                .contains("no unit")
        );
        assert!(
            parse("abc", Dimension::Length)
                .unwrap_err()
                .contains("number")
        );
        assert_eq!(parse("50 %", Dimension::Dimensionless).unwrap(), 0.5);
    }
}
