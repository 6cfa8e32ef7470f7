//! Math functions of formulas (`sqrt` … `round`, `atan2`, `ternary`, `random`/`normal`) and
//! the run- and timestep-driven ones (`ramp`, `vdisplace`, `swiggle`, `cwiggle`, `stagger`,
//! `logfreq*`, `stride*`).

use super::eval::{err, invalid_math, map1, rng_err, scalar, zip2, Cx};
use super::{Expr, Mode, Val};
use crate::api::{CmdError, CmdResult};

const MAXBIGINT: f64 = i64::MAX as f64;

impl Cx<'_> {
    pub(super) fn timestep(&mut self) -> f64 {
        match self.env.thermo_keyword("step") {
            Some(Ok(v)) => v,
            _ => 0.0,
        }
    }

    pub(super) fn run_span(&mut self, name: &str) -> CmdResult<(f64, f64, f64)> {
        let begin = self.env.extract_setting("run_beginstep");
        let end = self.env.extract_setting("run_endstep");
        match (begin, end) {
            (Some(b0), Some(e0)) => Ok((b0, e0, self.timestep())),
            _ => Err(CmdError::at(
                format!("Cannot use {name} in variable formula between runs"),
                name,
            )),
        }
    }

    pub(super) fn dt(&mut self) -> f64 {
        match self.env.thermo_keyword("dt") {
            Some(Ok(v)) => v,
            _ => 0.0,
        }
    }

    pub(super) fn args_s(&mut self, name: &str, args: &[Expr], n: usize) -> CmdResult<Vec<Val>> {
        if args.len() != n {
            return Err(invalid_math(name));
        }
        args.iter().map(|a| self.eval(a)).collect()
    }

    pub(super) fn math(&mut self, name: &str, args: &[Expr]) -> CmdResult<Val> {
        let one = |cx: &mut Self, f: fn(f64) -> CmdResult<f64>| -> CmdResult<Val> {
            let v = cx.args_s(name, args, 1)?;
            let v = v.into_iter().next().unwrap_or(Val::S(0.0));
            map1(v, f)
        };
        match name {
            "sqrt" => one(self, |x| {
                if x < 0.0 {
                    Err(err("Sqrt of negative value in variable formula"))
                } else {
                    Ok(x.sqrt())
                }
            }),
            "exp" => one(self, |x| Ok(x.exp())),
            "ln" => one(self, |x| {
                if x <= 0.0 {
                    Err(err("Log of zero/negative value in variable formula"))
                } else {
                    Ok(x.ln())
                }
            }),
            "log" => one(self, |x| {
                if x <= 0.0 {
                    Err(err("Log of zero/negative value in variable formula"))
                } else {
                    Ok(x.log10())
                }
            }),
            "abs" => one(self, |x| Ok(x.abs())),
            "sign" => one(self, |x| Ok(if x >= 0.0 { 1.0 } else { -1.0 })),
            "sin" => one(self, |x| Ok(x.sin())),
            "cos" => one(self, |x| Ok(x.cos())),
            "tan" => one(self, |x| Ok(x.tan())),
            "asin" => one(self, |x| {
                if !(-1.0..=1.0).contains(&x) {
                    Err(err("Arcsin of invalid value in variable formula"))
                } else {
                    Ok(x.asin())
                }
            }),
            "acos" => one(self, |x| {
                if !(-1.0..=1.0).contains(&x) {
                    Err(err("Arccos of invalid value in variable formula"))
                } else {
                    Ok(x.acos())
                }
            }),
            "atan" => one(self, |x| Ok(x.atan())),
            "ceil" => one(self, |x| Ok(x.ceil())),
            "floor" => one(self, |x| Ok(x.floor())),
            // LAMMPS rounds half up: round(2.5) = 3, round(-2.5) = -2
            "round" => one(self, |x| Ok((x + 0.5).floor() + 0.0)),
            "atan2" => {
                let mut v = self.args_s(name, args, 2)?;
                let x = v.pop().unwrap_or(Val::S(0.0));
                let y = v.pop().unwrap_or(Val::S(0.0));
                zip2(y, x, |y, x| Ok(y.atan2(x)))
            }
            "ternary" => {
                let v = self.args_s(name, args, 3)?;
                let mut it = v.into_iter();
                let (c, t, f) = (
                    it.next().unwrap_or(Val::S(0.0)),
                    it.next().unwrap_or(Val::S(0.0)),
                    it.next().unwrap_or(Val::S(0.0)),
                );
                match c {
                    Val::S(c) => Ok(if c != 0.0 { t } else { f }),
                    Val::A(cs) => {
                        let n = cs.len();
                        let get = |v: &Val, k: usize| match v {
                            Val::S(x) => *x,
                            Val::A(a) => a.get(k).copied().unwrap_or(0.0),
                        };
                        Ok(Val::A(
                            (0..n)
                                .map(|k| if cs[k] != 0.0 { get(&t, k) } else { get(&f, k) })
                                .collect(),
                        ))
                    }
                }
            }
            "random" | "normal" => {
                let v = self.args_s(name, args, 3)?;
                let v: Vec<f64> = v
                    .into_iter()
                    .map(|x| scalar(x, name))
                    .collect::<CmdResult<_>>()?;
                let normal = name == "normal";
                if normal && v[1] < 0.0 {
                    return Err(invalid_math(name));
                }
                if self.mode == Mode::Equal {
                    return Ok(Val::S(
                        self.vars
                            .draw_equal(normal, v[0], v[1], v[2])
                            .map_err(|e| rng_err(name, e))?,
                    ));
                }
                // atom- and vector-style formulas draw from the atom-style generator (atom-style
                // ones with random() are evaluated atom by atom in eval_per_atom; this is the
                // whole-vector form, one draw per element in index order)
                self.vars.seed_atom(v[2]).map_err(|e| rng_err(name, e))?;
                let n = if self.mode == Mode::Atom {
                    self.env.nlocal()
                } else {
                    1
                };
                let mut out = Vec::with_capacity(n);
                for _ in 0..n {
                    out.push(self.vars.draw_atom(normal, v[0], v[1])?);
                }
                Ok(if self.mode == Mode::Atom {
                    Val::A(out)
                } else {
                    Val::S(out[0])
                })
            }
            "ramp" => {
                let v = self.args_s(name, args, 2)?;
                let mut it = v.into_iter();
                let x = it.next().unwrap_or(Val::S(0.0));
                let y = it.next().unwrap_or(Val::S(0.0));
                // between runs lmp (22 Jul 2025) gives the first argument, no error
                let Ok((b0, e0, t)) = self.run_span(name) else {
                    return Ok(x);
                };
                let delta = if e0 > b0 { (t - b0) / (e0 - b0) } else { 0.0 };
                zip2(x, y, |x, y| Ok(x + delta * (y - x)))
            }
            "vdisplace" => {
                let v = self.args_s(name, args, 2)?;
                let (b0, _, t) = self.run_span(name)?;
                let delta = self.dt() * (t - b0);
                let mut it = v.into_iter();
                let x = it.next().unwrap_or(Val::S(0.0));
                let y = it.next().unwrap_or(Val::S(0.0));
                zip2(x, y, |x, y| Ok(x + y * delta))
            }
            "swiggle" | "cwiggle" => {
                let v = self.args_s(name, args, 3)?;
                let v: Vec<f64> = v
                    .into_iter()
                    .map(|x| scalar(x, name))
                    .collect::<CmdResult<_>>()?;
                if v[2] <= 0.0 {
                    return Err(invalid_math(name));
                }
                let (b0, _, t) = self.run_span(name)?;
                let omega = 2.0 * std::f64::consts::PI / v[2];
                let arg = omega * self.dt() * (t - b0);
                Ok(Val::S(if name == "swiggle" {
                    v[0] + v[1] * arg.sin()
                } else {
                    v[0] + v[1] * (1.0 - arg.cos())
                }))
            }
            "stagger" | "logfreq" | "logfreq2" | "logfreq3" | "stride" | "stride2" => {
                let n = match name {
                    "stagger" => 2,
                    "stride2" => 6,
                    _ => 3,
                };
                let v = self.args_s(name, args, n)?;
                let v: Vec<i64> = v
                    .into_iter()
                    .map(|x| scalar(x, name).map(|x| x as i64))
                    .collect::<CmdResult<_>>()?;
                let t = self.timestep() as i64;
                stepped(name, &v, t).map(Val::S)
            }
            _ => Err(CmdError::at(
                format!(
                    "Invalid math/group/special/feature function '{name}()' in variable formula"
                ),
                name,
            )),
        }
    }
}

