//! Data-only plotting for the paper checks: line/marker charts (optionally log-scaled),
//! particle-snapshot scatter panels and multi-panel figures, rendered to PNG.
//!
//! Uses `plotters` with the bitmap backend and the pure-Rust `ab_glyph` text renderer; the
//! font (DejaVu Sans) is embedded in the binary, so no system font library is needed.
//!
//! Nothing here panics on odd data: non-finite points are skipped (and break lines), points
//! that a log axis cannot show are skipped, degenerate ranges are widened, and lines are
//! clipped to the visible range before they reach the rasteriser.

use std::fmt;
use std::path::Path;
use std::sync::OnceLock;

use plotters::coord::Shift;
use plotters::coord::ranged1d::{DefaultFormatting, KeyPointHint, Ranged};
use plotters::prelude::*;
use plotters::style::FontStyle;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// The embedded font, registered with plotters under the family name `"sans-serif"`.
const FONT_BYTES: &[u8] = include_bytes!("../assets/DejaVuSans.ttf");
const FONT: &str = "sans-serif";
/// Tick-label size relative to the base font size.
const TICK_SCALE: f64 = 0.85;

/// Colour-blind-safe palette (Okabe & Ito 2008), reordered so that the first entries contrast
/// well on white; yellow is last. `Series::colour` and scatter categories index it modulo its length.
pub const PALETTE: [(u8, u8, u8); 8] = [
    (0, 114, 178),   // blue
    (213, 94, 0),    // vermillion
    (0, 158, 115),   // bluish green
    (204, 121, 167), // reddish purple
    (230, 159, 0),   // orange
    (86, 180, 233),  // sky blue
    (0, 0, 0),       // black
    (240, 228, 66),  // yellow
];

/// Palette colour `i` (modulo the palette length).
fn palette(i: usize) -> RGBColor {
    let (r, g, b) = PALETTE[i % PALETTE.len()];
    RGBColor(r, g, b)
}

/// How a series is drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Style {
    Line,
    Markers,
    LineMarkers,
    Dashed,
}

/// One data series of a chart panel.
#[derive(Clone, Debug)]
pub struct Series {
    /// Legend text; an empty label gives no legend entry.
    pub label: String,
    pub points: Vec<(f64, f64)>,
    pub style: Style,
    /// Index into [`PALETTE`] (taken modulo its length).
    pub colour: usize,
}

/// A line/marker chart.
#[derive(Clone, Debug)]
pub struct Panel {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub log_x: bool,
    pub log_y: bool,
    /// `None`: automatic, from the data, with a small margin.
    pub x_range: Option<(f64, f64)>,
    pub y_range: Option<(f64, f64)>,
    pub series: Vec<Series>,
    pub legend: bool,
}

/// Particle snapshot panel: points coloured by a category (e.g. upper/lower layer), small dots,
/// equal aspect.
#[derive(Clone, Debug)]
pub struct Scatter {
    pub title: String,
    /// `(x, y, category)`; the category indexes [`PALETTE`] modulo its length.
    pub points: Vec<(f64, f64, usize)>,
    pub x_range: (f64, f64),
    pub y_range: (f64, f64),
    /// Dot diameter in pixels; 0 or 1 draws single pixels.
    pub dot_px: u32,
}

/// One cell of a figure grid.
#[derive(Clone, Debug)]
pub enum Cell {
    Chart(Panel),
    Scatter(Scatter),
}

/// A grid of panels with a title on top. Cells fill the grid row by row; fewer cells than
/// `rows * cols` leave the remaining cells blank.
#[derive(Clone, Debug)]
pub struct Figure {
    pub title: String,
    pub rows: usize,
    pub cols: usize,
    /// Size of one cell in pixels (the title band is added on top).
    pub cell_px: (u32, u32),
    pub cells: Vec<Cell>,
}

/// Any failure while rendering (bad figure layout, bad range, font or I/O error).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct PlotError(pub String);

impl fmt::Display for PlotError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "plot error: {}", self.0)
    }
}

impl std::error::Error for PlotError {}

impl<E: std::error::Error + Send + Sync> From<DrawingAreaErrorKind<E>> for PlotError {
    fn from(e: DrawingAreaErrorKind<E>) -> Self {
        PlotError(e.to_string())
    }
}

fn err<T>(msg: impl Into<String>) -> Result<T, PlotError> {
    Err(PlotError(msg.into()))
}

/// Registers the embedded font once per process.
fn ensure_font() -> Result<(), PlotError> {
    static REGISTERED: OnceLock<Result<(), String>> = OnceLock::new();
    REGISTERED
        .get_or_init(|| {
            plotters::style::register_font(FONT, FontStyle::Normal, FONT_BYTES)
                .map_err(|_| "the embedded DejaVuSans.ttf could not be parsed".to_string())
        })
        .clone()
        .map_err(PlotError)
}

