//! Data-only plotting for the paper checks: line/marker charts (optionally log-scaled),
//! particle-snapshot scatter panels and multi-panel figures, rendered to PNG.
//!
//! Uses `plotters` with the bitmap backend and the pure-Rust `ab_glyph` text renderer; the
//! font (DejaVu Sans) is embedded in the binary, so no system font library is needed.
//!
//! Axes, ticks, tick labels and clipping are plotters' own: linear axes are `f64` ranges, log
//! axes `(lo..hi).log_scale()` (decade ticks; a log range is widened to whole decades when it
//! holds fewer than two powers of ten, so that it has at least two labelled ticks), log tick
//! labels are formatted by a mesh label formatter (`1e-3`), and every element is held inside
//! the plotting area by plotters' drawing-area clamping (a line leaving the axes runs along
//! their edge).
//!
//! Nothing here panics on odd data: non-finite points, and points that a log axis cannot show,
//! are skipped (and break lines), markers outside the axes are not drawn, line points far
//! outside a linear axis are held a few axis lengths out (plotters maps to `i32` pixels), and
//! degenerate ranges are widened.

use std::path::Path;
use std::sync::OnceLock;

use plotters::coord::Shift;
use plotters::coord::ranged1d::{AsRangedCoord, BoldPoints, Ranged, ValueFormatter};
use plotters::prelude::*;
use plotters::style::FontStyle;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::error::{Error, Result};

/// The embedded font, registered with plotters under the family name `"sans-serif"`.
const FONT_BYTES: &[u8] = include_bytes!("../assets/DejaVuSans.ttf");
const FONT: &str = "sans-serif";
/// Tick-label size relative to the base font size.
const TICK_SCALE: f64 = 0.85;

/// Colour-blind-safe palette (Okabe & Ito 2008), reordered so that the first entries contrast
/// well on white; yellow is last. `Series::colour` and scatter categories index it modulo its length.
pub const PALETTE: [(u8, u8, u8); 14] = [
    (0, 114, 178),   // blue
    (213, 94, 0),    // vermillion
    (0, 158, 115),   // bluish green
    (204, 121, 167), // reddish purple
    (230, 159, 0),   // orange
    (86, 180, 233),  // sky blue
    (0, 0, 0),       // black
    (240, 228, 66),  // yellow
    (140, 86, 75),   // brown
    (148, 103, 189), // violet
    (188, 189, 34),  // olive
    (23, 190, 207),  // cyan
    (170, 51, 119),  // wine
    (127, 127, 127), // grey
];

/// The index of grey in [`PALETTE`], for reference lines (theory, Pareto fronts).
pub const GREY: usize = 13;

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

/// A map panel: a field on a pixel grid ([`crate::render::Map`]) drawn with a colour scale
/// from `range.0` (dark) to `range.1` (bright), equal aspect, with a colour bar on the right.
/// Values outside the range are drawn at its ends; NaN pixels are left white.
#[derive(Clone, Debug)]
pub struct MapPanel {
    pub title: String,
    pub map: crate::render::Map,
    pub range: (f64, f64),
    /// Label of the colour bar.
    pub label: String,
}

