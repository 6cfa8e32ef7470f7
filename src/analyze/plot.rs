//! Line and scatter plots as PNG and SVG (plotters), for figures a paper can use: text in
//! DejaVu Sans (embedded through the `dejavu` crate and plotters' `ab_glyph` feature, so no
//! system fonts are needed; Bitstream Vera / DejaVu licence, free to embed and redistribute),
//! a figure subtitle (the run's parameters), axis labels with units as given (normal case),
//! legends, an optional second y axis on the right, and vertical marks (the release stages).
//! SVG text is written as `<text>` elements (font family `sans-serif`) and stays searchable.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::path::Path;

/// The font family name every text of the plots uses (registered once from DejaVu Sans).
pub const FONT: &str = "sans-serif";

/// Registers DejaVu Sans (regular and bold) as [`FONT`] with plotters, once per process
/// (before anything draws text: plotters has no other font).
pub fn register_fonts() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        // the embedded fonts are valid TrueType files: a failure would show as missing text
        // (plotters then reports the font as unavailable when drawing), never as a panic
        let _ = plotters::style::register_font(FONT, FontStyle::Normal, dejavu::sans::regular());
        let _ = plotters::style::register_font(FONT, FontStyle::Bold, dejavu::sans::bold());
    });
}

/// One curve or point set.
#[derive(Debug, Clone)]
pub struct Series {
    pub name: String,
    pub points: Vec<(f64, f64)>,
    /// Points (markers) instead of a line.
    pub markers: bool,
}

impl Series {
    pub fn line(name: &str, points: Vec<(f64, f64)>) -> Self {
        Series {
            name: name.into(),
            points,
            markers: false,
        }
    }
    pub fn points(name: &str, points: Vec<(f64, f64)>) -> Self {
        Series {
            name: name.into(),
            points,
            markers: true,
        }
    }
}

/// Where a panel's legend goes.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum Legend {
    /// The corner where the legend hides the fewest drawn points (of the curves and the
    /// stage labels), in the order upper left, upper right, lower right, lower left.
    #[default]
    Auto,
    UpperLeft,
    UpperRight,
    LowerLeft,
    LowerRight,
}

/// One panel: a title, axis labels with units, log axes, curves, an optional second y axis
/// (linear panels only) and vertical marks with a label each.
#[derive(Debug, Clone, Default)]
pub struct Panel {
    pub title: String,
    pub xlabel: String,
    pub ylabel: String,
    pub logx: bool,
    pub logy: bool,
    pub series: Vec<Series>,
    /// The right axis's label (with units) and its curves; drawn when `series2` has points.
    pub y2label: String,
    pub series2: Vec<Series>,
    /// Vertical lines at x with their label (e.g. "stage 2").
    pub marks: Vec<(f64, String)>,
    pub legend: Legend,
    /// The x axis's range; from the data when None.
    pub xrange: Option<(f64, f64)>,
}

fn range(vals: impl Iterator<Item = f64>, log: bool) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in vals {
        if v.is_finite() && (!log || v > 0.0) {
            lo = lo.min(v);
            hi = hi.max(v);
        }
    }
    if !lo.is_finite() {
        return if log { (1e-3, 1.0) } else { (0.0, 1.0) };
    }
    if log {
        if hi <= lo {
            return (lo / 2.0, hi * 2.0);
        }
        let f = (hi / lo).powf(0.05);
        (lo / f, hi * f)
    } else {
        if hi <= lo {
            let d = if lo == 0.0 { 1.0 } else { lo.abs() * 0.1 };
            return (lo - d, hi + d);
        }
        let d = (hi - lo) * 0.05;
        (lo - d, hi + d)
    }
}

const COLORS: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
];
/// The right axis's curves: greys, so they read as the secondary quantity.
const COLORS2: [RGBColor; 2] = [RGBColor(90, 90, 90), RGBColor(160, 160, 160)];
const MARK: RGBColor = RGBColor(120, 120, 120);