/// Lower-left Pareto front of `points` (minimise both x and y), sorted by increasing x (and so
/// strictly decreasing y). Non-finite points are ignored; duplicates appear once.
pub fn pareto_front(points: &[(f64, f64)]) -> Vec<(f64, f64)> {
    let mut pts: Vec<(f64, f64)> = points
        .iter()
        .copied()
        .filter(|(x, y)| x.is_finite() && y.is_finite())
        .collect();
    pts.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    let mut front: Vec<(f64, f64)> = Vec::new();
    for p in pts {
        match front.last() {
            Some(last) if p.1 >= last.1 => {}
            _ => front.push(p),
        }
    }
    front
}

/// Renders `fig` to a PNG file at `path` (which must end in `.png`).
pub fn render(fig: &Figure, path: &Path) -> Result<(), PlotError> {
    let ext_ok = path
        .extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("png"));
    if !ext_ok {
        return err(format!("output path {} must end in .png", path.display()));
    }
    if fig.rows == 0 || fig.cols == 0 {
        return err(format!("figure grid {}x{} is empty", fig.rows, fig.cols));
    }
    if fig.cells.len() > fig.rows * fig.cols {
        return err(format!(
            "{} cells do not fit a {}x{} grid",
            fig.cells.len(),
            fig.rows,
            fig.cols
        ));
    }
    let (cw, ch) = fig.cell_px;
    if cw < 80 || ch < 80 {
        return err(format!("cell size {cw}x{ch} px is too small (min 80x80)"));
    }
    ensure_font()?;

    let base = font_base(cw, ch);
    let title_h = if fig.title.is_empty() {
        0
    } else {
        (2.2 * base * 1.35).round() as u32
    };
    let width = (cw as u64) * fig.cols as u64;
    let height = (ch as u64) * fig.rows as u64 + title_h as u64;
    if width > 30_000 || height > 30_000 || width * height > 100_000_000 {
        return err(format!("figure of {width}x{height} px is too large"));
    }
    let (width, height) = (width as u32, height as u32);

    // Plotters should not panic on sanitised input, but a panic inside a dependency must not
    // take down a long figure-reproduction run either.
    let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        let root = BitMapBackend::new(path, (width, height)).into_drawing_area();
        root.fill(&WHITE)?;
        let grid_area = if title_h > 0 {
            let (top, rest) = root.split_vertically(title_h);
            draw_centered_text(&top, &fig.title, base * 1.35)?;
            rest
        } else {
            root.clone()
        };
        let cells = grid_area.split_evenly((fig.rows, fig.cols));
        for (cell, area) in fig.cells.iter().zip(cells.iter()) {
            match cell {
                Cell::Chart(panel) => draw_panel(area, panel, base)?,
                Cell::Scatter(sc) => draw_scatter(area, sc, base)?,
            }
        }
        root.present()?;
        Ok(())
    }));
    match result {
        Ok(r) => r,
        Err(_) => err("plotters panicked while rendering"),
    }
}

// ---------------------------------------------------------------------------------------------
// Layout helpers

/// Base font size (px) for a cell: readable and proportional to the cell.
fn font_base(cw: u32, ch: u32) -> f64 {
    (cw.min(ch) as f64 / 21.0).clamp(12.0, 32.0)
}

fn draw_centered_text<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    text: &str,
    size: f64,
) -> Result<(), PlotError> {
    let (w, h) = area.dim_in_pixel();
    let style = TextStyle::from((FONT, size).into_font())
        .color(&BLACK)
        .pos(Pos::new(HPos::Center, VPos::Center));
    area.draw_text(text, &style, ((w / 2) as i32, (h / 2) as i32))?;
    Ok(())
}

/// Splits off a title band (if the title is non-empty) and draws the title in it.
fn with_title<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    title: &str,
    base: f64,
) -> Result<DrawingArea<DB, Shift>, PlotError> {
    if title.is_empty() {
        return Ok(area.clone());
    }
    let size = base * 1.1;
    let (top, rest) = area.split_vertically((size * 1.9).round() as u32);
    draw_centered_text(&top, title, size)?;
    Ok(rest)
}

// ---------------------------------------------------------------------------------------------
// Ranges and ticks

/// An axis after range resolution: range, labelled ticks, minor ticks and label format.
#[derive(Clone, Debug)]
struct Axis {
    log: bool,
    lo: f64,
    hi: f64,
    bold: Vec<f64>,
    light: Vec<f64>,
    fmt: TickFmt,
}

#[derive(Clone, Copy, Debug)]
enum TickFmt {
    /// Fixed number of decimals (linear axes).
    Fixed(usize),
    /// As many decimals as each value needs (log axes: values m * 10^k).
    Shortest,
    /// Scientific, `2.5e-4` (very large or very small ticks).
    Sci,
}