/// One cell of a figure grid.
#[derive(Clone, Debug)]
pub enum Cell {
    Chart(Panel),
    Scatter(Scatter),
    Map(MapPanel),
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

impl<E: std::error::Error + Send + Sync> From<DrawingAreaErrorKind<E>> for Error {
    fn from(e: DrawingAreaErrorKind<E>) -> Self {
        Error::Plot(e.to_string())
    }
}

fn err<T>(msg: impl Into<String>) -> Result<T> {
    Err(Error::Plot(msg.into()))
}

/// Registers the embedded font once per process.
fn ensure_font() -> Result<()> {
    static REGISTERED: OnceLock<std::result::Result<(), String>> = OnceLock::new();
    REGISTERED
        .get_or_init(|| {
            plotters::style::register_font(FONT, FontStyle::Normal, FONT_BYTES)
                .map_err(|_| "the embedded DejaVuSans.ttf could not be parsed".to_string())
        })
        .clone()
        .map_err(Error::Plot)
}

/// A chart cell with linear x, no fixed ranges.
pub fn chart(
    title: impl Into<String>,
    x_label: &str,
    y_label: &str,
    log_y: bool,
    series: Vec<Series>,
    legend: bool,
) -> Cell {
    Cell::Chart(Panel {
        title: title.into(),
        x_label: x_label.into(),
        y_label: y_label.into(),
        log_x: false,
        log_y,
        x_range: None,
        y_range: None,
        series,
        legend,
    })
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
pub fn render(fig: &Figure, path: &Path) -> Result<()> {
    let ext_ok = path
        .extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("png"));
    if !ext_ok {
        return err(format!("output path {} must end in .png", path.display()));
    }
    let size = canvas(fig)?;
    guarded(|| draw_figure(BitMapBackend::new(path, size).into_drawing_area(), fig))
}

/// Renders `fig` into memory: `(width, height, pixels)`, the pixels as RGB bytes row by row.
pub fn render_rgb(fig: &Figure) -> Result<(u32, u32, Vec<u8>)> {
    let (w, h) = canvas(fig)?;
    let mut buf = vec![0u8; w as usize * h as usize * 3];
    guarded(|| {
        draw_figure(
            BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area(),
            fig,
        )
    })?;
    Ok((w, h, buf))
}

/// A panic inside plotters becomes an error: it must not take down a long run.
fn guarded(f: impl FnOnce() -> Result<()>) -> Result<()> {
    std::panic::catch_unwind(std::panic::AssertUnwindSafe(f))
        .unwrap_or_else(|_| err("plotters panicked while rendering"))
}

/// Checks the layout of `fig` and returns its size in pixels.
fn canvas(fig: &Figure) -> Result<(u32, u32)> {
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
    let width = (cw as u64) * fig.cols as u64;
    let height = (ch as u64) * fig.rows as u64 + title_height(fig) as u64;
    if width > 30_000 || height > 30_000 || width * height > 100_000_000 {
        return err(format!("figure of {width}x{height} px is too large"));
    }
    Ok((width as u32, height as u32))
}

fn title_height(fig: &Figure) -> u32 {
    if fig.title.is_empty() {
        0
    } else {
        (2.2 * font_base(fig.cell_px.0, fig.cell_px.1) * 1.35).round() as u32
    }
}

fn draw_figure<DB: DrawingBackend>(root: DrawingArea<DB, Shift>, fig: &Figure) -> Result<()> {
    ensure_font()?;
    let base = font_base(fig.cell_px.0, fig.cell_px.1);
    root.fill(&WHITE)?;
    let title_h = title_height(fig);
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
            Cell::Map(m) => draw_map(area, m, base)?,
        }
    }
    root.present()?;
    Ok(())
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
) -> Result<()> {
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
) -> Result<DrawingArea<DB, Shift>> {
    if title.is_empty() {
        return Ok(area.clone());
    }
    let size = base * 1.1;
    let (top, rest) = area.split_vertically((size * 1.9).round() as u32);
    draw_centered_text(&top, title, size)?;
    Ok(rest)
}

