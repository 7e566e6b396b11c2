//! Python arguments read into the plain values of ep-cli's typed requests, each refusal a
//! `ValueError` that names the keyword: states and points as 1-D sequences of finite numbers
//! (lists, tuples, NumPy arrays), parameters as a dict of numbers, settings in their domains.

use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::errors::bad_input;

/// `value` as a 1-D sequence of finite numbers (a list, a tuple, a 1-D NumPy array); `what`
/// names it in the message.
pub fn numbers(value: &Bound<'_, PyAny>, what: &str) -> PyResult<Vec<f64>> {
    let shape_error = || bad_input(format!("{what} must be a 1-D sequence of numbers"));
    if value.is_instance_of::<pyo3::types::PyString>() {
        return Err(shape_error());
    }
    let mut out = Vec::new();
    for (k, item) in value.try_iter().map_err(|_| shape_error())?.enumerate() {
        let v: f64 = item?.extract().map_err(|_| shape_error())?;
        if !v.is_finite() {
            return Err(bad_input(format!("{what}[{k}] = {v} is not finite")));
        }
        out.push(v);
    }
    Ok(out)
}

/// `params` (a dict name -> number, or `None` for none) as `(name, value)` pairs in the dict's
/// order; every value finite.
pub fn parameters(params: Option<&Bound<'_, PyDict>>) -> PyResult<Vec<(String, f64)>> {
    let Some(params) = params else {
        return Ok(Vec::new());
    };
    let mut out = Vec::new();
    for (key, value) in params.iter() {
        let name: String = key
            .extract()
            .map_err(|_| bad_input(format!("parameter names must be strings, got {key}")))?;
        let v: f64 = value
            .extract()
            .map_err(|_| bad_input(format!("parameter {name} = {value} is not a number")))?;
        if !v.is_finite() {
            return Err(bad_input(format!("parameter {name} = {v} is not finite")));
        }
        out.push((name, v));
    }
    Ok(out)
}

/// `value` unless it is not finite.
pub fn finite(name: &str, value: f64) -> PyResult<f64> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(bad_input(format!("{name} = {value} is not finite")))
    }
}

/// `value` unless it is not finite and `> 0` (steps, tolerances).
pub fn positive(name: &str, value: f64) -> PyResult<f64> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(bad_input(format!(
            "{name} = {value} must be finite and > 0"
        )))
    }
}

/// `value` unless it is not finite and `>= 0` (end times).
pub fn non_negative(name: &str, value: f64) -> PyResult<f64> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(bad_input(format!(
            "{name} = {value} must be finite and >= 0"
        )))
    }
}

/// `value` as a count `>= 1` (recording strides, step budgets).
pub fn count(name: &str, value: i64) -> PyResult<usize> {
    usize::try_from(value)
        .ok()
        .filter(|&n| n >= 1)
        .ok_or_else(|| bad_input(format!("{name} = {value} must be a whole number >= 1")))
}

/// `value` as times: a 1-D sequence (list, tuple, NumPy array) of numbers.
pub fn times(value: &Bound<'_, PyAny>) -> PyResult<Vec<f64>> {
    let shape_error = || bad_input("t must be a number or a 1-D sequence of numbers");
    if value.is_instance_of::<pyo3::types::PyString>() {
        return Err(shape_error());
    }
    let mut out = Vec::new();
    for item in value.try_iter().map_err(|_| shape_error())? {
        out.push(item?.extract::<f64>().map_err(|_| shape_error())?);
    }
    Ok(out)
}
