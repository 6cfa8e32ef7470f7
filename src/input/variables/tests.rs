//! Unit tests of the table, of formulas evaluated through it, and of `$` substitution with it.

use super::*;
use crate::api::NoEngine;
use crate::format;
use crate::input::subst::substitute;

fn def(v: &mut Variables, line: &str) -> CmdResult {
    let args: Vec<String> = line.split_whitespace().map(String::from).collect();
    v.define(&args, &mut NoEngine, &mut |s, vars, env| {
        substitute(s, vars, env, &mut |_| {})
    })
}

#[test]
fn precision_quirk() {
    let mut v = Variables::new();
    def(&mut v, "w equal 1/3").unwrap();
    def(&mut v, "w3 equal v_w*3").unwrap();
    assert_eq!(
        v.string_value("w3", &mut NoEngine).unwrap(),
        "0.999999999999999"
    );
    def(&mut v, "x equal 0.1").unwrap();
    def(&mut v, "y equal v_x*3").unwrap();
    let y = v.compute_equal("y", &mut NoEngine).unwrap();
    assert_eq!(format::fmt_g(y, 20), "0.30000000000000004441");
    assert_eq!(
        format::fmt_g(v.eval_formula("v_w*3", &mut NoEngine).unwrap(), 20),
        "0.99999999999999888978"
    );
}

#[test]
fn styles_and_next() {
    let mut v = Variables::new();
    def(&mut v, "a index x y").unwrap();
    def(&mut v, "a index z").unwrap();
    assert_eq!(v.string_value("a", &mut NoEngine).unwrap(), "x");
    assert!(!v.next(&["a".into()]).unwrap());
    assert_eq!(v.string_value("a", &mut NoEngine).unwrap(), "y");
    assert!(v.next(&["a".into()]).unwrap());
    assert!(v.style("a").is_none());
    def(&mut v, "l loop 8 12 pad").unwrap();
    assert_eq!(v.string_value("l", &mut NoEngine).unwrap(), "08");
    assert!(def(&mut v, "l string q").is_err());
    def(&mut v, "c equal 1").unwrap();
    def(&mut v, "c equal c+").unwrap();
    assert!(v.compute_equal("c", &mut NoEngine).is_err());
    def(&mut v, "r equal v_r+1").unwrap();
    assert!(v
        .compute_equal("r", &mut NoEngine)
        .unwrap_err()
        .msg
        .contains("circular"));
}

#[test]
fn ranmars_matches_lammps() {
    let mut r = RanMars::new(12345);
    assert_eq!(format::fmt_g(r.uniform(), 20), "0.86995309591293334961");
    assert_eq!(format::fmt_g(r.uniform(), 20), "0.010425925254821777344");
}

// formulas (expr) evaluated through the table

fn ev(s: &str) -> f64 {
    let mut vars = Variables::new();
    vars.eval_formula(s, &mut NoEngine).unwrap()
}
fn ev_err(s: &str) -> String {
    let mut vars = Variables::new();
    vars.eval_formula(s, &mut NoEngine).unwrap_err().to_string()
}

#[test]
fn precedence_and_assoc() {
    assert_eq!(ev("2^3^2"), 64.0);
    assert_eq!(ev("-2^2"), 4.0);
    assert_eq!(ev("2^-1"), 0.5);
    assert_eq!(ev("1+2*3"), 7.0);
    assert_eq!(ev("(1+2)*3"), 9.0);
    assert_eq!(ev("10-4-3"), 3.0);
    assert_eq!(ev("8/4/2"), 1.0);
    assert_eq!(ev("-5%3"), -2.0);
    assert_eq!(ev("1<2 && 2<3"), 1.0);
    assert_eq!(ev("1 || 0 && 0"), 1.0);
    assert_eq!(ev("1|^1"), 0.0);
    assert_eq!(ev("!0 == 1"), 1.0);
    assert_eq!(ev("!1+1"), 1.0);
    assert_eq!(ev(" 1.5e1 + .5"), 15.5);
    assert_eq!(ev("1 != 2"), 1.0);
    assert_eq!(ev("0^0"), 1.0);
}

