//! C `printf` formatting for one number, as LAMMPS uses it: `%.15g` for `${v}`, `%.20g` for
//! `$(...)`, user formats in `$(x:%10.3f)`, `thermo_modify format`, `dump_modify format`.

/// A parsed `%[flags][width][.prec]conv` with its surrounding literal text.
#[derive(Debug, Clone, PartialEq)]
pub struct Spec {
    pub prefix: String,
    pub suffix: String,
    pub left: bool,
    pub plus: bool,
    pub space: bool,
    pub zero: bool,
    pub alt: bool,
    pub width: usize,
    pub prec: Option<usize>,
    pub conv: char,
}

/// Largest field width or precision a format may ask for.
pub const MAX_FIELD: usize = 100_000;

/// Digits after the point beyond which the decimal expansion of any f64 is all zeros (the
/// smallest subnormal has 1074): longer `%f` precisions are those digits plus zeros.
const EXACT_DECIMALS: usize = 1100;
/// Significant digits beyond which the expansion of any f64 is all zeros (at most 767).
const EXACT_DIGITS: usize = 800;

/// A format as shown in a message: at most 40 characters of it.
fn shorten(fmt: &str) -> String {
    if fmt.chars().count() <= 40 {
        fmt.to_string()
    } else {
        let head: String = fmt.chars().take(40).collect();
        format!("{head}...")
    }
}

/// `s` cut to at most `n` bytes at a character boundary (what C's snprintf into a buffer of
/// n + 1 bytes keeps).
pub fn truncate(mut s: String, n: usize) -> String {
    if s.len() > n {
        let mut k = n;
        while !s.is_char_boundary(k) {
            k -= 1;
        }
        s.truncate(k);
    }
    s
}

/// Parse a format holding exactly one conversion (`%%` allowed as literal).
pub fn parse(fmt: &str) -> Result<Spec, String> {
    let b: Vec<char> = fmt.chars().collect();
    let mut i = 0;
    let mut prefix = String::new();
    while i < b.len() {
        if b[i] == '%' {
            if i + 1 < b.len() && b[i + 1] == '%' {
                prefix.push('%');
                i += 2;
                continue;
            }
            break;
        }
        prefix.push(b[i]);
        i += 1;
    }
    if i >= b.len() {
        return Err(format!("format '{fmt}' has no % conversion"));
    }
    i += 1;
    let (mut left, mut plus, mut space, mut zero, mut alt) = (false, false, false, false, false);
    while i < b.len() && "-+ 0#".contains(b[i]) {
        match b[i] {
            '-' => left = true,
            '+' => plus = true,
            ' ' => space = true,
            '0' => zero = true,
            _ => alt = true,
        }
        i += 1;
    }
    let width = digits(&b, &mut i);
    let mut prec = None;
    if i < b.len() && b[i] == '.' {
        i += 1;
        prec = Some(digits(&b, &mut i));
    }
    // C's printf fails on fields beyond INT_MAX (lmp then prints nothing); fields that large
    // are never meant, and one of a few megabytes per number is no format either: refuse both
    if width > MAX_FIELD || prec.is_some_and(|p| p > MAX_FIELD) {
        let (what, n) = if width > MAX_FIELD {
            ("width", width)
        } else {
            ("precision", prec.unwrap_or(0))
        };
        let n = if n == usize::MAX {
            "beyond 2^64".to_string()
        } else {
            n.to_string()
        };
        return Err(format!(
            "format '{}' has a field {what} of {n}: at most {MAX_FIELD} is allowed",
            shorten(fmt)
        ));
    }
    // length modifiers are accepted and ignored
    while i < b.len() && "hlLqjzt".contains(b[i]) {
        i += 1;
    }
    if i >= b.len() {
        return Err(format!("format '{fmt}' ends inside a conversion"));
    }
    let conv = b[i];
    if !"dieEfFgGsxXuo".contains(conv) {
        return Err(format!(
            "format '{fmt}' has unsupported conversion '%{conv}'"
        ));
    }
    i += 1;
    let mut suffix = String::new();
    while i < b.len() {
        if b[i] == '%' && i + 1 < b.len() && b[i + 1] == '%' {
            suffix.push('%');
            i += 2;
            continue;
        }
        if b[i] == '%' {
            return Err(format!("format '{fmt}' has more than one conversion"));
        }
        suffix.push(b[i]);
        i += 1;
    }
    Ok(Spec {
        prefix,
        suffix,
        left,
        plus,
        space,
        zero,
        alt,
        width,
        prec,
        conv,
    })
}

