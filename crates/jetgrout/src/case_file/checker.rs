//! The checks every value goes through: units to SI, ranges, and errors that name the key
//! and its line.

use super::CaseError;
use super::raw::Q;
use crate::units::{Dimension, Quantity, to_si};
use toml::Spanned;

pub(super) struct Checker<'a> {
    pub(super) source: &'a str,
    pub(super) name: &'a str,
}

impl Checker<'_> {
    fn line(&self, span: std::ops::Range<usize>) -> usize {
        self.source[..span.start.min(self.source.len())]
            .matches('\n')
            .count()
            + 1
    }

    pub(super) fn err<T>(
        &self,
        key: &str,
        span: std::ops::Range<usize>,
        message: impl Into<String>,
    ) -> Result<T, CaseError> {
        Err(CaseError::Invalid {
            source_name: self.name.into(),
            key: key.into(),
            line: self.line(span),
            message: message.into(),
        })
    }

    pub(super) fn q(&self, key: &str, q: &Q, dim: Dimension) -> Result<f64, CaseError> {
        match to_si(q.get_ref(), dim) {
            Ok(v) if v.is_finite() => Ok(v),
            Ok(v) => self.err(key, q.span(), format!("{v} is not a finite number")),
            Err(m) => self.err(key, q.span(), m),
        }
    }

    pub(super) fn positive(&self, key: &str, q: &Q, dim: Dimension) -> Result<f64, CaseError> {
        let v = self.q(key, q, dim)?;
        if v > 0.0 {
            Ok(v)
        } else {
            self.err(key, q.span(), format!("must be positive, got {v}"))
        }
    }

    pub(super) fn opt(
        &self,
        key: &str,
        q: &Option<Q>,
        dim: Dimension,
        default: f64,
        lo: f64,
        hi: f64,
    ) -> Result<f64, CaseError> {
        let Some(q) = q else { return Ok(default) };
        let v = self.q(key, q, dim)?;
        if v < lo || v > hi {
            self.err(
                key,
                q.span(),
                format!("{v} is outside the allowed range [{lo}, {hi}]"),
            )
        } else {
            Ok(v)
        }
    }

    pub(super) fn vector(
        &self,
        key: &str,
        v: &Spanned<Vec<Quantity>>,
        dim: usize,
        unit: Dimension,
    ) -> Result<Vec<f64>, CaseError> {
        if v.get_ref().len() != dim {
            return self.err(
                key,
                v.span(),
                format!(
                    "needs {dim} components for a {dim}D case, got {}",
                    v.get_ref().len()
                ),
            );
        }
        v.get_ref()
            .iter()
            .map(|q| match to_si(q, unit) {
                Ok(x) if x.is_finite() => Ok(x),
                Ok(x) => self.err(key, v.span(), format!("{x} is not finite")),
                Err(m) => self.err(key, v.span(), m),
            })
            .collect()
    }
}
