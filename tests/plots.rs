//! The figures of `dmp study` and `dmp analyze release` are there and readable: each PNG is a
//! whole PNG (signature, chunk CRCs, IHDR, the IDAT stream inflating to exactly the rows the
//! header promises, IEND) and not blank, and each SVG holds the texts a reader needs: axis
//! labels with units in normal case, the run's parameters in the subtitle, the legends, and
//! the release stages where the detector finds them. No pixel comparison: the labels are read
//! from the SVG's `<text>` elements.

use dmp::analyze::plot::svg_texts;
use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::Command;

fn temp(label: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("dmp-plots-{label}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Checks a PNG file through and returns its (width, height).
fn png_ok(path: &Path) -> (u32, u32) {
    let b = std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    assert!(
        b.starts_with(b"\x89PNG\r\n\x1a\n"),
        "{}: no PNG signature",
        path.display()
    );
    let (mut k, mut idat, mut ihdr, mut end) = (8, Vec::new(), None, false);
    while k + 12 <= b.len() {
        let n = u32::from_be_bytes(b[k..k + 4].try_into().unwrap()) as usize;
        let kind = &b[k + 4..k + 8];
        let data = &b[k + 8..k + 8 + n];
        let crc = u32::from_be_bytes(b[k + 8 + n..k + 12 + n].try_into().unwrap());
        let mut c = flate2::Crc::new();
        c.update(&b[k + 4..k + 8 + n]);
        assert_eq!(
            c.sum(),
            crc,
            "{}: bad CRC of a {:?} chunk",
            path.display(),
            kind
        );
        match kind {
            b"IHDR" => ihdr = Some(data.to_vec()),
            b"IDAT" => idat.extend_from_slice(data),
            b"IEND" => end = true,
            _ => {}
        }
        k += 12 + n;
    }
    assert!(
        end && k == b.len(),
        "{}: no IEND at the end",
        path.display()
    );
    let h = ihdr.expect("IHDR");
    let (w, ht) = (
        u32::from_be_bytes(h[0..4].try_into().unwrap()),
        u32::from_be_bytes(h[4..8].try_into().unwrap()),
    );
    let bpp = match (h[8], h[9]) {
        (8, 2) => 3,
        (8, 6) => 4,
        other => panic!("{}: unexpected depth/colour {other:?}", path.display()),
    };
    let mut raw = Vec::new();
    flate2::read::ZlibDecoder::new(&idat[..])
        .read_to_end(&mut raw)
        .unwrap();
    assert_eq!(
        raw.len(),
        ht as usize * (1 + w as usize * bpp),
        "{}",
        path.display()
    );
    // not blank: rows differ
    let row = 1 + w as usize * bpp;
    let distinct: std::collections::HashSet<&[u8]> = raw.chunks(row).map(|r| &r[1..]).collect();
    assert!(distinct.len() > 20, "{}: looks blank", path.display());
    (w, ht)
}

fn svg_ok(path: &Path) -> Vec<String> {
    let s = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    assert!(
        s.starts_with("<svg") && s.trim_end().ends_with("</svg>"),
        "{}: not a whole SVG",
        path.display()
    );
    assert!(
        s.contains("font-family=\"sans-serif\""),
        "{}",
        path.display()
    );
    svg_texts(&s)
}

fn has(texts: &[String], want: &str, file: &str) {
    assert!(
        texts.iter().any(|t| t == want),
        "{file}: no text {want:?} in {texts:?}"
    );
}

/// The study's figures at the quick setting: labels, units, subtitle, legends, second axes.
#[test]
fn study_figures_have_labels_parameters_and_legends() {
    let dir = temp("study");
    let out = dir.join("job");
    let o = Command::new(env!("CARGO_BIN_EXE_dmp"))
        .args(["study", "--quick", "--no-progress", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for f in ["release.png", "shear.png"] {
        let (w, h) = png_ok(&out.join(f));
        assert!(w == 900 && h > 400, "{f}: {w}x{h}");
    }
    let subtitle = format!(
        "mini-USP II (miniusp2.in), scale 4, D = 1e-4 m²/s, X = 0.35, 50 rpm, opt engine (-sf opt), dmp {}",
        env!("CARGO_PKG_VERSION")
    );
    let rel = svg_ok(&out.join("release.svg"));
    for t in [
        &subtitle[..],
        "t (s)",
        "drug released (%)",
        "release rate (%/s)",
        "release rate",
        "released (582 tablet particles, none dissolved yet)",
    ] {
        has(&rel, t, "release.svg");
    }
    assert!(
        rel.iter().any(|t| t.starts_with("Drug release (stage 1")),
        "{rel:?}"
    );
    // no τ panel that only rescales t, no flat count panel, no all-capitals labels
    for t in &rel {
        assert!(
            !t.contains("tau") && !t.contains("not yet dissolved"),
            "{t}"
        );
        assert!(t != "T (S)" && t != "DRUG RELEASED (%)", "{t}");
    }
    let sh = svg_ok(&out.join("shear.svg"));
    for t in [
        &subtitle[..],
        "t (s)",
        "shear rate (1/s)",
        "wetted tablet particles (-)",
        "mean",
        "median",
        "max",
        "wetted tablet particles (right)",
    ] {
        has(&sh, t, "shear.svg");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// `dmp analyze release` on a synthetic four-stage curve (the paper's Fig. 8 shape) marks
/// stages 2 to 4 on both panels, prints their start times and writes the stage column; the
/// parameters come from a command.txt beside the file.
#[test]
fn release_stages_are_marked() {
    let dir = temp("stages");
    let mut txt =
        String::from("# Time-averaged data for fix rel\n# TimeStep v_time v_released c_ntab\n");
    let (mut r, mut ntab) = (0.0f64, 582.0f64);
    let rate = |t: f64| match t {
        t if t < 20.0 => 0.010,
        t if t < 50.0 => 0.005,
        t if t < 60.0 => 0.015,
        t if t < 75.0 => 0.006,
        _ => 0.012,
    };
    for k in 0..=1000 {
        let t = k as f64 * 0.1;
        if k > 0 {
            r += rate(t - 0.05) * 0.1;
            ntab -= 0.3;
        }
        txt.push_str(&format!("{} {t} {r} {}\n", k * 10, ntab.round()));
    }
    std::fs::write(dir.join("release.txt"), txt).unwrap();
    std::fs::write(
        dir.join("command.txt"),
        "dmp -in miniusp2.in -var scale 2 -var D 8e-6 -var X 0.6 -var rpm 25 -sf opt\n",
    )
    .unwrap();
    let out = dir.join("out");
    let o = Command::new(env!("CARGO_BIN_EXE_dmp"))
        .current_dir(&dir)
        .args(["analyze", "release", "release.txt", "--out", "out"])
        .output()
        .unwrap();
    let so = String::from_utf8_lossy(&o.stdout);
    assert!(
        o.status.success(),
        "{so}{}",
        String::from_utf8_lossy(&o.stderr)
    );
    for (k, t0) in [(2, 20.0), (3, 50.0), (4, 75.0)] {
        let line = so
            .lines()
            .find(|l| l.starts_with(&format!("release stage {k} starts at t = ")))
            .unwrap_or_else(|| panic!("no stage {k} in {so}"));
        let t: f64 = line.rsplit(' ').nth(1).unwrap().parse().unwrap();
        assert!((t - t0).abs() < 4.2, "{line}");
    }
    png_ok(&out.join("release.png"));
    let texts = svg_ok(&out.join("release.svg"));
    for s in ["stage 2", "stage 3", "stage 4"] {
        // one mark on each of the two panels
        assert_eq!(
            texts.iter().filter(|t| *t == s).count(),
            2,
            "{s}: {texts:?}"
        );
    }
    has(&texts, "undissolved tablet particles (-)", "release.svg");
    has(
        &texts,
        "undissolved tablet particles (right)",
        "release.svg",
    );
    assert!(
        texts
            .iter()
            .any(|t| t.starts_with("Drug release (stages 1 to 4 of 4)")),
        "{texts:?}"
    );
    assert!(
        texts.iter().any(|t| t.starts_with(
            "mini-USP II (miniusp2.in), scale 2, D = 8e-6 m²/s, X = 0.6, 25 rpm, opt engine (-sf opt)"
        )),
        "{texts:?}"
    );
    let csv = std::fs::read_to_string(out.join("release.csv")).unwrap();
    let stages: Vec<u32> = csv
        .lines()
        .skip(1)
        .map(|l| l.rsplit(',').next().unwrap().parse().unwrap())
        .collect();
    assert_eq!((stages[0], *stages.last().unwrap()), (1, 4));
    assert!(
        stages.windows(2).all(|w| w[1] >= w[0]),
        "stages only advance"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
