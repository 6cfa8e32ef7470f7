//! `dmp._core`: the Python extension over `dmp::embed::Session`. Thin on purpose: every call
//! maps to one Session method, errors become `dmp.DmpError` (an `Exception`, as the `lammps`
//! module raises) carrying dmp's message with file and line, an interrupted run becomes
//! `KeyboardInterrupt`, and a panic is caught here and raised, never unwound into Python.
//! The `lammps`-compatible API (names, defaults, return types) is the Python layer in dmp/.

use dmp::embed::{self, Value};
use pyo3::exceptions::{PyException, PyKeyboardInterrupt};
use pyo3::prelude::*;
use pyo3::types::PyBytes;
use std::panic::{catch_unwind, AssertUnwindSafe};

pyo3::create_exception!(_core, DmpError, PyException, "An error reported by dmp.");

/// Run `f`, turning a panic into DmpError (the session may be inconsistent afterwards, but
/// the Python process goes on).
fn guard<T>(f: impl FnOnce() -> PyResult<T>) -> PyResult<T> {
    match catch_unwind(AssertUnwindSafe(f)) {
        Ok(r) => r,
        Err(p) => {
            let what = p
                .downcast_ref::<String>()
                .map(String::as_str)
                .or_else(|| p.downcast_ref::<&str>().copied())
                .unwrap_or("unknown panic");
            Err(DmpError::new_err(format!("dmp internal error: {what}")))
        }
    }
}

fn deck_err(e: dmp::input::DeckError) -> PyErr {
    if e.msg == embed::INTERRUPTED {
        return PyKeyboardInterrupt::new_err(e.to_string());
    }
    DmpError::new_err(e.to_string())
}

fn cmd_err(e: dmp::api::CmdError) -> PyErr {
    match e.hint {
        Some(h) => DmpError::new_err(format!("ERROR: {}; {h}", e.msg)),
        None => DmpError::new_err(format!("ERROR: {}", e.msg)),
    }
}

fn value(py: Python<'_>, v: Option<Value>) -> PyResult<Py<PyAny>> {
    Ok(match v {
        None => py.None(),
        Some(Value::Int(x)) => x.into_pyobject(py)?.into_any().unbind(),
        Some(Value::Double(x)) => x.into_pyobject(py)?.into_any().unbind(),
        Some(Value::Ints(x)) => x.into_pyobject(py)?.into_any().unbind(),
        Some(Value::Doubles(x)) => x.into_pyobject(py)?.into_any().unbind(),
        Some(Value::Str(x)) => x.into_pyobject(py)?.into_any().unbind(),
    })
}

fn f64_bytes<'py>(py: Python<'py>, v: &[f64]) -> Bound<'py, PyBytes> {
    let b: Vec<u8> = v.iter().flat_map(|x| x.to_ne_bytes()).collect();
    PyBytes::new(py, &b)
}

/// The host side of Ctrl-C: Python's pending-signal check, polled by the run loop.
fn python_interrupted() -> bool {
    Python::attach(|py| py.check_signals().is_err())
}

#[pyclass(unsendable, module = "dmp._core")]
struct Session {
    s: embed::Session,
}