/// Format a float with a one-conversion C format. Integer conversions truncate like a C cast.
/// The decimal number at b[*i..] (0 if none; saturating), *i moved past it.
fn digits(b: &[char], i: &mut usize) -> usize {
    let mut n = 0usize;
    while *i < b.len() && b[*i].is_ascii_digit() {
        n = n
            .saturating_mul(10)
            .saturating_add(b[*i] as usize - '0' as usize);
        *i += 1;
    }
    n
}

pub fn sprintf(fmt: &str, v: f64) -> Result<String, String> {
    let s = parse(fmt)?;
    Ok(apply(&s, v))
}

/// Format with an already parsed spec (hot path of thermo and dumps).
pub fn apply(s: &Spec, v: f64) -> String {
    let body = match s.conv {
        'd' | 'i' | 'u' => {
            let iv = if v.is_finite() { v.trunc() } else { 0.0 };
            let mut t = format!("{}", iv.abs() as i128);
            if let Some(p) = s.prec {
                if t.len() < p {
                    t = "0".repeat(p - t.len()) + &t;
                }
            }
            sign(iv < 0.0, s) + &t
        }
        'x' | 'X' | 'o' => {
            let iv = v as i64;
            match s.conv {
                'x' => format!("{iv:x}"),
                'X' => format!("{iv:X}"),
                _ => format!("{iv:o}"),
            }
        }
        's' => fmt_g(v, 6),
        _ => {
            let neg = v.is_sign_negative() && !v.is_nan();
            let a = v.abs();
            let t = if !a.is_finite() {
                let t = if a.is_nan() { "nan" } else { "inf" };
                if s.conv.is_ascii_uppercase() {
                    t.to_uppercase()
                } else {
                    t.to_string()
                }
            } else {
                match s.conv {
                    'f' | 'F' => fmt_f(a, s.prec.unwrap_or(6)),
                    'e' | 'E' => fmt_e(a, s.prec.unwrap_or(6), s.conv == 'E'),
                    _ => fmt_g_abs(a, s.prec.unwrap_or(6), s.alt, s.conv == 'G'),
                }
            };
            sign(neg, s) + &t
        }
    };
    let padded = pad(&body, s);
    format!("{}{}{}", s.prefix, padded, s.suffix)
}

fn sign(neg: bool, s: &Spec) -> String {
    if neg {
        "-".into()
    } else if s.plus {
        "+".into()
    } else if s.space {
        " ".into()
    } else {
        String::new()
    }
}

fn pad(body: &str, s: &Spec) -> String {
    let n = body.chars().count();
    if n >= s.width {
        return body.to_string();
    }
    let fill = s.width - n;
    if s.left {
        format!("{body}{}", " ".repeat(fill))
    } else if s.zero && !body.contains("inf") && !body.contains("nan") {
        let (sg, rest) = match body.chars().next() {
            Some(c @ ('-' | '+' | ' ')) => (c.to_string(), &body[1..]),
            _ => (String::new(), body),
        };
        format!("{sg}{}{rest}", "0".repeat(fill))
    } else {
        format!("{}{body}", " ".repeat(fill))
    }
}

/// C `%.{prec}f` of a non-negative finite number (Rust's formatter takes at most 65535
/// digits; past the exact expansion every digit is 0).
fn fmt_f(a: f64, prec: usize) -> String {
    if prec <= EXACT_DECIMALS {
        return format!("{:.*}", prec, a);
    }
    let mut s = format!("{:.*}", EXACT_DECIMALS, a);
    s.extend(std::iter::repeat_n('0', prec - EXACT_DECIMALS));
    s
}