/// Finite points inside the axes (positive where the axis is logarithmic).
fn visible(s: &Series, logx: bool, logy: bool) -> Vec<(f64, f64)> {
    s.points
        .iter()
        .copied()
        .filter(|q| {
            q.0.is_finite() && q.1.is_finite() && (!logx || q.0 > 0.0) && (!logy || q.1 > 0.0)
        })
        .collect()
}

fn draw_panel<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, p: &Panel) -> Result<(), String> {
    let xs = (p.series.iter().chain(&p.series2)).flat_map(|s| s.points.iter().map(|q| q.0));
    let ys = p.series.iter().flat_map(|s| s.points.iter().map(|q| q.1));
    let (x0, x1) = p.xrange.unwrap_or_else(|| range(xs, p.logx));
    let (y0, mut y1) = range(ys, p.logy);
    let dual = !p.logx && !p.logy && p.series2.iter().any(|s| !s.points.is_empty());
    let e = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    let mut b = ChartBuilder::on(area);
    b.caption(&p.title, (FONT, 19, FontStyle::Bold))
        .margin(12)
        .margin_right(if dual { 4 } else { 24 })
        .x_label_area_size(50)
        .y_label_area_size(78)
        .right_y_label_area_size(if dual { 78 } else { 0 });
    let (v0, mut v1) = range(
        p.series2.iter().flat_map(|s| s.points.iter().map(|q| q.1)),
        false,
    );
    let pos = match p.legend {
        Legend::Auto => {
            let (pos, hits, h) = auto_corner(p, (x0, x1), (y0, y1), (v0, v1));
            if hits == 0 || p.logy {
                pos
            } else {
                // every corner is crowded: headroom above the curves, the legend in it
                y1 = y0 + (y1 - y0) / (1.0 - h);
                v1 = v0 + (v1 - v0) / (1.0 - h);
                SeriesLabelPosition::UpperLeft
            }
        }
        Legend::UpperLeft => SeriesLabelPosition::UpperLeft,
        Legend::UpperRight => SeriesLabelPosition::UpperRight,
        Legend::LowerLeft => SeriesLabelPosition::LowerLeft,
        Legend::LowerRight => SeriesLabelPosition::LowerRight,
    };
    let named = p
        .series
        .iter()
        .chain(&p.series2)
        .any(|s| !s.name.is_empty());
    macro_rules! primary {
        ($chart:expr, $ytop:expr, $ybot:expr) => {{
            let chart = $chart;
            chart
                .configure_mesh()
                .x_desc(p.xlabel.as_str())
                .y_desc(p.ylabel.as_str())
                .x_labels(7)
                .y_labels(7)
                .light_line_style(RGBColor(235, 235, 235))
                .bold_line_style(RGBColor(215, 215, 215))
                .label_style((FONT, 14))
                .axis_desc_style((FONT, 16))
                .x_label_formatter(&|v| fmt_tick(*v))
                .y_label_formatter(&|v| fmt_tick(*v))
                .draw()
                .map_err(e)?;
            for (x, label) in &p.marks {
                if !x.is_finite() {
                    continue;
                }
                let style = ShapeStyle::from(&MARK).stroke_width(1);
                chart
                    .draw_series(DashedLineSeries::new(
                        vec![(*x, $ybot), (*x, $ytop)],
                        6,
                        4,
                        style,
                    ))
                    .map_err(e)?;
                // the label at the foot of the line: a legend sits in a top corner
                chart
                    .draw_series(std::iter::once(
                        EmptyElement::at((*x, $ybot))
                            + Text::new(
                                label.clone(),
                                (3, -17),
                                (FONT, 13).into_font().color(&MARK),
                            ),
                    ))
                    .map_err(e)?;
            }
            for (k, s) in p.series.iter().enumerate() {
                let c = COLORS[k % COLORS.len()];
                let pts = visible(s, p.logx, p.logy);
                if s.markers {
                    chart
                        .draw_series(pts.iter().map(|q| Circle::new(*q, 4, c.filled())))
                        .map_err(e)?
                        .label(s.name.as_str())
                        .legend(move |(x, y)| Circle::new((x + 10, y), 4, c.filled()));
                } else {
                    chart
                        .draw_series(LineSeries::new(pts, Color::stroke_width(&c, 2)))
                        .map_err(e)?
                        .label(s.name.as_str())
                        .legend(move |(x, y)| {
                            PathElement::new(vec![(x, y), (x + 20, y)], Color::stroke_width(&c, 2))
                        });
                }
            }
        }};
    }
    macro_rules! legend {
        ($chart:expr) => {
            if named {
                $chart
                    .configure_series_labels()
                    .label_font((FONT, 14))
                    .background_style(WHITE.mix(0.85))
                    .border_style(RGBColor(160, 160, 160))
                    .position(pos)
                    .draw()
                    .map_err(e)?;
            }
        };
    }
    match (p.logx, p.logy) {
        (false, false) if dual => {
            let mut chart = b
                .build_cartesian_2d(x0..x1, y0..y1)
                .map_err(e)?
                .set_secondary_coord(x0..x1, v0..v1);
            primary!(&mut *chart, y1, y0);
            chart
                .configure_secondary_axes()
                .y_desc(p.y2label.as_str())
                .y_labels(7)
                .label_style((FONT, 14))
                .axis_desc_style((FONT, 16))
                .y_label_formatter(&|v| fmt_tick(*v))
                .draw()
                .map_err(e)?;
            for (k, s) in p.series2.iter().enumerate() {
                let c = COLORS2[k % COLORS2.len()];
                let pts = visible(s, false, false);
                let style = ShapeStyle::from(&c).stroke_width(2);
                chart
                    .draw_secondary_series(DashedLineSeries::new(pts, 8, 5, style))
                    .map_err(e)?
                    .label(s.name.as_str())
                    .legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 20, y)], Color::stroke_width(&c, 2))
                    });
            }
            legend!(chart);
        }
        (false, false) => {
            let mut chart = b.build_cartesian_2d(x0..x1, y0..y1).map_err(e)?;
            primary!(&mut chart, y1, y0);
            legend!(chart);
        }
        (true, false) => {
            let mut chart = b
                .build_cartesian_2d((x0..x1).log_scale(), y0..y1)
                .map_err(e)?;
            primary!(&mut chart, y1, y0);
            legend!(chart);
        }
        (false, true) => {
            let mut chart = b
                .build_cartesian_2d(x0..x1, (y0..y1).log_scale())
                .map_err(e)?;
            primary!(&mut chart, y1, y0);
            legend!(chart);
        }
        (true, true) => {
            let mut chart = b
                .build_cartesian_2d((x0..x1).log_scale(), (y0..y1).log_scale())
                .map_err(e)?;
            primary!(&mut chart, y1, y0);
            legend!(chart);
        }
    }
    Ok(())
}