#[test]
fn functions() {
    assert_eq!(ev("sqrt(16)"), 4.0);
    assert_eq!(ev("log(100)"), 2.0);
    assert_eq!(ev("round(2.5)"), 3.0);
    assert_eq!(ev("round(-2.5)"), -2.0);
    assert_eq!(ev("ternary(1>2, 3, 4)"), 4.0);
    assert_eq!(ev("atan2(1,1)*4"), std::f64::consts::PI);
    assert_eq!(ev("sign(-3)"), -1.0);
    assert_eq!(ev("PI"), std::f64::consts::PI);
    assert_eq!(ev("stagger(1000,100)"), 100.0);
    assert_eq!(ev("logfreq(100,4,10)"), 100.0);
    assert_eq!(ev("stride(1000,2000,100)"), 1000.0);
    assert_eq!(ev("extract_setting(world_size)"), 1.0);
    assert_eq!(ev("is_defined(variable,nope)"), 0.0);
}

#[test]
fn errors() {
    assert!(ev_err("1/0").contains("Divide by 0 in variable formula"));
    assert!(ev_err("1%0").contains("Modulo 0"));
    assert!(ev_err("sqrt(-1)").contains("Sqrt of negative"));
    assert!(ev_err("1 = 2").contains("Invalid syntax"));
    assert!(ev_err("+1").contains("Invalid syntax"));
    assert!(ev_err("(1").contains("Invalid syntax"));
    assert!(ev_err("foo(1)").contains("Invalid math/group/special/feature function 'foo()'"));
    assert!(ev_err("step").contains("before simulation box"));
    assert!(ev_err("v_nope").contains("Invalid variable reference v_nope"));
    assert!(ev_err("sqrt(1,2)").contains("Invalid math function"));
    assert!(ev_err("0^-1").contains("Invalid power"));
    // as lmp: an atom vector needs the box before anything else (no box here)
    assert!(ev_err("x").contains("before simulation box"));
}

// `$` substitution with the table

fn sub(vars: &mut Variables, s: &str) -> CmdResult<String> {
    substitute(s, vars, &mut NoEngine, &mut |_| {})
}

#[test]
fn forms() {
    let mut v = Variables::new();
    v.set_index("a", vec!["2".into()]);
    v.set_index("s", vec!["${a}".into()]);
    assert_eq!(
        sub(&mut v, "x $abc ${a} '$a' \"${a}\"").unwrap(),
        "x 2bc 2 '$a' \"${a}\""
    );
    assert_eq!(sub(&mut v, "$(1/3)").unwrap(), "0.33333333333333331483");
    assert_eq!(sub(&mut v, "$(1/3:%.3f)").unwrap(), "0.333");
    assert_eq!(sub(&mut v, "$((1+2)*3)").unwrap(), "9");
    assert_eq!(sub(&mut v, "${s}").unwrap(), "${a}");
    assert_eq!(
        sub(&mut v, "\"\"\"$a\"\"\" $a").unwrap(),
        "\"\"\"$a\"\"\" 2"
    );
    assert!(sub(&mut v, "${b").is_err());
    assert!(sub(&mut v, "$(1").is_err());
    assert!(sub(&mut v, "$").is_err());
    assert!(sub(&mut v, "$(1:%d)").is_err());
    assert!(sub(&mut v, "${zz}")
        .unwrap_err()
        .msg
        .contains("illegal variable zz"));
}

#[test]
fn progress_lines() {
    let mut v = Variables::new();
    v.set_index("a", vec!["1".into()]);
    let mut seen = Vec::new();
    substitute("p $a $a", &mut v, &mut NoEngine, &mut |s| {
        seen.push(s.to_string())
    })
    .unwrap();
    assert_eq!(seen, vec!["p 1 $a", "p 1 1"]);
}