/// C `%.{prec}e` of a non-negative finite number.
fn fmt_e(a: f64, prec: usize, upper: bool) -> String {
    let (p, extra) = if prec > EXACT_DIGITS {
        (EXACT_DIGITS, prec - EXACT_DIGITS)
    } else {
        (prec, 0)
    };
    let mut s = format!("{:.*e}", p, a);
    if extra > 0 {
        let at = s.find('e').unwrap_or(s.len());
        s.insert_str(at, &"0".repeat(extra));
    }
    // Rust gives "1.5e-7"; C gives "1.5e-07"
    let (m, e) = s.split_once('e').unwrap_or((&s, "0"));
    let ev: i32 = e.parse().unwrap_or(0);
    let es = if ev < 0 {
        format!("-{:02}", -ev)
    } else {
        format!("+{ev:02}")
    };
    format!("{m}{}{es}", if upper { 'E' } else { 'e' })
}

/// C `%.{prec}g`.
pub fn fmt_g(v: f64, prec: usize) -> String {
    if v.is_nan() {
        return if v.is_sign_negative() { "-nan" } else { "nan" }.into();
    }
    let t = fmt_g_abs(v.abs(), prec, false, false);
    if v.is_sign_negative() {
        format!("-{t}")
    } else {
        t
    }
}

fn fmt_g_abs(a: f64, prec: usize, alt: bool, upper: bool) -> String {
    if a.is_infinite() {
        return if upper { "INF" } else { "inf" }.into();
    }
    if prec > EXACT_DIGITS {
        // the digits past EXACT_DIGITS are zeros: stripped without '#', appended with it
        // (the exponent is below EXACT_DIGITS, so the style chosen is the same)
        let mut s = fmt_g_abs(a, EXACT_DIGITS, alt, upper);
        if alt {
            let zeros = "0".repeat(prec - EXACT_DIGITS);
            match s.find(['e', 'E']) {
                Some(at) => s.insert_str(at, &zeros),
                None => s.push_str(&zeros),
            }
        }
        return s;
    }
    let p = if prec == 0 { 1 } else { prec };
    if a == 0.0 {
        return if alt {
            format!("{:.*}", p - 1, 0.0)
        } else {
            "0".into()
        };
    }
    // exponent after rounding to p significant digits
    let es = format!("{:.*e}", p - 1, a);
    let (_, e) = es.split_once('e').unwrap_or(("", "0"));
    let x: i32 = e.parse().unwrap_or(0);
    let mut out = if x < -4 || x >= p as i32 {
        let s = fmt_e(a, p - 1, upper);
        if alt {
            s
        } else {
            let (m, e) = s.split_once(['e', 'E']).unwrap_or((&s, ""));
            let m = strip_zeros(m);
            format!("{m}{}{e}", if upper { 'E' } else { 'e' })
        }
    } else {
        let decimals = (p as i32 - 1 - x).max(0) as usize;
        let s = format!("{:.*}", decimals, a);
        if alt {
            s
        } else {
            strip_zeros(&s).to_string()
        }
    };
    if out.is_empty() {
        out.push('0');
    }
    out
}

fn strip_zeros(m: &str) -> &str {
    if m.contains('.') {
        m.trim_end_matches('0').trim_end_matches('.')
    } else {
        m
    }
}

/// Whether a `$(x:fmt)` / format-style format is one LAMMPS accepts
/// (`%[0-9 ]*\.[0-9]+[efgEFG]` somewhere in it).
pub fn valid_float_format(f: &str) -> bool {
    let b = f.as_bytes();
    for s in 0..b.len() {
        if b[s] != b'%' {
            continue;
        }
        let mut i = s + 1;
        while i < b.len() && (b[i].is_ascii_digit() || b[i] == b' ') {
            i += 1;
        }
        if i >= b.len() || b[i] != b'.' {
            continue;
        }
        i += 1;
        let ds = i;
        while i < b.len() && b[i].is_ascii_digit() {
            i += 1;
        }
        if i > ds && i < b.len() && b"efgEFG".contains(&b[i]) {
            return true;
        }
    }
    false
}