#[pymethods]
impl Session {
    #[new]
    fn new(args: Vec<String>) -> PyResult<Self> {
        guard(|| {
            embed::Session::new(&args)
                .map(|s| Session { s })
                .map_err(|e| DmpError::new_err(format!("ERROR: {e}")))
        })
    }
    fn command(&mut self, line: &str) -> PyResult<()> {
        guard(|| self.s.command(line).map_err(deck_err))
    }
    fn commands_string(&mut self, text: &str) -> PyResult<()> {
        guard(|| self.s.commands_string(text).map_err(deck_err))
    }
    fn file(&mut self, path: &str) -> PyResult<()> {
        guard(|| self.s.file(path).map_err(deck_err))
    }
    fn close(&mut self) -> PyResult<()> {
        guard(|| {
            self.s.close();
            Ok(())
        })
    }
    #[getter]
    fn closed(&self) -> bool {
        self.s.is_closed()
    }
    fn expand(&mut self, line: &str) -> PyResult<String> {
        guard(|| self.s.expand(line).map_err(cmd_err))
    }
    fn eval(&mut self, expr: &str) -> PyResult<f64> {
        guard(|| self.s.eval(expr).map_err(cmd_err))
    }
    fn natoms(&mut self) -> PyResult<usize> {
        guard(|| Ok(self.s.natoms()))
    }
    fn extract_setting(&mut self, name: &str) -> PyResult<i64> {
        guard(|| Ok(self.s.extract_setting(name).unwrap_or(-1)))
    }
    fn get_thermo(&mut self, name: &str) -> PyResult<f64> {
        guard(|| self.s.get_thermo(name).map_err(cmd_err))
    }
    fn last_thermo_step(&mut self) -> PyResult<i64> {
        guard(|| Ok(self.s.last_thermo_step().map_or(-1, |s| s as i64)))
    }
    /// [(column, value, is_int)] of the last thermo output, or None before any.
    fn last_thermo(&mut self) -> PyResult<Option<Vec<(String, f64, bool)>>> {
        guard(|| {
            let t = self.s.last_thermo().map_err(cmd_err)?;
            Ok(t.map(|v| v.into_iter().map(|f| (f.name, f.value, f.int)).collect()))
        })
    }
    fn extract_global_datatype(&mut self, name: &str) -> PyResult<i32> {
        guard(|| Ok(self.s.extract_global_datatype(name).unwrap_or(-1)))
    }
    fn extract_global(&mut self, py: Python<'_>, name: &str) -> PyResult<Py<PyAny>> {
        guard(|| value(py, self.s.extract_global(name)))
    }
    fn extract_box(&mut self) -> PyResult<([f64; 3], [f64; 3], [i32; 3])> {
        guard(|| Ok(self.s.extract_box()))
    }
    fn reset_box(&mut self, lo: [f64; 3], hi: [f64; 3], tilt: [f64; 3]) -> PyResult<()> {
        guard(|| self.s.reset_box(lo, hi, tilt).map_err(cmd_err))
    }
    fn variable_datatype(&mut self, name: &str) -> PyResult<i32> {
        guard(|| Ok(self.s.variable_datatype(name).unwrap_or(-1)))
    }
    #[pyo3(signature = (name, group, vartype))]
    fn extract_variable(
        &mut self,
        py: Python<'_>,
        name: &str,
        group: Option<&str>,
        vartype: i32,
    ) -> PyResult<Py<PyAny>> {
        guard(|| {
            let v = self
                .s
                .extract_variable(name, group, vartype)
                .map_err(cmd_err)?;
            value(py, v)
        })
    }
    fn set_string_variable(&mut self, name: &str, value: &str) -> PyResult<i32> {
        guard(|| self.s.set_string_variable(name, value).map_err(cmd_err))
    }
    fn set_internal_variable(&mut self, name: &str, value: f64) -> PyResult<i32> {
        guard(|| self.s.set_internal_variable(name, value).map_err(cmd_err))
    }
    /// (has scalar, global vector length, per-atom columns or None).
    fn compute_shape(&mut self, id: &str) -> PyResult<(bool, usize, Option<usize>)> {
        guard(|| self.s.compute_shape(id).map_err(cmd_err))
    }
    fn compute_scalar(&mut self, id: &str) -> PyResult<f64> {
        guard(|| self.s.compute_scalar(id).map_err(cmd_err))
    }
    /// The global vector as native-endian f64 bytes.
    fn compute_vector<'py>(&mut self, py: Python<'py>, id: &str) -> PyResult<Bound<'py, PyBytes>> {
        guard(|| Ok(f64_bytes(py, &self.s.compute_vector(id).map_err(cmd_err)?)))
    }
    /// (per-atom values as f64 bytes, row-major, columns: 0 for a vector).
    fn compute_peratom<'py>(
        &mut self,
        py: Python<'py>,
        id: &str,
    ) -> PyResult<(Bound<'py, PyBytes>, usize)> {
        guard(|| {
            let (v, cols) = self.s.compute_peratom(id).map_err(cmd_err)?;
            Ok((f64_bytes(py, &v), cols))
        })
    }
    #[pyo3(signature = (id, nrow=None))]
    fn fix_global(&mut self, id: &str, nrow: Option<usize>) -> PyResult<f64> {
        guard(|| self.s.fix_global(id, nrow).map_err(cmd_err))
    }
    fn fix_vector_len(&mut self, id: &str) -> PyResult<usize> {
        guard(|| self.s.fix_vector_len(id).map_err(cmd_err))
    }
    fn fix_peratom<'py>(
        &mut self,
        py: Python<'py>,
        id: &str,
    ) -> PyResult<Option<Bound<'py, PyBytes>>> {
        guard(|| {
            let v = self.s.fix_peratom(id).map_err(cmd_err)?;
            Ok(v.map(|v| f64_bytes(py, &v)))
        })
    }
    /// (address, LAMMPS data type, rows, columns) of a per-atom property in dmp's memory.
    fn atom_view(&mut self, name: &str) -> PyResult<Option<(usize, i32, usize, usize)>> {
        guard(|| {
            Ok(self
                .s
                .atom_view(name)
                .map(|v| (v.addr, v.dtype, v.rows, v.cols)))
        })
    }
    fn gather<'py>(
        &mut self,
        py: Python<'py>,
        name: &str,
        count: usize,
    ) -> PyResult<Bound<'py, PyBytes>> {
        guard(|| Ok(f64_bytes(py, &self.s.gather(name, count).map_err(cmd_err)?)))
    }
    /// `data`: native-endian f64 bytes, `count` per atom in atom-ID order.
    fn scatter(&mut self, name: &str, count: usize, data: &[u8]) -> PyResult<()> {
        guard(|| {
            let v: Vec<f64> = data
                .chunks_exact(8)
                .map(|c| f64::from_ne_bytes(c.try_into().expect("8-byte chunk")))
                .collect();
            self.s.scatter(name, count, &v).map_err(cmd_err)
        })
    }
    fn available_styles(&mut self, category: &str) -> PyResult<Vec<String>> {
        guard(|| Ok(self.s.available_styles(category)))
    }
    fn available_ids(&mut self, category: &str) -> PyResult<Vec<String>> {
        guard(|| Ok(self.s.available_ids(category)))
    }
}

#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    embed::set_interrupt_poll(python_interrupted);
    m.add_class::<Session>()?;
    m.add("DmpError", m.py().get_type::<DmpError>())?;
    m.add("LAMMPS_VERSION", embed::LAMMPS_VERSION)?;
    m.add("INPUT_BANNER", dmp::input::BANNER)?;
    Ok(())
}