/// [`Legend::Auto`]'s corner: the legend's box is estimated from its entries (font 14 on a
/// plot area of about 700 × 300 pixels), every curve is sampled along its segments in the
/// axes' fractions, and the corner whose box holds the fewest samples wins.
/// Returns the corner, the samples its box holds and the box's height (axes fraction).
fn auto_corner(
    p: &Panel,
    xr: (f64, f64),
    yr: (f64, f64),
    y2r: (f64, f64),
) -> (SeriesLabelPosition, usize, f64) {
    let frac = |v: f64, (a, b): (f64, f64), log: bool| {
        if log {
            (v.ln() - a.ln()) / (b.ln() - a.ln())
        } else {
            (v - a) / (b - a)
        }
    };
    let names: Vec<&str> = (p.series.iter().chain(&p.series2))
        .map(|s| s.name.as_str())
        .filter(|n| !n.is_empty())
        .collect();
    let w = 0.06 + 0.011 * names.iter().map(|n| n.chars().count()).max().unwrap_or(0) as f64;
    let h = 0.04 + 0.075 * names.len() as f64;
    let mut pts: Vec<(f64, f64)> = Vec::new();
    let curves =
        (p.series.iter().map(|s| (s, yr, p.logy))).chain(p.series2.iter().map(|s| (s, y2r, false)));
    for (s, r, logy) in curves {
        let v = visible(s, p.logx, logy);
        let f: Vec<(f64, f64)> = v
            .iter()
            .map(|q| (frac(q.0, xr, p.logx), frac(q.1, r, logy)))
            .collect();
        pts.extend(f.iter().copied());
        for seg in f.windows(2) {
            for k in 1..10 {
                let a = f64::from(k) / 10.0;
                pts.push((
                    seg[0].0 + a * (seg[1].0 - seg[0].0),
                    seg[0].1 + a * (seg[1].1 - seg[0].1),
                ));
            }
        }
    }
    // the stage labels at the foot of their marks
    for (x, _) in &p.marks {
        let u = frac(*x, xr, p.logx);
        pts.extend((0..20).map(|k| (u + 0.005 * f64::from(k), 0.03)));
    }
    let corners = [
        (SeriesLabelPosition::UpperLeft, (0.0, w), (1.0 - h, 1.0)),
        (
            SeriesLabelPosition::UpperRight,
            (1.0 - w, 1.0),
            (1.0 - h, 1.0),
        ),
        (SeriesLabelPosition::LowerRight, (1.0 - w, 1.0), (0.0, h)),
        (SeriesLabelPosition::LowerLeft, (0.0, w), (0.0, h)),
    ];
    let hits = |(_, (u0, u1), (v0, v1)): &(SeriesLabelPosition, (f64, f64), (f64, f64))| {
        pts.iter()
            .filter(|q| q.0 >= *u0 && q.0 <= *u1 && q.1 >= *v0 && q.1 <= *v1)
            .count()
    };
    let mut best = 0;
    for k in 1..corners.len() {
        if hits(&corners[k]) < hits(&corners[best]) {
            best = k;
        }
    }
    (corners[best].0.clone(), hits(&corners[best]), h)
}