impl Axis {
    fn new(log: bool, lo: f64, hi: f64, len_px: u32, base: f64) -> Axis {
        // About one label per 6 font sizes of axis length.
        let target = ((len_px as f64 / (base * 6.0)).floor() as usize).clamp(2, 10);
        let (bold, light, step) = if log {
            log_ticks(lo, hi, target)
        } else {
            let (b, l, s) = linear_ticks(lo, hi, target);
            (b, l, Some(s))
        };
        let fmt = tick_format(&bold, step);
        Axis {
            log,
            lo,
            hi,
            bold,
            light,
            fmt,
        }
    }

    fn label(&self, v: f64) -> String {
        format_tick(v, self.fmt)
    }

    /// Coordinate used for clipping and for legend placement (log10 on log axes).
    fn t(&self, v: f64) -> f64 {
        if self.log { v.log10() } else { v }
    }

    fn t_inv(&self, t: f64) -> f64 {
        if self.log { 10f64.powf(t) } else { t }
    }

    /// Whether a value can be placed on this axis at all.
    fn valid(&self, v: f64) -> bool {
        v.is_finite() && (!self.log || v > 0.0)
    }

    fn contains(&self, v: f64) -> bool {
        let tol = (self.t(self.hi) - self.t(self.lo)).abs() * 1e-9;
        let t = self.t(v);
        self.valid(v) && t >= self.t(self.lo) - tol && t <= self.t(self.hi) + tol
    }
}

/// The axis is its own plotters coordinate: linear or log10 mapping, with our own ticks
/// (plotters' log ticks vanish on ranges without a power of ten inside).
impl Ranged for Axis {
    type FormatOption = DefaultFormatting;
    type ValueType = f64;

    fn map(&self, v: &f64, limit: (i32, i32)) -> i32 {
        let (t0, t1) = (self.t(self.lo), self.t(self.hi));
        let len = limit.1 - limit.0;
        let span = t1 - t0;
        if len == 0 || span.is_nan() || span <= 0.0 {
            return limit.0 + len / 2;
        }
        let f = (self.t(*v) - t0) / (t1 - t0);
        if f.is_nan() {
            return limit.0;
        }
        // Saturating: far-away values land far off-screen but never overflow.
        let px = limit.0 as f64 + (len as f64 * f + if len > 0 { 1e-3 } else { -1e-3 });
        let px = if len > 0 { px.floor() } else { px.ceil() };
        px.clamp(-1e8, 1e8) as i32
    }

    fn key_points<H: KeyPointHint>(&self, hint: H) -> Vec<f64> {
        if hint.weight().allow_light_points() {
            self.light.clone()
        } else {
            self.bold.clone()
        }
    }

    fn range(&self) -> std::ops::Range<f64> {
        self.lo..self.hi
    }
}

