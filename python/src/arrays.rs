//! Array-likes in, numpy arrays out: every input is converted by
//! `numpy.asarray` and checked (shape, finiteness, integer type, range)
//! with a message that names the argument; every output is a new array
//! owned by Python.

use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyArray2, PyArrayDyn, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::prelude::*;

use crate::errors::input_error;

/// `numpy.asarray(value, dtype)` with the argument's name in the error.
fn as_numpy<'py>(
    value: &Bound<'py, PyAny>,
    dtype: Option<&str>,
    what: &str,
) -> PyResult<Bound<'py, PyAny>> {
    let numpy = value.py().import("numpy")?;
    numpy
        .call_method1("asarray", (value, dtype))
        .map_err(|error| {
            input_error(format!(
                "{what}: cannot be read as an array of numbers ({error})"
            ))
        })
}

/// A float64 array of any shape, with its shape.
fn floats(value: &Bound<'_, PyAny>, what: &str) -> PyResult<(Vec<usize>, Vec<f64>)> {
    let array = as_numpy(value, Some("float64"), what)?;
    let array = array
        .cast::<PyArrayDyn<f64>>()
        .map_err(|_| input_error(format!("{what}: not a float64 array")))?;
    let shape = array.shape().to_vec();
    let data: Vec<f64> = array.readonly().as_array().iter().copied().collect();
    if let Some(position) = data.iter().position(|x| !x.is_finite()) {
        return Err(input_error(format!(
            "{what}: entry {position} (in C order) is {}, not a finite number",
            data[position]
        )));
    }
    Ok((shape, data))
}

/// An int64 array of any shape, with its shape; refuses floats and
/// negative values (they are indices or counts).
fn naturals(value: &Bound<'_, PyAny>, what: &str) -> PyResult<(Vec<usize>, Vec<usize>)> {
    let array = as_numpy(value, None, what)?;
    let size: usize = array.getattr("size")?.extract()?;
    let kind: String = array.getattr("dtype")?.getattr("kind")?.extract()?;
    if size > 0 && kind != "i" && kind != "u" {
        let dtype = array.getattr("dtype")?.str()?.to_string();
        return Err(input_error(format!(
            "{what}: expected integers (node or element numbers), got an array of {dtype}"
        )));
    }
    let array = array.call_method1("astype", ("int64",))?;
    let array = array
        .cast::<PyArrayDyn<i64>>()
        .map_err(|_| input_error(format!("{what}: not an int64 array")))?;
    let shape = array.shape().to_vec();
    let mut data = Vec::with_capacity(size);
    for (position, &x) in array.readonly().as_array().iter().enumerate() {
        if x < 0 {
            return Err(input_error(format!(
                "{what}: entry {position} (in C order) is {x}; numbers start at 0"
            )));
        }
        data.push(x as usize);
    }
    Ok((shape, data))
}

/// An `(n, 2)` array of finite coordinates.
pub fn points(value: &Bound<'_, PyAny>, what: &str) -> PyResult<Vec<[f64; 2]>> {
    let (shape, data) = floats(value, what)?;
    if shape.len() != 2 || shape[1] != 2 {
        return Err(input_error(format!(
            "{what}: expected an array of shape (n, 2), got shape {shape:?}"
        )));
    }
    Ok(data.chunks_exact(2).map(|p| [p[0], p[1]]).collect())
}

/// A point or vector of two finite components.
pub fn pair(value: &Bound<'_, PyAny>, what: &str) -> PyResult<[f64; 2]> {
    let (shape, data) = floats(value, what)?;
    if shape != [2] {
        return Err(input_error(format!(
            "{what}: expected two numbers (x, y), got an array of shape {shape:?}"
        )));
    }
    Ok([data[0], data[1]])
}

/// A finite number.
pub fn number(value: f64, what: &str) -> PyResult<f64> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(input_error(format!(
            "{what}: {value} is not a finite number"
        )))
    }
}

/// A one-dimensional array of finite numbers.
pub fn vector(value: &Bound<'_, PyAny>, what: &str) -> PyResult<Vec<f64>> {
    let (shape, data) = floats(value, what)?;
    if shape.len() != 1 {
        return Err(input_error(format!(
            "{what}: expected a one-dimensional array, got shape {shape:?}"
        )));
    }
    Ok(data)
}

/// A vector of length 2 (uniform) or an `(n, 2)` field, flattened
/// node-major; `None` for a uniform one.
pub enum NodalValues {
    /// The same vector at every node.
    Uniform([f64; 2]),
    /// One vector per node, flattened `[x0, y0, x1, y1, ...]`.
    Field(Vec<f64>),
}

/// Two numbers, or an `(n, 2)` array with `n` the number of nodes.
pub fn nodal_values(value: &Bound<'_, PyAny>, nodes: usize, what: &str) -> PyResult<NodalValues> {
    let (shape, data) = floats(value, what)?;
    match shape.as_slice() {
        [2] => Ok(NodalValues::Uniform([data[0], data[1]])),
        [n, 2] if *n == nodes => Ok(NodalValues::Field(data)),
        _ => Err(input_error(format!(
            "{what}: expected two numbers (the same at every node) or an array of shape ({nodes}, 2), got shape {shape:?}"
        ))),
    }
}