/// Timestep-driven functions (`stagger`, `logfreq*`, `stride*`) at timestep `t`.
/// logfreq / logfreq2: the largest x·z^k <= t (saturating).
fn decade(t: i64, x: i64, z: i64) -> i64 {
    let mut lower = x;
    while t >= z.saturating_mul(lower) {
        lower = lower.saturating_mul(z);
    }
    lower
}

/// The first step after t on the stride z that starts at x (stride, stride2).
fn next_on(t: i64, x: i64, z: i64) -> i64 {
    x + (t - x) / z * z + z
}

/// `val` as the next step, or never (MAXBIGINT) past the last step y.
fn until(val: i64, y: i64) -> f64 {
    if val > y {
        MAXBIGINT
    } else {
        val as f64
    }
}

fn stepped(name: &str, v: &[i64], t: i64) -> CmdResult<f64> {
    let bad = || Err(invalid_math(name));
    match name {
        "stagger" => {
            let (x, y) = (v[0], v[1]);
            if x <= 0 || y <= 0 || x <= y {
                return bad();
            }
            let lower = t / x * x;
            let delta = t - lower;
            Ok(if delta < y { lower + y } else { lower + x } as f64)
        }
        "logfreq" => {
            let (x, y, z) = (v[0], v[1], v[2]);
            if x <= 0 || y <= 0 || z <= 0 || y >= z {
                return bad();
            }
            if t < x {
                return Ok(x as f64);
            }
            let lower = decade(t, x, z);
            let multiple = t / lower;
            Ok(if multiple < y {
                (multiple + 1) * lower
            } else {
                lower * z
            } as f64)
        }
        "logfreq2" => {
            let (x, y, z) = (v[0], v[1], v[2]);
            if x <= 0 || y <= 0 || z <= 0 {
                return bad();
            }
            if t < x {
                return Ok(x as f64);
            }
            let lower = decade(t, x, z);
            let delta = ((z - 1) * lower) as f64 / y as f64;
            let count = ((t - lower) as f64 / delta).floor();
            Ok((lower as f64 + (count + 1.0) * delta).ceil())
        }
        "logfreq3" => {
            let (x, y, z) = (v[0], v[1], v[2]);
            if x <= 0 || y <= 1 || z <= x {
                return bad();
            }
            if t < x {
                return Ok(x as f64);
            }
            let ratio = (z as f64 / x as f64).powf(1.0 / (y - 1) as f64);
            let mut prev = x;
            for k in 1..y {
                let mut p = (x as f64 * ratio.powi(k as i32)).round() as i64;
                if p <= prev {
                    p = prev + 1;
                }
                if p > t {
                    return Ok(p.min(z) as f64);
                }
                prev = p;
            }
            Ok(MAXBIGINT)
        }
        "stride" => {
            let (x, y, z) = (v[0], v[1], v[2]);
            if x < 0 || y < 0 || z <= 0 || x > y {
                return bad();
            }
            Ok(if t < x {
                x as f64
            } else if t < y {
                until(next_on(t, x, z), y)
            } else {
                MAXBIGINT
            })
        }
        _ => {
            let (x, y, z, a, bb, c) = (v[0], v[1], v[2], v[3], v[4], v[5]);
            if x < 0 || y < 0 || z <= 0 || x > y || a < x || bb > y || a > bb || c <= 0 {
                return bad();
            }
            Ok(if t < x {
                x as f64
            } else if t < y {
                if t < a || t > bb {
                    let mut val = next_on(t, x, z);
                    if t < a && val > a {
                        val = a;
                    }
                    until(val, y)
                } else {
                    let val = next_on(t, a, c);
                    if val > bb {
                        until(next_on(bb, x, z), y)
                    } else {
                        val as f64
                    }
                }
            } else {
                MAXBIGINT
            })
        }
    }
}