/// Range from the data: finite values only (positive ones for log), a 5 % margin
/// (in log space for log axes), degenerate ranges widened.
fn auto_range(values: impl Iterator<Item = f64>, log: bool) -> (f64, f64) {
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for v in values {
        if !v.is_finite() || (log && v <= 0.0) {
            continue;
        }
        let v = if log { v.log10() } else { v };
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if lo > hi {
        // No usable data.
        return if log { (1.0, 10.0) } else { (0.0, 1.0) };
    }
    let (lo, hi) = widen(lo, hi, log);
    let m = 0.05 * hi - 0.05 * lo; // no overflow, unlike 0.05 * (hi - lo)
    let (lo, hi) = (clamp_finite(lo - m), clamp_finite(hi + m));
    if log {
        (
            10f64.powf(lo).max(f64::MIN_POSITIVE),
            10f64.powf(hi).min(f64::MAX),
        )
    } else {
        (lo, hi)
    }
}

fn clamp_finite(v: f64) -> f64 {
    v.clamp(-f64::MAX, f64::MAX)
}

/// Widens a (possibly) degenerate range `[lo, hi]`; for log axes the values are log10.
fn widen(lo: f64, hi: f64, log: bool) -> (f64, f64) {
    let scale = lo.abs().max(hi.abs());
    if hi - lo > 1e-12 * scale && hi - lo > f64::MIN_POSITIVE * 1e6 {
        return (lo, hi);
    }
    let mid = 0.5 * lo + 0.5 * hi;
    let d = if log {
        0.5 // half a decade each way
    } else if mid != 0.0 {
        0.1 * mid.abs()
    } else {
        1.0
    };
    (clamp_finite(mid - d), clamp_finite(mid + d))
}

/// Resolves one axis range: a user range (validated, ordered, widened if degenerate) or an
/// automatic one from `values`.
fn resolve_range(
    user: Option<(f64, f64)>,
    values: impl Iterator<Item = f64>,
    log: bool,
    what: &str,
) -> Result<(f64, f64), PlotError> {
    let Some((a, b)) = user else {
        return Ok(auto_range(values, log));
    };
    if !a.is_finite() || !b.is_finite() {
        return err(format!("{what} range ({a}, {b}) is not finite"));
    }
    if log && (a <= 0.0 || b <= 0.0) {
        return err(format!(
            "{what} range ({a}, {b}) must be positive on a log axis"
        ));
    }
    let (a, b) = if a <= b { (a, b) } else { (b, a) };
    if log {
        let (l, h) = widen(a.log10(), b.log10(), true);
        if (l, h) == (a.log10(), b.log10()) {
            Ok((a, b))
        } else {
            Ok((
                10f64.powf(l).max(f64::MIN_POSITIVE),
                10f64.powf(h).min(f64::MAX),
            ))
        }
    } else {
        Ok(widen(a, b, false))
    }
}

/// "Nice" step (1, 2 or 5 times a power of ten) for about `target` intervals over `span`.
fn nice_step(span: f64, target: usize) -> f64 {
    let raw = span / target.max(1) as f64;
    let p = 10f64.powf(raw.log10().floor());
    let m = raw / p;
    let nice = if m < 1.5 {
        1.0
    } else if m < 3.5 {
        2.0
    } else if m < 7.5 {
        5.0
    } else {
        10.0
    };
    nice * p
}

/// Linear ticks: (labelled, minor, step).
fn linear_ticks(lo: f64, hi: f64, target: usize) -> (Vec<f64>, Vec<f64>, f64) {
    let span = hi - lo;
    if !span.is_finite() || span <= 0.0 {
        return (
            vec![lo, hi].into_iter().filter(|v| v.is_finite()).collect(),
            vec![],
            1.0,
        );
    }
    let step = nice_step(span, target);
    if !(step.is_finite() && step > 0.0) {
        return (vec![lo, hi], vec![], span);
    }
    let mantissa = (step / 10f64.powf(step.log10().floor())).round();
    let minor_step = step / if mantissa == 2.0 { 4.0 } else { 5.0 };
    let ticks = |s: f64| -> Vec<f64> {
        let mut v = Vec::new();
        let k0 = (lo / s - 1e-9).ceil();
        let mut k = k0;
        while v.len() < 200 {
            let x = k * s;
            if x > hi + s * 1e-9 {
                break;
            }
            v.push(if x.abs() < s * 1e-9 { 0.0 } else { x });
            k += 1.0;
        }
        v
    };
    (ticks(step), ticks(minor_step), step)
}

/// Log ticks: (labelled, minor, step for the labels if they are linear-spaced).
fn log_ticks(lo: f64, hi: f64, target: usize) -> (Vec<f64>, Vec<f64>, Option<f64>) {
    let (l0, l1) = (lo.log10(), hi.log10());
    let span = l1 - l0;
    let tol = span.abs() * 1e-9;
    let inside = |v: f64| {
        let l = v.log10();
        l >= l0 - tol && l <= l1 + tol
    };
    let k0 = l0.floor() as i64 - 1;
    let k1 = (l1.ceil() as i64 + 1).min(k0 + 700);
    let with_mantissas = |ms: &[f64]| -> Vec<f64> {
        let mut v = Vec::new();
        for k in k0..=k1 {
            for &m in ms {
                let x = m * 10f64.powi(k as i32);
                if x.is_finite() && x > 0.0 && inside(x) {
                    v.push(x);
                }
            }
        }
        v
    };
    let decades = with_mantissas(&[1.0]);
    // Decade labels are short: label up to 6 of them whatever the axis length.
    let target = target.max(6);
    if decades.len() >= 2 {
        let stride = decades.len().div_ceil(target).max(1);
        let bold: Vec<f64> = if span <= 2.2 && stride == 1 {
            let b = with_mantissas(&[1.0, 2.0, 5.0]);
            if b.len() <= target + 2 {
                b
            } else {
                decades.clone()
            }
        } else {
            // Keep every stride-th decade, anchored on 10^0 when present.
            decades
                .iter()
                .copied()
                .filter(|x| (x.log10().round() as i64).rem_euclid(stride as i64) == 0)
                .collect()
        };
        let light = if stride == 1 && span <= 8.0 {
            with_mantissas(&[2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0])
        } else {
            decades
        };
        return (bold, light, None);
    }
    // Less than about a decade: 1-2-5 mantissas, then all mantissas, then linear ticks.
    let b = with_mantissas(&[1.0, 2.0, 5.0]);
    if b.len() >= 3 {
        return (
            b,
            with_mantissas(&[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0]),
            None,
        );
    }
    let b = with_mantissas(&[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0]);
    if b.len() >= 3 {
        return (b, vec![], None);
    }
    let (b, l, s) = linear_ticks(lo, hi, target.min(5));
    let b: Vec<f64> = b.into_iter().filter(|&x| x > 0.0).collect();
    (b, l.into_iter().filter(|&x| x > 0.0).collect(), Some(s))
}

/// Chooses one label format for a whole axis.
fn tick_format(ticks: &[f64], step: Option<f64>) -> TickFmt {
    let max = ticks.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let min_nz = ticks
        .iter()
        .filter(|v| **v != 0.0)
        .fold(f64::INFINITY, |m, v| m.min(v.abs()));
    if max >= 1e5 || (min_nz.is_finite() && min_nz < 1e-3) {
        return TickFmt::Sci;
    }
    match step {
        Some(s) if s > 0.0 && s.is_finite() => TickFmt::Fixed(decimals_for(s)),
        _ => TickFmt::Shortest,
    }
}

/// Decimals needed to print multiples of `step` (1, 2 or 5 times a power of ten).
fn decimals_for(step: f64) -> usize {
    (-(step.abs().log10() + 1e-9).floor()).clamp(0.0, 12.0) as usize
}

fn format_tick(v: f64, fmt: TickFmt) -> String {
    let v = if v == 0.0 { 0.0 } else { v }; // no "-0"
    match fmt {
        TickFmt::Fixed(d) => format!("{:.*}", d.min(12), v),
        TickFmt::Shortest if v == 0.0 => "0".into(),
        TickFmt::Shortest => format!("{:.*}", decimals_for(v), v),
        TickFmt::Sci if v == 0.0 => "0".into(),
        TickFmt::Sci => {
            let s = format!("{v:.3e}");
            match s.split_once('e') {
                Some((m, e)) => {
                    let m = if m.contains('.') {
                        m.trim_end_matches('0').trim_end_matches('.')
                    } else {
                        m
                    };
                    format!("{m}e{e}")
                }
                None => s,
            }
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Clipping

/// Splits a polyline into runs that lie inside the axes' box, clipping segments at its edges
/// (in log space for log axes). Invalid points (non-finite, non-positive on a log axis) break
/// the line.
fn clip_polyline(points: &[(f64, f64)], xa: &Axis, ya: &Axis) -> Vec<Vec<(f64, f64)>> {
    let (x0, x1) = (xa.t(xa.lo), xa.t(xa.hi));
    let (y0, y1) = (ya.t(ya.lo), ya.t(ya.hi));
    let mut runs: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut cur: Vec<(f64, f64)> = Vec::new();
    let mut prev: Option<(f64, f64)> = None; // previous valid point, transformed
    let to_data = |p: (f64, f64)| (xa.t_inv(p.0), ya.t_inv(p.1));
    let flush = |cur: &mut Vec<(f64, f64)>, runs: &mut Vec<Vec<(f64, f64)>>| {
        if !cur.is_empty() {
            runs.push(std::mem::take(cur));
        }
    };
    for &(x, y) in points {
        if !xa.valid(x) || !ya.valid(y) {
            flush(&mut cur, &mut runs);
            prev = None;
            continue;
        }
        let p = (xa.t(x), ya.t(y));
        match prev {
            None => {
                if p.0 >= x0 && p.0 <= x1 && p.1 >= y0 && p.1 <= y1 {
                    cur.push((x, y));
                }
            }
            Some(q) => match liang_barsky(q, p, (x0, x1), (y0, y1)) {
                Some((t0, t1)) => {
                    let at = |t: f64| (q.0 + t * (p.0 - q.0), q.1 + t * (p.1 - q.1));
                    if t0 > 0.0 || cur.is_empty() {
                        flush(&mut cur, &mut runs);
                        cur.push(to_data(at(t0)));
                    }
                    if t1 < 1.0 {
                        cur.push(to_data(at(t1)));
                        flush(&mut cur, &mut runs);
                    } else {
                        cur.push((x, y));
                    }
                }
                None => flush(&mut cur, &mut runs),
            },
        }
        prev = Some(p);
    }
    flush(&mut cur, &mut runs);
    runs
}

/// Parameter interval `[t0, t1]` of the segment `p + t (q - p)` inside the box, if any.
fn liang_barsky(
    p: (f64, f64),
    q: (f64, f64),
    xr: (f64, f64),
    yr: (f64, f64),
) -> Option<(f64, f64)> {
    let (dx, dy) = (q.0 - p.0, q.1 - p.1);
    let mut t0 = 0.0f64;
    let mut t1 = 1.0f64;
    for (pk, qk) in [
        (-dx, p.0 - xr.0),
        (dx, xr.1 - p.0),
        (-dy, p.1 - yr.0),
        (dy, yr.1 - p.1),
    ] {
        if pk == 0.0 {
            if qk < 0.0 {
                return None;
            }
        } else {
            let r = qk / pk;
            if !r.is_finite() {
                return None;
            }
            if pk < 0.0 {
                t0 = t0.max(r);
            } else {
                t1 = t1.min(r);
            }
            if t0 > t1 {
                return None;
            }
        }
    }
    Some((t0, t1))
}

// ---------------------------------------------------------------------------------------------
// Chart panels

/// Label-area and margin sizes for a cell with base font `base`.
struct Frame {
    margin: u32,
    x_label: u32,
    y_label: u32,
}

fn frame(base: f64) -> Frame {
    Frame {
        margin: (base * 0.8).round() as u32,
        x_label: (base * 3.0).round() as u32,
        y_label: (base * 5.0).round() as u32,
    }
}

/// Width of the y label area: the widest tick label, tick marks, and the rotated axis title.
fn y_label_width<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    ya: &Axis,
    base: f64,
    desc: bool,
) -> u32 {
    let style = TextStyle::from((FONT, base * TICK_SCALE).into_font());
    let widest = ya
        .bold
        .iter()
        .map(|&v| {
            area.estimate_text_size(&ya.label(v), &style)
                .map(|(w, _)| w)
                .unwrap_or(0)
        })
        .max()
        .unwrap_or(0);
    widest + (base * if desc { 2.3 } else { 0.8 }).round() as u32
}

fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    panel: &Panel,
    base: f64,
) -> Result<(), PlotError> {
    let area = with_title(area, &panel.title, base)?;
    let all = || panel.series.iter().flat_map(|s| s.points.iter().copied());
    let (xlo, xhi) = resolve_range(panel.x_range, all().map(|p| p.0), panel.log_x, "x")?;
    let (ylo, yhi) = resolve_range(panel.y_range, all().map(|p| p.1), panel.log_y, "y")?;
    let mut fr = frame(base);
    let (w, h) = area.dim_in_pixel();
    let plot_h = h.saturating_sub(2 * fr.margin + fr.x_label).max(1);
    let ya = Axis::new(panel.log_y, ylo, yhi, plot_h, base * 0.7);
    fr.y_label = y_label_width(&area, &ya, base, !panel.y_label.is_empty());
    let plot_w = w.saturating_sub(2 * fr.margin + fr.y_label).max(1);
    let xa = Axis::new(panel.log_x, xlo, xhi, plot_w, base);

    let mut chart = ChartBuilder::on(&area)
        .margin(fr.margin)
        .x_label_area_size(fr.x_label)
        .y_label_area_size(fr.y_label)
        .build_cartesian_2d(xa.clone(), ya.clone())?;

    let xfmt = |v: &f64| xa.label(*v);
    let yfmt = |v: &f64| ya.label(*v);
    chart
        .configure_mesh()
        .x_desc(panel.x_label.as_str())
        .y_desc(panel.y_label.as_str())
        .x_label_formatter(&xfmt)
        .y_label_formatter(&yfmt)
        .label_style((FONT, base * TICK_SCALE))
        .axis_desc_style((FONT, base))
        .bold_line_style(BLACK.mix(0.18))
        .light_line_style(BLACK.mix(0.06))
        .axis_style(BLACK.stroke_width(1))
        .draw()?;

    let lw = ((base / 8.0).round() as u32).max(2);
    let r = ((base * 0.28).round() as i32).max(3);
    let dash = (base * 0.6).round() as u32;
    let mut any_label = false;
    for s in &panel.series {
        let c = palette(s.colour);
        let line_style = c.stroke_width(lw);
        // Draw lines (clipped), then markers (only those inside the axes).
        if matches!(s.style, Style::Line | Style::LineMarkers | Style::Dashed) {
            for run in clip_polyline(&s.points, &xa, &ya)
                .into_iter()
                .filter(|r| r.len() >= 2)
            {
                if s.style == Style::Dashed {
                    chart.draw_series(DashedLineSeries::new(
                        run,
                        dash,
                        dash * 2 / 3,
                        line_style,
                    ))?;
                } else {
                    chart.draw_series(LineSeries::new(run, line_style))?;
                }
            }
        }
        if matches!(s.style, Style::Markers | Style::LineMarkers) {
            let pts: Vec<(f64, f64)> = s
                .points
                .iter()
                .copied()
                .filter(|p| xa.contains(p.0) && ya.contains(p.1))
                .collect();
            chart.draw_series(pts.into_iter().map(|p| Circle::new(p, r, c.filled())))?;
        }
        if panel.legend && !s.label.is_empty() {
            // The legend entry hangs on an empty series, so a series with nothing visible
            // still gets one.
            any_label = true;
            let style = s.style;
            let half = (base * 1.1).round() as i32;
            chart
                .draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())?
                .label(s.label.as_str())
                .legend(move |(x, y)| {
                    // One element shape for all styles: three segments and a dot (relative to
                    // the anchor), some of them invisible.
                    let w = 2 * half;
                    let d = w / 5;
                    let (segs, dot) = match style {
                        Style::Line => ([(0, d), (d, 3 * d), (3 * d, w)], false),
                        Style::Dashed => ([(0, d), (2 * d, 3 * d), (4 * d, w)], false),
                        Style::Markers => ([(0, 0); 3], true),
                        Style::LineMarkers => ([(0, d), (d, 3 * d), (3 * d, w)], true),
                    };
                    let seg_style = if style == Style::Markers {
                        TRANSPARENT.stroke_width(lw)
                    } else {
                        c.stroke_width(lw)
                    };
                    let seg =
                        |(a, b): (i32, i32)| PathElement::new(vec![(a, 0), (b, 0)], seg_style);
                    let dot_style = if dot {
                        c.filled()
                    } else {
                        TRANSPARENT.filled()
                    };
                    EmptyElement::at((x, y))
                        + seg(segs[0])
                        + seg(segs[1])
                        + seg(segs[2])
                        + Circle::new((half, 0), if dot { r } else { 0 }, dot_style)
                });
        }
    }

    if any_label {
        chart
            .configure_series_labels()
            .position(legend_position(panel, &xa, &ya))
            .margin((base * 0.6).round() as u32)
            .legend_area_size((base * 2.8).round() as u32)
            .label_font((FONT, base * 0.85))
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK.mix(0.4))
            .draw()?;
    }
    Ok(())
}