/// Tick labels: plain for moderate magnitudes, scientific otherwise.
pub fn fmt_tick(v: f64) -> String {
    let a = v.abs();
    if v == 0.0 {
        "0".into()
    } else if (1e-3..1e4).contains(&a) {
        let s = format!("{v:.4}");
        let s = s.trim_end_matches('0').trim_end_matches('.');
        s.to_string()
    } else {
        format!("{v:.1e}")
    }
}

/// Height of the figure's subtitle strip (px), when there is a subtitle.
const SUBTITLE_H: u32 = 30;

fn draw_all<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    subtitle: &str,
    panels: &[Panel],
) -> Result<(), String> {
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let body = if subtitle.is_empty() {
        root.clone()
    } else {
        let (top, body) = root.split_vertically(SUBTITLE_H);
        let (w, _) = top.dim_in_pixel();
        let style = (FONT, 15)
            .into_font()
            .color(&RGBColor(60, 60, 60))
            .pos(Pos::new(HPos::Center, VPos::Center));
        top.draw(&Text::new(
            subtitle.to_string(),
            ((w / 2) as i32, (SUBTITLE_H / 2) as i32 + 2),
            style,
        ))
        .map_err(|e| e.to_string())?;
        body
    };
    let areas = body.split_evenly((panels.len().max(1), 1));
    for (a, p) in areas.iter().zip(panels) {
        draw_panel(a, p)?;
    }
    root.present().map_err(|e| e.to_string())
}

/// Write `<stem>.png` and `<stem>.svg`: the subtitle (the run's parameters; none when empty)
/// over the panels stacked vertically.
pub fn write_plots(stem: &Path, subtitle: &str, panels: &[Panel]) -> Result<(), String> {
    register_fonts();
    let extra = if subtitle.is_empty() { 0 } else { SUBTITLE_H };
    let (w, h) = (900u32, 430 * panels.len().max(1) as u32 + extra);
    let png = stem.with_extension("png");
    let svg = stem.with_extension("svg");
    {
        let bm = BitMapBackend::new(&png, (w, h));
        draw_all(bm.into_drawing_area(), subtitle, panels)
            .map_err(|e| format!("{}: {e}", png.display()))?;
    }
    {
        let sv = SVGBackend::new(&svg, (w, h));
        draw_all(sv.into_drawing_area(), subtitle, panels)
            .map_err(|e| format!("{}: {e}", svg.display()))?;
    }
    Ok(())
}