// ---------------------------------------------------------------------------------------------
// Ranges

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
) -> Result<(f64, f64)> {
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

/// A log range widened to whole decades when it holds fewer than two powers of ten, so that
/// plotters' decade ticks label at least two values.
fn decades(lo: f64, hi: f64) -> (f64, f64) {
    let (l, h) = (lo.log10(), hi.log10());
    if h.floor() - l.ceil() >= 1.0 {
        (lo, hi)
    } else {
        let (l, h) = (l.floor(), h.ceil().max(l.floor() + 1.0));
        (
            10f64.powf(l).max(f64::MIN_POSITIVE),
            10f64.powf(h).min(f64::MAX),
        )
    }
}

/// Whether a value can be placed on a (log) axis.
fn valid(v: f64, log: bool) -> bool {
    v.is_finite() && (!log || v > 0.0)
}

/// Tick labels of log axes: `1e-3`, `2e0`, ... (linear axes keep plotters' own labels).
fn log_label(v: &f64) -> String {
    format!("{v:e}")
}

// ---------------------------------------------------------------------------------------------
// Chart panels

/// Margin and label-area sizes (px) of a panel with base font `base`.
struct Frame {
    margin: u32,
    /// Top and bottom margin.
    margin_y: u32,
    x_label: u32,
    y_label: u32,
}

fn frame(base: f64) -> Frame {
    let margin = (base * 0.8).round() as u32;
    Frame {
        margin,
        margin_y: margin,
        x_label: (base * 3.0).round() as u32,
        y_label: (base * 5.0).round() as u32,
    }
}

/// At most one tick label per 4 (reduced) font sizes of axis length (y axes).
fn label_count(len_px: u32, base: f64) -> usize {
    ((len_px as f64 / (base * 4.0)).floor() as usize).clamp(3, 10)
}

/// At most one tick label per 4 font sizes of axis length (x axes).
fn label_count_x(len_px: u32, base: f64) -> usize {
    ((len_px as f64 / (base * 4.0)).floor() as usize).clamp(2, 12)
}

/// Width of the y label area: the widest of plotters' own y tick labels (they depend on the
/// plotting height only, which a probe chart with `fr` already has), and the axis title.
fn y_label_width<DB, X, Y>(
    area: &DrawingArea<DB, Shift>,
    fr: &Frame,
    x: X,
    y: Y,
    log_y: bool,
    desc: &str,
    base: f64,
) -> Result<u32>
where
    DB: DrawingBackend,
    X: AsRangedCoord<Value = f64>,
    Y: AsRangedCoord<Value = f64>,
    Y::CoordDescType: ValueFormatter<f64>,
{
    let probe = ChartBuilder::on(area)
        .margin_left(fr.margin)
        .margin_right(fr.margin)
        .margin_top(fr.margin_y)
        .margin_bottom(fr.margin_y)
        .x_label_area_size(fr.x_label)
        .y_label_area_size(fr.y_label)
        .build_cartesian_2d(x, y)?;
    let (_, py) = probe.plotting_area().get_pixel_range();
    let spec = probe.as_coord_spec().y_spec();
    let style = TextStyle::from((FONT, base * TICK_SCALE).into_font());
    let n = label_count((py.end - py.start).unsigned_abs(), base * 0.7);
    let widest = spec
        .key_points(BoldPoints(n))
        .iter()
        .map(|v| {
            let text = if log_y {
                log_label(v)
            } else {
                spec.format_ext(v)
            };
            area.estimate_text_size(&text, &style).map_or(0, |(w, _)| w)
        })
        .max()
        .unwrap_or(0);
    let room = if desc.is_empty() { 0.8 } else { 2.3 };
    Ok(widest + (base * room).round() as u32)
}

fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    panel: &Panel,
    base: f64,
) -> Result<()> {
    let area = with_title(area, &panel.title, base)?;
    let all = || panel.series.iter().flat_map(|s| s.points.iter().copied());
    let (xlo, xhi) = resolve_range(panel.x_range, all().map(|p| p.0), panel.log_x, "x")?;
    let (ylo, yhi) = resolve_range(panel.y_range, all().map(|p| p.1), panel.log_y, "y")?;
    let log = |on: bool, lo: f64, hi: f64| if on { decades(lo, hi) } else { (lo, hi) };
    let (xlo, xhi) = log(panel.log_x, xlo, xhi);
    let (ylo, yhi) = log(panel.log_y, ylo, yhi);
    let (x, y) = (xlo..xhi, ylo..yhi);
    match (panel.log_x, panel.log_y) {
        (false, false) => draw_chart(&area, panel, base, x, y),
        (true, false) => draw_chart(&area, panel, base, x.log_scale(), y),
        (false, true) => draw_chart(&area, panel, base, x, y.log_scale()),
        (true, true) => draw_chart(&area, panel, base, x.log_scale(), y.log_scale()),
    }
}