/// The corner of the axes holding the fewest data points (the legend goes there).
fn legend_position(panel: &Panel, xa: &Axis, ya: &Axis) -> SeriesLabelPosition {
    let (x0, x1) = (xa.t(xa.lo), xa.t(xa.hi));
    let (y0, y1) = (ya.t(ya.lo), ya.t(ya.hi));
    // counts for upper-right, upper-left, lower-right, lower-left
    let mut counts = [0usize; 4];
    for s in &panel.series {
        for &(x, y) in &s.points {
            if !xa.contains(x) || !ya.contains(y) {
                continue;
            }
            let u = (xa.t(x) - x0) / (x1 - x0);
            let v = (ya.t(y) - y0) / (y1 - y0);
            let right = u > 0.5;
            let upper = v > 0.55;
            let lower = v < 0.45;
            if u > 0.45 && upper {
                counts[0] += 1;
            }
            if u < 0.55 && upper {
                counts[1] += 1;
            }
            if right && lower {
                counts[2] += 1;
            }
            if !right && lower {
                counts[3] += 1;
            }
        }
    }
    let order = [
        SeriesLabelPosition::UpperRight,
        SeriesLabelPosition::UpperLeft,
        SeriesLabelPosition::LowerRight,
        SeriesLabelPosition::LowerLeft,
    ];
    let mut best = 0;
    for i in 1..4 {
        if counts[i] < counts[best] {
            best = i;
        }
    }
    order[best].clone()
}