/// Whether a format-style variable's format is one LAMMPS accepts: the whole text must be
/// `%[0-9 -]*\.[0-9]+[efgEFG]` (no literal text around it).
pub fn valid_format_style(f: &str) -> bool {
    let Some(r) = f.strip_prefix('%') else {
        return false;
    };
    let Some((flags, rest)) = r.split_once('.') else {
        return false;
    };
    if !flags
        .chars()
        .all(|c| c.is_ascii_digit() || c == ' ' || c == '-')
    {
        return false;
    }
    let Some(conv) = rest.chars().last() else {
        return false;
    };
    let digits = &rest[..rest.len() - 1];
    "efgEFG".contains(conv) && !digits.is_empty() && digits.chars().all(|c| c.is_ascii_digit())
}

/// `fmt::format("{}", v)` of the {fmt} library LAMMPS uses: the shortest digits that read
/// back as `v`, fixed notation for decimal exponents -4..16, else `1.5e+16` / `1e-05`.
pub fn fmt_shortest(v: f64) -> String {
    if v.is_nan() {
        return "nan".into();
    }
    if v.is_infinite() {
        return if v > 0.0 { "inf".into() } else { "-inf".into() };
    }
    let e = format!("{v:e}");
    let (mant, exp) = e.split_once('e').unwrap_or((e.as_str(), "0"));
    let exp: i32 = exp.parse().unwrap_or(0);
    if v == 0.0 || (-4..16).contains(&exp) {
        return format!("{v}");
    }
    let sign = if exp < 0 { '-' } else { '+' };
    format!("{mant}e{sign}{:02}", exp.abs())
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn g_formats_match_c() {
        assert_eq!(fmt_g(1.0 / 3.0, 15), "0.333333333333333");
        assert_eq!(fmt_g(1.0 / 3.0, 20), "0.33333333333333331483");
        assert_eq!(fmt_g(0.1 * 3.0, 20), "0.30000000000000004441");
        assert_eq!(fmt_g(1e20, 20), "1e+20");
        assert_eq!(fmt_g(1e19, 20), "10000000000000000000");
        assert_eq!(fmt_g(1.5e-20, 20), "1.5000000000000001434e-20");
        assert_eq!(fmt_g(2.0, 15), "2");
        assert_eq!(fmt_g(1e-5, 6), "1e-05");
        assert_eq!(fmt_g(123456789.0, 8), "1.2345679e+08");
        assert_eq!(fmt_g(0.0001, 6), "0.0001");
        assert_eq!(fmt_g(-3.0, 20), "-3");
        assert_eq!(fmt_g(100000.0, 6), "100000");
        assert_eq!(fmt_g(1000000.0, 6), "1e+06");
        assert_eq!(fmt_g(9.9999999, 6), "10");
    }
    #[test]
    fn printf_flags() {
        assert_eq!(sprintf("%10.3f", 1.0 / 3.0).unwrap(), "     0.333");
        assert_eq!(sprintf("%-8.2f|", 2.5).unwrap(), "2.50    |");
        assert_eq!(sprintf("%05d", 42.0).unwrap(), "00042");
        assert_eq!(sprintf("%.3e", 12345.678).unwrap(), "1.235e+04");
        assert_eq!(sprintf("x=%g!", 0.5).unwrap(), "x=0.5!");
        assert_eq!(sprintf("%+.2f", 1.0).unwrap(), "+1.00");
        assert_eq!(sprintf("%-14.8g", 1.5).unwrap(), "1.5           ");
        assert_eq!(sprintf("%-1.16e", 1.0).unwrap(), "1.0000000000000000e+00");
        assert!(sprintf("%q", 1.0).is_err());
        assert!(sprintf("abc", 1.0).is_err());
    }

    /// lmp 22 Jul 2025 prints `variable l vector [1e20,1e-5,0.0001,1234567890123456789,-0.0,12.5]`
    /// as `[1e+20,1e-05,0.0001,1.2345678901234568e+18,-0,12.5]`.
    #[test]
    fn shortest_as_fmt() {
        let got: Vec<String> = [1e20, 1e-5, 0.0001, 1234567890123456789.0, -0.0, 12.5]
            .iter()
            .map(|&v| fmt_shortest(v))
            .collect();
        assert_eq!(
            got,
            [
                "1e+20",
                "1e-05",
                "0.0001",
                "1.2345678901234568e+18",
                "-0",
                "12.5"
            ]
        );
    }
}