/// Draws the chart of `panel` on the axes `x` and `y` (linear `f64` ranges or log scales).
fn draw_chart<DB, X, Y>(
    area: &DrawingArea<DB, Shift>,
    panel: &Panel,
    base: f64,
    x: X,
    y: Y,
) -> Result<()>
where
    DB: DrawingBackend,
    X: AsRangedCoord<Value = f64> + Clone,
    Y: AsRangedCoord<Value = f64> + Clone,
    X::CoordDescType: ValueFormatter<f64>,
    Y::CoordDescType: ValueFormatter<f64>,
{
    let mut fr = frame(base);
    let n_x = |w: u32| label_count_x(w, base);
    let n_y = |h: u32| label_count(h, base * 0.7);
    fr.y_label = y_label_width(
        area,
        &fr,
        x.clone(),
        y.clone(),
        panel.log_y,
        &panel.y_label,
        base,
    )?;
    let mut chart = ChartBuilder::on(area)
        .margin(fr.margin)
        .x_label_area_size(fr.x_label)
        .y_label_area_size(fr.y_label)
        .build_cartesian_2d(x, y)?;
    let (px, py) = chart.plotting_area().get_pixel_range();
    let (xr, yr) = (chart.x_range(), chart.y_range());
    let inside = |&(x, y): &(f64, f64)| {
        valid(x, panel.log_x)
            && valid(y, panel.log_y)
            && x >= xr.start.min(xr.end)
            && x <= xr.start.max(xr.end)
            && y >= yr.start.min(yr.end)
            && y <= yr.start.max(yr.end)
    };
    let mut mesh = chart.configure_mesh();
    mesh.x_desc(panel.x_label.as_str())
        .y_desc(panel.y_label.as_str())
        .x_labels(n_x((px.end - px.start).unsigned_abs()))
        .y_labels(n_y((py.end - py.start).unsigned_abs()))
        .label_style((FONT, base * TICK_SCALE))
        .axis_desc_style((FONT, base))
        .bold_line_style(BLACK.mix(0.18))
        .light_line_style(BLACK.mix(0.06))
        .axis_style(BLACK.stroke_width(1));
    if panel.log_x {
        mesh.x_label_formatter(&log_label);
    }
    if panel.log_y {
        mesh.y_label_formatter(&log_label);
    }
    mesh.draw()?;

    let lw = ((base / 8.0).round() as u32).max(2);
    let r = ((base * 0.28).round() as i32).max(3);
    let dash = (base * 0.6).round() as u32;
    let mut any_label = false;
    for s in &panel.series {
        let c = palette(s.colour);
        let line_style = c.stroke_width(lw);
        // Lines break at points an axis cannot show; plotters holds them inside the axes.
        if matches!(s.style, Style::Line | Style::LineMarkers | Style::Dashed) {
            let runs = s
                .points
                .split(|&(x, y)| !valid(x, panel.log_x) || !valid(y, panel.log_y))
                .filter(|r| r.len() >= 2);
            // Far-away values are held a few axis lengths out (plotters maps to i32 pixels).
            let hold = |v: f64, r: &std::ops::Range<f64>, log: bool| {
                let (lo, hi) = (r.start.min(r.end), r.start.max(r.end));
                if log {
                    v
                } else {
                    v.clamp(lo - 4.0 * (hi - lo), hi + 4.0 * (hi - lo))
                }
            };
            for run in runs {
                let run = run
                    .iter()
                    .map(|&(x, y)| (hold(x, &xr, panel.log_x), hold(y, &yr, panel.log_y)));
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
            let pts = s.points.iter().copied().filter(|p| inside(p));
            chart.draw_series(pts.map(|p| Circle::new(p, r, c.filled())))?;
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
        // The corner of the axes that holds the fewest data points.
        let mut counts = [0usize; 4]; // upper right, upper left, lower right, lower left
        let points = panel.series.iter().flat_map(|s| s.points.iter().copied());
        for p in points.filter(|p| inside(p)) {
            let (bx, by) = chart.backend_coord(&p);
            let u = (bx - px.start) as f64 / (px.end - px.start).max(1) as f64;
            let v = (py.end - by) as f64 / (py.end - py.start).max(1) as f64;
            let (upper, lower) = (v > 0.55, v < 0.45);
            counts[0] += usize::from(u > 0.45 && upper);
            counts[1] += usize::from(u < 0.55 && upper);
            counts[2] += usize::from(u > 0.5 && lower);
            counts[3] += usize::from(u <= 0.5 && lower);
        }
        let corners = [
            SeriesLabelPosition::UpperRight,
            SeriesLabelPosition::UpperLeft,
            SeriesLabelPosition::LowerRight,
            SeriesLabelPosition::LowerLeft,
        ];
        let best = (1..4).fold(0, |b, i| if counts[i] < counts[b] { i } else { b });
        chart
            .configure_series_labels()
            .position(corners[best].clone())
            .margin((base * 0.6).round() as u32)
            .legend_area_size((base * 2.8).round() as u32)
            .label_font((FONT, base * 0.85))
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK.mix(0.4))
            .draw()?;
    }
    Ok(())
}

// ---------------------------------------------------------------------------------------------
// Scatter panels

/// The plotting box of width/height `aspect` inside `avail_w` × `avail_h` pixels (the whole
/// area for a non-finite or non-positive aspect), and the spare pixels along x and y that
/// centre it.
fn equal_aspect(avail_w: f64, avail_h: f64, aspect: f64) -> (f64, f64, u32, u32) {
    let (pw, ph) = if !aspect.is_finite() || aspect <= 0.0 {
        (avail_w, avail_h)
    } else if avail_w / avail_h > aspect {
        (avail_h * aspect, avail_h)
    } else {
        (avail_w, avail_w / aspect)
    };
    let ex = (avail_w - pw).max(0.0).round() as u32;
    let ey = (avail_h - ph).max(0.0).round() as u32;
    (pw, ph, ex, ey)
}

fn draw_scatter<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    sc: &Scatter,
    base: f64,
) -> Result<()> {
    let area = with_title(area, &sc.title, base)?;
    let (xlo, xhi) = resolve_range(Some(sc.x_range), std::iter::empty(), false, "scatter x")?;
    let (ylo, yhi) = resolve_range(Some(sc.y_range), std::iter::empty(), false, "scatter y")?;
    let (w, h) = area.dim_in_pixel();
    let mut fr = Frame {
        x_label: (base * 1.9).round() as u32,
        ..frame(base)
    };
    fr.y_label = y_label_width(&area, &fr, xlo..xhi, ylo..yhi, false, "", base)?;

    // Equal aspect: shrink the plotting box along one direction and centre it.
    let avail_w = w.saturating_sub(2 * fr.margin + fr.y_label).max(1) as f64;
    let avail_h = h.saturating_sub(2 * fr.margin + fr.x_label).max(1) as f64;
    let (pw, ph, ex, ey) = equal_aspect(avail_w, avail_h, (xhi - xlo) / (yhi - ylo));
    let mut chart = ChartBuilder::on(&area)
        .margin_left(fr.margin + ex / 2)
        .margin_right(fr.margin + ex - ex / 2)
        .margin_top(fr.margin + ey / 2)
        .margin_bottom(fr.margin + ey - ey / 2)
        .x_label_area_size(fr.x_label)
        .y_label_area_size(fr.y_label)
        .build_cartesian_2d(xlo..xhi, ylo..yhi)?;
    chart
        .configure_mesh()
        .x_labels(label_count_x(pw.max(1.0) as u32, base))
        .y_labels(label_count(ph.max(1.0) as u32, base * 0.7))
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

// ---------------------------------------------------------------------------------------------
// Map panels

/// Anchors of the colour scale (matplotlib's viridis at 0, 1/8, ..., 1), interpolated linearly.
const VIRIDIS: [(u8, u8, u8); 9] = [
    (68, 1, 84),
    (71, 44, 122),
    (59, 81, 139),
    (44, 113, 142),
    (33, 144, 141),
    (39, 173, 129),
    (92, 200, 99),
    (170, 220, 50),
    (253, 231, 37),
];

/// The colour of `f` in [0, 1] (clamped).
fn scale_colour(f: f64) -> RGBColor {
    let f = if f.is_finite() {
        f.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let x = f * (VIRIDIS.len() - 1) as f64;
    let i = (x.floor() as usize).min(VIRIDIS.len() - 2);
    let w = x - i as f64;
    let mix = |a: u8, b: u8| (a as f64 + w * (b as f64 - a as f64)).round() as u8;
    let (a, b) = (VIRIDIS[i], VIRIDIS[i + 1]);
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

fn draw_map<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    mp: &MapPanel,
    base: f64,
) -> Result<()> {
    let m = &mp.map;
    if m.nx == 0 || m.ny == 0 || m.values.len() != m.nx * m.ny {
        return err(format!(
            "map of {}x{} pixels holds {} values",
            m.nx,
            m.ny,
            m.values.len()
        ));
    }
    let (vlo, vhi) = resolve_range(Some(mp.range), std::iter::empty(), false, "map value")?;
    let area = with_title(area, &mp.title, base)?;
    let (w, _) = area.dim_in_pixel();
    let bar_w = (base * 6.5).round() as u32;
    let (plot_area, bar_area) = area.split_horizontally(w.saturating_sub(bar_w).max(1));
    let (xlo, xhi) = (m.lo[0], m.lo[0] + m.pixel * m.nx as f64);
    let (ylo, yhi) = (m.lo[1], m.lo[1] + m.pixel * m.ny as f64);
    let (pw, ph) = plot_area.dim_in_pixel();
    let fr = Frame {
        x_label: (base * 1.9).round() as u32,
        ..frame(base)
    };
    let y_label = (base * 3.2).round() as u32;
    let avail_w = pw.saturating_sub(2 * fr.margin + y_label).max(1) as f64;
    let avail_h = ph.saturating_sub(2 * fr.margin + fr.x_label).max(1) as f64;
    let (bw, bh, ex, ey) = equal_aspect(avail_w, avail_h, (xhi - xlo) / (yhi - ylo));
    let mut chart = ChartBuilder::on(&plot_area)
        .margin_left(fr.margin + ex / 2)
        .margin_right(fr.margin + ex - ex / 2)
        .margin_top(fr.margin + ey / 2)
        .margin_bottom(fr.margin + ey - ey / 2)
        .x_label_area_size(fr.x_label)
        .y_label_area_size(y_label)
        .build_cartesian_2d(xlo..xhi, ylo..yhi)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_labels(label_count_x(bw.max(1.0) as u32, base))
        .y_labels(label_count(bh.max(1.0) as u32, base * 0.7))
        .label_style((FONT, base * TICK_SCALE))
        .axis_style(BLACK.stroke_width(1))
        .draw()?;
    let span = vhi - vlo;
    chart.draw_series((0..m.ny).flat_map(|iy| {
        (0..m.nx).filter_map(move |ix| {
            let v = m.at(ix, iy);
            v.is_finite().then(|| {
                let x0 = m.lo[0] + ix as f64 * m.pixel;
                let y0 = m.lo[1] + iy as f64 * m.pixel;
                Rectangle::new(
                    [(x0, y0), (x0 + m.pixel, y0 + m.pixel)],
                    scale_colour((v - vlo) / span).filled(),
                )
            })
        })
    }))?;
    // Colour bar.
    let (_, bar_h) = bar_area.dim_in_pixel();
    let top = fr.margin + ey / 2;
    let bottom = fr.margin + ey - ey / 2 + fr.x_label;
    let mut bar = ChartBuilder::on(&bar_area)
        .margin_top(top)
        .margin_bottom(bottom)
        .margin_left((base * 0.3).round() as u32)
        .margin_right((base * 0.3).round() as u32)
        .y_label_area_size(0)
        .right_y_label_area_size((base * 3.6).round() as u32)
        .build_cartesian_2d(0.0..1.0, vlo..vhi)?;
    bar.configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .y_labels(label_count(
            bar_h.saturating_sub(top + bottom).max(1),
            base * 0.7,
        ))
        .y_desc(mp.label.as_str())
        .label_style((FONT, base * TICK_SCALE))
        .axis_desc_style((FONT, base * TICK_SCALE))
        .axis_style(BLACK.stroke_width(1))
        .draw()?;
    let steps = 128;
    bar.draw_series((0..steps).map(|k| {
        let a = vlo + span * k as f64 / steps as f64;
        let b = vlo + span * (k + 1) as f64 / steps as f64;
        Rectangle::new(
            [(0.0, a), (1.0, b)],
            scale_colour((k as f64 + 0.5) / steps as f64).filled(),
        )
    }))?;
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
            resolve_range(Some((2.0, 1.0)), std::iter::empty(), false, "x").unwrap(),
            (1.0, 2.0)
        );
    }

    #[test]
    fn log_ranges_hold_two_decades() {
        assert_eq!(decades(2.0, 8.0), (1.0, 10.0));
        assert_eq!(decades(0.5, 5.0), (0.1, 10.0));
        assert_eq!(decades(0.5, 20.0), (0.5, 20.0));
        assert_eq!(log_label(&1e-3), "1e-3");
    }
}