// ---------------------------------------------------------------------------------------------
// Scatter panels

fn draw_scatter<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    sc: &Scatter,
    base: f64,
) -> Result<(), PlotError> {
    let area = with_title(area, &sc.title, base)?;
    let (xlo, xhi) = resolve_range(Some(sc.x_range), std::iter::empty(), false, "scatter x")?;
    let (ylo, yhi) = resolve_range(Some(sc.y_range), std::iter::empty(), false, "scatter y")?;
    let (w, h) = area.dim_in_pixel();
    let mut fr = Frame {
        x_label: (base * 1.9).round() as u32,
        ..frame(base)
    };
    // Ticks only need a rough length here; the label width depends on them.
    let guess = Axis::new(
        false,
        ylo,
        yhi,
        h.saturating_sub(2 * fr.margin + fr.x_label).max(1),
        base * 0.7,
    );
    fr.y_label = y_label_width(&area, &guess, base, false);

    // Equal aspect: shrink the plotting box along one direction and centre it.
    let avail_w = w.saturating_sub(2 * fr.margin + fr.y_label).max(1) as f64;
    let avail_h = h.saturating_sub(2 * fr.margin + fr.x_label).max(1) as f64;
    let aspect = (xhi - xlo) / (yhi - ylo);
    let (pw, ph) = if !aspect.is_finite() || aspect <= 0.0 {
        (avail_w, avail_h)
    } else if avail_w / avail_h > aspect {
        (avail_h * aspect, avail_h)
    } else {
        (avail_w, avail_w / aspect)
    };
    let ex = (avail_w - pw).max(0.0).round() as u32;
    let ey = (avail_h - ph).max(0.0).round() as u32;
    let xa = Axis::new(false, xlo, xhi, pw.max(1.0) as u32, base);
    let ya = Axis::new(false, ylo, yhi, ph.max(1.0) as u32, base * 0.7);

    let mut chart = ChartBuilder::on(&area)
        .margin_left(fr.margin + ex / 2)
        .margin_right(fr.margin + ex - ex / 2)
        .margin_top(fr.margin + ey / 2)
        .margin_bottom(fr.margin + ey - ey / 2)
        .x_label_area_size(fr.x_label)
        .y_label_area_size(fr.y_label)
        .build_cartesian_2d(xa.clone(), ya.clone())?;
    let xfmt = |v: &f64| xa.label(*v);
    let yfmt = |v: &f64| ya.label(*v);
    chart
        .configure_mesh()
        .x_label_formatter(&xfmt)
        .y_label_formatter(&yfmt)
        .label_style((FONT, base * TICK_SCALE))
        .bold_line_style(BLACK.mix(0.12))
        .light_line_style(TRANSPARENT)
        .axis_style(BLACK.stroke_width(1))
        .draw()?;

    let inside = |&&(x, y, _): &&(f64, f64, usize)| x >= xlo && x <= xhi && y >= ylo && y <= yhi;
    let colour = palette;
    if sc.dot_px <= 1 {
        chart.draw_series(
            sc.points
                .iter()
                .filter(inside)
                .map(|&(x, y, k)| Pixel::new((x, y), colour(k).filled())),
        )?;
    } else if sc.dot_px <= 4 {
        // Small filled squares: rasterised circles of radius 1-2 look like crosses.
        let d = sc.dot_px as i32;
        let (o0, o1) = (-(d / 2), d - 1 - d / 2);
        chart.draw_series(sc.points.iter().filter(inside).map(|&(x, y, k)| {
            EmptyElement::at((x, y)) + Rectangle::new([(o0, o0), (o1, o1)], colour(k).filled())
        }))?;
    } else {
        let r = (sc.dot_px / 2).max(1) as i32;
        chart.draw_series(
            sc.points
                .iter()
                .filter(inside)
                .map(|&(x, y, k)| Circle::new((x, y), r, colour(k).filled())),
        )?;
    }
    // Frame on top of the dots.
    let frame_style = BLACK.stroke_width(1);
    chart.draw_series(std::iter::once(PathElement::new(
        vec![(xlo, ylo), (xhi, ylo), (xhi, yhi), (xlo, yhi), (xlo, ylo)],
        frame_style,
    )))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_are_robust() {
        assert_eq!(auto_range(std::iter::empty(), false), (0.0, 1.0));
        let (a, b) = auto_range([f64::NAN, 3.0, 3.0, f64::INFINITY].into_iter(), false);
        assert!(a < 3.0 && b > 3.0);
        let (a, b) = auto_range([-1.0, 0.0, 10.0, 1000.0].into_iter(), true);
        assert!(a > 0.0 && a < 10.0 && b > 1000.0);
        let (a, b) = auto_range([-f64::MAX, f64::MAX].into_iter(), false);
        assert!(a.is_finite() && b.is_finite() && a < b);
        assert!(resolve_range(Some((1.0, f64::NAN)), std::iter::empty(), false, "x").is_err());
        assert!(resolve_range(Some((0.0, 1.0)), std::iter::empty(), true, "x").is_err());
        assert_eq!(
            resolve_range(Some((2.0, 1.0)), std::iter::empty(), false, "x"),
            Ok((1.0, 2.0))
        );
    }

    #[test]
    fn ticks() {
        let (b, _, s) = linear_ticks(0.0, 1.0, 5);
        assert_eq!(s, 0.2);
        assert_eq!(b.len(), 6);
        let (b, _, _) = log_ticks(1e-4, 1.0, 6);
        assert!(b.contains(&1e-4) && b.contains(&1.0));
        let (b, _, _) = log_ticks(2.0, 8.0, 6);
        assert!(b.len() >= 3, "{b:?}");
        let (b, _, _) = log_ticks(2.1, 2.9, 6);
        assert!(b.len() >= 2, "{b:?}");
        assert_eq!(format_tick(1e-5, TickFmt::Sci), "1e-5");
        assert_eq!(format_tick(2.5e6, TickFmt::Sci), "2.5e6");
        assert_eq!(format_tick(0.30000000000000004, TickFmt::Fixed(1)), "0.3");
    }

    #[test]
    fn clipping() {
        let xa = Axis::new(false, 0.0, 1.0, 100, 10.0);
        let ya = Axis::new(false, 0.0, 1.0, 100, 10.0);
        let runs = clip_polyline(
            &[
                (-1.0, 0.5),
                (0.5, 0.5),
                (2.0, 0.5),
                (f64::NAN, 0.0),
                (0.2, 0.2),
                (0.3, 0.3),
            ],
            &xa,
            &ya,
        );
        assert_eq!(runs.len(), 2);
        assert_eq!(runs[0], vec![(0.0, 0.5), (0.5, 0.5), (1.0, 0.5)]);
        assert_eq!(runs[1], vec![(0.2, 0.2), (0.3, 0.3)]);
        let runs = clip_polyline(&[(-1e300, -1e300), (1e300, 1e300)], &xa, &ya);
        assert_eq!(runs.len(), 1);
    }
}