/// The text of every `<text>` element of an SVG, trimmed (entities `&lt;`, `&gt;`, `&amp;`,
/// `&quot;`, `&apos;` decoded): what a test of a plot's labels reads.
pub fn svg_texts(svg: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut rest = svg;
    while let Some(k) = rest.find("<text") {
        rest = &rest[k..];
        let Some(open) = rest.find('>') else { break };
        let Some(close) = rest.find("</text>") else {
            break;
        };
        if open < close {
            out.push(
                rest[open + 1..close]
                    .trim()
                    .replace("&lt;", "<")
                    .replace("&gt;", ">")
                    .replace("&quot;", "\"")
                    .replace("&apos;", "'")
                    .replace("&amp;", "&"),
            );
        }
        rest = &rest[close + 7..];
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    /// The automatic legend goes to an empty corner, or, when every corner holds data, into
    /// headroom made above the curves.
    #[test]
    fn legend_avoids_the_curves() {
        let rising = Series::line(
            "rising",
            (0..50).map(|k| (f64::from(k), f64::from(k))).collect(),
        );
        let p = Panel {
            series: vec![rising],
            ..Default::default()
        };
        // y = x fills the lower-left and upper-right corners
        let (pos, hits, _) = auto_corner(&p, (0.0, 49.0), (0.0, 49.0), (0.0, 1.0));
        assert!(matches!(pos, SeriesLabelPosition::UpperLeft));
        assert_eq!(hits, 0);
        let zigzag = Series::line(
            "zigzag",
            (0..200).map(|k| (f64::from(k), f64::from(k % 2))).collect(),
        );
        let p = Panel {
            series: vec![zigzag],
            ..Default::default()
        };
        let (_, hits, h) = auto_corner(&p, (0.0, 199.0), (0.0, 1.0), (0.0, 1.0));
        assert!(hits > 0 && h > 0.0 && h < 0.5);
    }
    #[test]
    fn writes_png_and_svg() {
        let dir = tempfile::tempdir().unwrap();
        let stem = dir.path().join("p");
        let pts: Vec<(f64, f64)> = (1..50).map(|i| (i as f64, (i as f64).sqrt())).collect();
        let panels = vec![
            Panel {
                title: "Release".into(),
                xlabel: "t (s)".into(),
                ylabel: "released (%)".into(),
                series: vec![Series::line("sim", pts.clone())],
                y2label: "particles (-)".into(),
                series2: vec![Series::line("count", pts.clone())],
                marks: vec![(10.0, "stage 2".into())],
                ..Default::default()
            },
            Panel {
                title: "log".into(),
                xlabel: "D (m²/s)".into(),
                ylabel: "φ* (kg/s)".into(),
                logx: true,
                logy: true,
                series: vec![Series::points("pts", pts)],
                ..Default::default()
            },
        ];
        write_plots(&stem, "scale 4, D = 1e-4 m²/s", &panels).unwrap();
        let png = std::fs::read(stem.with_extension("png")).unwrap();
        assert_eq!(&png[1..4], b"PNG");
        let svg = std::fs::read_to_string(stem.with_extension("svg")).unwrap();
        assert!(svg.starts_with("<svg") && svg.contains("font-family=\"sans-serif\""));
        let texts = svg_texts(&svg);
        for t in [
            "released (%)",
            "particles (-)",
            "stage 2",
            "φ* (kg/s)",
            "scale 4, D = 1e-4 m²/s",
            "sim",
            "count",
        ] {
            assert!(texts.iter().any(|x| x == t), "{t} missing from {texts:?}");
        }
    }
    #[test]
    fn ticks() {
        assert_eq!(fmt_tick(0.5), "0.5");
        assert_eq!(fmt_tick(2.0), "2");
        assert_eq!(fmt_tick(8e-6), "8.0e-6");
        assert_eq!(fmt_tick(5e-3), "0.005");
        assert_eq!(fmt_tick(2.5e4), "2.5e4");
    }
}