/// A one-dimensional array of node numbers, each below `count` when given.
pub fn indices(value: &Bound<'_, PyAny>, count: Option<usize>, what: &str) -> PyResult<Vec<usize>> {
    let (shape, data) = naturals(value, what)?;
    if shape.len() != 1 {
        return Err(input_error(format!(
            "{what}: expected a one-dimensional array of node numbers, got shape {shape:?}"
        )));
    }
    check_range(&data, count, what)?;
    Ok(data)
}

/// An `(m, k)` array of node numbers.
pub fn rows<const K: usize>(
    value: &Bound<'_, PyAny>,
    count: Option<usize>,
    what: &str,
) -> PyResult<Vec<[usize; K]>> {
    let (shape, data) = naturals(value, what)?;
    if shape.len() != 2 || shape[1] != K {
        return Err(input_error(format!(
            "{what}: expected an array of shape (m, {K}), got shape {shape:?}"
        )));
    }
    check_range(&data, count, what)?;
    Ok(data
        .chunks_exact(K)
        .map(|row| std::array::from_fn(|k| row[k]))
        .collect())
}

/// Elements as rows of node numbers: an `(m, k)` array, or a sequence of
/// rows of different lengths (a mixed mesh), each of 3, 4, 6, 8 or 9 nodes.
pub fn element_rows(value: &Bound<'_, PyAny>, what: &str) -> PyResult<Vec<Vec<usize>>> {
    let rows: Vec<Vec<usize>> = match naturals(value, what) {
        Ok((shape, data)) => {
            if shape.len() != 2 || shape[1] == 0 {
                return Err(input_error(format!(
                    "{what}: expected an array of shape (m, k) with k = 3, 4, 6, 8 or 9 nodes \
                     per element (or a list of rows for a mixed mesh), got shape {shape:?}"
                )));
            }
            data.chunks_exact(shape[1]).map(<[usize]>::to_vec).collect()
        }
        // A ragged list (a mixed mesh) does not convert to one array.
        Err(error) => {
            let Ok(iter) = value.try_iter() else {
                return Err(error);
            };
            let mut rows = Vec::new();
            for (e, row) in iter.enumerate() {
                let row = row?;
                let (shape, data) = naturals(&row, &format!("{what}: element {e}"))?;
                if shape.len() != 1 {
                    return Err(input_error(format!(
                        "{what}: element {e} is not a row of node numbers (shape {shape:?})"
                    )));
                }
                rows.push(data);
            }
            rows
        }
    };
    Ok(rows)
}

fn check_range(data: &[usize], count: Option<usize>, what: &str) -> PyResult<()> {
    if let Some(count) = count {
        if let Some(position) = data.iter().position(|&i| i >= count) {
            return Err(input_error(format!(
                "{what}: entry {position} is node {}, but there are only {count} nodes (0 to {})",
                data[position],
                count.saturating_sub(1)
            )));
        }
    }
    Ok(())
}

/// A count or index given as a Python int, refused if negative.
pub fn natural(value: i64, what: &str) -> PyResult<usize> {
    usize::try_from(value)
        .map_err(|_| input_error(format!("{what}: {value} is negative; expected 0 or more")))
}

/// A copy of a flat `[x0, y0, x1, y1, ...]` vector as an `(n, 2)` array.
pub fn nodal_array<'py>(py: Python<'py>, flat: &[f64]) -> Bound<'py, PyArray2<f64>> {
    Array2::from_shape_vec((flat.len() / 2, 2), flat.to_vec())
        .expect("a nodal vector has two entries per node")
        .into_pyarray(py)
}

/// A copy of points as an `(n, 2)` array.
pub fn points_array<'py>(py: Python<'py>, points: &[[f64; 2]]) -> Bound<'py, PyArray2<f64>> {
    let flat: Vec<f64> = points.iter().flatten().copied().collect();
    nodal_array(py, &flat)
}

/// A copy of rows of node numbers as an `(m, K)` int64 array.
pub fn rows_array<'py, const K: usize>(
    py: Python<'py>,
    rows: &[[usize; K]],
) -> Bound<'py, PyArray2<i64>> {
    let flat: Vec<i64> = rows.iter().flatten().map(|&i| i as i64).collect();
    Array2::from_shape_vec((rows.len(), K), flat)
        .expect("K entries per row")
        .into_pyarray(py)
}

/// A copy of node numbers as an int64 array.
pub fn index_array<'py>(py: Python<'py>, indices: &[usize]) -> Bound<'py, PyArray1<i64>> {
    let data: Vec<i64> = indices.iter().map(|&i| i as i64).collect();
    data.into_pyarray(py)
}

/// A copy of a vector as a float64 array.
pub fn vector_array<'py>(py: Python<'py>, values: &[f64]) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_slice(py, values)
}
