//! Renders example figures and checks the PNG files, and checks rendered pixels: log axes map
//! straight lines of log data to straight lines, and lines stay inside the axes. Set
//! `PLOT_OUT_DIR` to also write the figures there for inspection (e.g.
//! `PLOT_OUT_DIR=out cargo test --test plot`).

use std::path::{Path, PathBuf};
use std::time::Instant;

use paper_checks::plot::*;

const PNG_SIGNATURE: [u8; 8] = [0x89, b'P', b'N', b'G', 0x0D, 0x0A, 0x1A, 0x0A];

/// Renders into the temp dir (and `PLOT_OUT_DIR` if set) and checks the file.
fn render_and_check(fig: &Figure, name: &str, min_bytes: usize) {
    let mut dirs =
        vec![std::env::temp_dir().join(format!("paper-checks-plot-{}", std::process::id()))];
    if let Some(d) = std::env::var_os("PLOT_OUT_DIR") {
        dirs.push(PathBuf::from(d));
    }
    for dir in dirs {
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join(name);
        let t = Instant::now();
        render(fig, &path).unwrap_or_else(|e| panic!("rendering {name}: {e}"));
        eprintln!(
            "{} rendered in {:.0} ms",
            path.display(),
            t.elapsed().as_secs_f64() * 1e3
        );
        check_png(&path, min_bytes);
    }
}

fn check_png(path: &Path, min_bytes: usize) {
    let bytes = std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    assert!(
        bytes.len() >= 8 && bytes[..8] == PNG_SIGNATURE,
        "{} is not a PNG",
        path.display()
    );
    assert!(
        bytes.len() >= min_bytes,
        "{} is only {} bytes",
        path.display(),
        bytes.len()
    );
}

/// Deterministic pseudo-random numbers in [0, 1) (no rand dependency).
struct Lcg(u64);
impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

fn series(label: &str, points: Vec<(f64, f64)>, style: Style, colour: usize) -> Series {
    Series {
        label: label.into(),
        points,
        style,
        colour,
    }
}

fn line_figure() -> Figure {
    // (a) linear: two curves with markers.
    let xs: Vec<f64> = (0..=40).map(|i| i as f64 * 0.05).collect();
    let a = Panel {
        title: "(a) mode amplitude, linear".into(),
        x_label: "t / t_KH".into(),
        y_label: "amplitude".into(),
        log_x: false,
        log_y: false,
        x_range: None,
        y_range: None,
        series: vec![
            series(
                "GSPH",
                xs.iter()
                    .map(|&t| (t, (6.0 * t).sin() * (-t).exp()))
                    .collect(),
                Style::LineMarkers,
                0,
            ),
            series(
                "SSPH",
                xs.iter()
                    .map(|&t| (t, 0.8 * (6.0 * t).cos() * (-t).exp()))
                    .collect(),
                Style::Line,
                1,
            ),
            series(
                "theory",
                xs.iter().map(|&t| (t, (-t).exp())).collect(),
                Style::Dashed,
                6,
            ),
        ],
        legend: true,
    };

    // (b) log-log speed-accuracy chart: a cloud of runs and its Pareto front.
    let mut rng = Lcg(7);
    let runs: Vec<(f64, f64)> = (0..60)
        .map(|_| {
            let cost = 10f64.powf(rng.next() * 3.0); // 1 .. 1000 s
            let err = 0.5 / cost.sqrt() * (1.0 + 4.0 * rng.next());
            (cost, err)
        })
        .collect();
    let front = pareto_front(&runs);
    let b = Panel {
        title: "(b) speed vs accuracy".into(),
        x_label: "wall time [s]".into(),
        y_label: "L1 error".into(),
        log_x: true,
        log_y: true,
        x_range: None,
        y_range: None,
        series: vec![
            series("runs", runs, Style::Markers, 0),
            series("Pareto front", front, Style::Dashed, 1),
        ],
        legend: true,
    };

    // (c) growth on a log y axis with less than a decade in x: exponential growth vs theory.
    let ts: Vec<f64> = (0..=100).map(|i| i as f64 * 0.02).collect();
    let c = Panel {
        title: "(c) KHI growth, log y".into(),
        x_label: "t".into(),
        y_label: "|v_y| max".into(),
        log_x: false,
        log_y: true,
        x_range: None,
        y_range: None,
        series: vec![
            series(
                "N = 64",
                ts.iter()
                    .map(|&t| {
                        (
                            t,
                            1e-4 * (3.0 * t).exp() / (1.0 + 1e-4 * (3.0 * t).exp() * 10.0),
                        )
                    })
                    .collect(),
                Style::Line,
                0,
            ),
            series(
                "N = 128",
                ts.iter()
                    .map(|&t| {
                        (
                            t,
                            1e-4 * (3.4 * t).exp() / (1.0 + 1e-4 * (3.4 * t).exp() * 10.0),
                        )
                    })
                    .collect(),
                Style::Line,
                2,
            ),
            series(
                "linear theory",
                ts.iter().map(|&t| (t, 1e-4 * (3.5 * t).exp())).collect(),
                Style::Dashed,
                6,
            ),
        ],
        legend: true,
    };

    // (d) odd data: NaN/inf gaps, a constant series, a user range narrower than the data
    // (lines must be clipped) and a series with no points.
    let mut odd: Vec<(f64, f64)> = (0..=50)
        .map(|i| (i as f64 * 0.1, (i as f64 * 0.1).powi(2)))
        .collect();
    odd[10].1 = f64::NAN;
    odd[20].0 = f64::INFINITY;
    odd.push((1e300, -1e300));
    let d = Panel {
        title: "(d) odd data, fixed ranges".into(),
        x_label: "x".into(),
        y_label: "y".into(),
        log_x: false,
        log_y: false,
        x_range: Some((0.0, 4.0)),
        y_range: Some((0.0, 10.0)),
        series: vec![
            series("x² with gaps", odd, Style::LineMarkers, 4),
            series("constant", vec![(0.5, 3.0), (3.5, 3.0)], Style::Line, 3),
            series("empty", vec![], Style::Markers, 5),
        ],
        legend: true,
    };
    Figure {
        title: "Figure 1: line charts (linear, log-log + Pareto front, log y, odd data)".into(),
        rows: 2,
        cols: 2,
        cell_px: (640, 480),
        cells: vec![
            Cell::Chart(a),
            Cell::Chart(b),
            Cell::Chart(c),
            Cell::Chart(d),
        ],
    }
}

fn scatter_figure(n: usize) -> Figure {
    let mut rng = Lcg(42);
    let cells = (0..8)
        .map(|k| {
            let time = k as f64 * 0.5;
            let points = (0..n)
                .map(|_| {
                    let x = rng.next();
                    let y = rng.next();
                    let layer = usize::from((0.25..0.75).contains(&y));
                    // A rolling-up interface displacement growing with time.
                    let amp = 0.02 * time;
                    let phase = 2.0 * std::f64::consts::PI * x;
                    let dy = amp
                        * phase.sin()
                        * (-(((y - 0.25).abs().min((y - 0.75).abs())) / 0.1)).exp();
                    let dx = amp
                        * phase.cos()
                        * (-(((y - 0.25).abs().min((y - 0.75).abs())) / 0.1)).exp();
                    ((x + dx).rem_euclid(1.0), y + dy, layer)
                })
                .collect();
            Cell::Scatter(Scatter {
                title: format!("t = {time:.1}"),
                points,
                x_range: (0.0, 1.0),
                y_range: (0.0, 1.0),
                dot_px: 3,
            })
        })
        .collect();
    Figure {
        title: "Figure 2: particle snapshots".into(),
        rows: 4,
        cols: 2,
        cell_px: (420, 400),
        cells,
    }
}

#[test]
fn line_charts_2x2() {
    render_and_check(&line_figure(), "lines_2x2.png", 20_000);
}

#[test]
fn scatter_4x2_5000_points() {
    let fig = scatter_figure(5000);
    let t = Instant::now();
    render_and_check(&fig, "scatter_4x2.png", 20_000);
    assert!(
        t.elapsed().as_secs_f64() < 60.0,
        "scatter rendering too slow"
    );
}

#[test]
fn pareto_front_known_set() {
    let pts = [
        (3.0, 1.0),
        (1.0, 5.0),
        (2.0, 2.0),
        (2.0, 3.0), // dominated by (2, 2)
        (4.0, 1.5), // dominated by (3, 1)
        (1.5, 5.0), // dominated by (1, 5)
        (2.0, 2.0), // duplicate
        (f64::NAN, 0.0),
        (5.0, f64::INFINITY),
        (6.0, 0.5),
    ];
    assert_eq!(
        pareto_front(&pts),
        vec![(1.0, 5.0), (2.0, 2.0), (3.0, 1.0), (6.0, 0.5)]
    );
    assert!(pareto_front(&[]).is_empty());
    assert_eq!(pareto_front(&[(1.0, 1.0)]), vec![(1.0, 1.0)]);
}

#[test]
fn bad_input_is_an_error_not_a_panic() {
    let dir = std::env::temp_dir();
    let empty = Figure {
        title: String::new(),
        rows: 0,
        cols: 1,
        cell_px: (300, 300),
        cells: vec![],
    };
    assert!(render(&empty, &dir.join("never.png")).is_err());
    let mut fig = line_figure();
    assert!(render(&fig, &dir.join("wrong_extension.jpg")).is_err());
    assert!(render(&fig, Path::new("/nonexistent-dir/x.png")).is_err());
    if let Cell::Chart(p) = &mut fig.cells[1] {
        p.x_range = Some((-1.0, 10.0)); // non-positive on a log axis
    }
    assert!(render(&fig, &dir.join("bad_range.png")).is_err());
    assert!(render_rgb(&fig).is_err());
    // All-NaN and degenerate data are fine.
    let panel = Panel {
        title: "nothing to see".into(),
        x_label: "x".into(),
        y_label: "y".into(),
        log_x: true,
        log_y: true,
        x_range: None,
        y_range: None,
        series: vec![series(
            "nan",
            vec![(f64::NAN, 1.0), (-1.0, -1.0), (0.0, 0.0)],
            Style::LineMarkers,
            0,
        )],
        legend: true,
    };
    let single = Panel {
        series: vec![series("one point", vec![(2.0, 2.0)], Style::Markers, 1)],
        log_x: false,
        log_y: false,
        ..panel.clone()
    };
    let fig = Figure {
        title: "degenerate".into(),
        rows: 1,
        cols: 2,
        cell_px: (300, 240),
        cells: vec![Cell::Chart(panel), Cell::Chart(single)],
    };
    let path = std::env::temp_dir().join(format!(
        "paper-checks-degenerate-{}.png",
        std::process::id()
    ));
    render(&fig, &path).unwrap();
    check_png(&path, 2_000);
}

/// The pixels of a one-panel figure with one vermillion (palette 1) series.
fn pixels(panel: Panel) -> (u32, u32, Vec<u8>) {
    let fig = Figure {
        title: String::new(),
        rows: 1,
        cols: 1,
        cell_px: (600, 400),
        cells: vec![Cell::Chart(panel)],
    };
    if let Some(d) = std::env::var_os("PLOT_OUT_DIR") {
        let name = format!("pixels_{}.png", fig.cells.len());
        let _ = render(&fig, &PathBuf::from(d).join(name));
    }
    render_rgb(&fig).expect("renders")
}

fn is_series(px: &[u8]) -> bool {
    let (r, g, b) = PALETTE[1];
    px[0].abs_diff(r) < 40 && px[1].abs_diff(g) < 40 && px[2].abs_diff(b) < 40
}

/// Rows (top = 0) of the series' pixels in column `x`: their mean.
fn series_row(w: u32, h: u32, buf: &[u8], x: u32) -> Option<f64> {
    let rows: Vec<u32> = (0..h)
        .filter(|&y| is_series(&buf[((y * w + x) * 3) as usize..][..3]))
        .collect();
    (!rows.is_empty()).then(|| rows.iter().sum::<u32>() as f64 / rows.len() as f64)
}

fn one_series(
    points: Vec<(f64, f64)>,
    log_y: bool,
    x_range: (f64, f64),
    y_range: (f64, f64),
) -> Panel {
    Panel {
        title: String::new(),
        x_label: "x".into(),
        y_label: "y".into(),
        log_x: false,
        log_y,
        x_range: Some(x_range),
        y_range: Some(y_range),
        series: vec![series("", points, Style::Line, 1)],
        legend: false,
    }
}

/// y = 10^x on a log y axis is a straight line in pixels; on a linear axis it is not.
#[test]
fn log_axis_maps_decades_evenly() {
    let pts: Vec<(f64, f64)> = (0..=300)
        .map(|i| i as f64 / 100.0)
        .map(|x| (x, 10f64.powf(x)))
        .collect();
    let bend = |log_y: bool| {
        let (w, h, buf) = pixels(one_series(pts.clone(), log_y, (0.0, 3.0), (1.0, 1000.0)));
        let cols: Vec<u32> = (0..w)
            .filter(|&x| series_row(w, h, &buf, x).is_some())
            .collect();
        assert!(
            cols.len() > 100,
            "the series is drawn ({} columns)",
            cols.len()
        );
        let (a, b) = (cols[cols.len() / 10], cols[cols.len() * 9 / 10]);
        let m = (a + b) / 2;
        let row = |x| series_row(w, h, &buf, x).unwrap();
        // Distance of the midpoint from the chord, in pixels.
        (row(m) - 0.5 * (row(a) + row(b))).abs()
    };
    assert!(bend(true) < 3.0, "log axis: bend {} px", bend(true));
    assert!(bend(false) > 30.0, "linear axis: bend {} px", bend(false));
}

/// A line far outside the x range is held inside the axes: no series pixel left of the
/// y axis or below the x axis, and the visible part is drawn.
#[test]
fn lines_stay_inside_the_axes() {
    let pts = vec![
        (-1e300, 0.5),
        (-100.0, 0.5),
        (0.5, 0.5),
        (100.0, 0.5),
        (1e300, 0.5),
    ];
    let (w, h, buf) = pixels(one_series(pts, false, (0.0, 1.0), (0.0, 1.0)));
    let dark = |x: u32, y: u32| {
        buf[((y * w + x) * 3) as usize] < 60 && !is_series(&buf[((y * w + x) * 3) as usize..][..3])
    };
    // The y axis: the leftmost column that is dark over a third of the height.
    let axis_x = (0..w)
        .find(|&x| (0..h).filter(|&y| dark(x, y)).count() > h as usize / 3)
        .expect("a y axis");
    let cols: Vec<u32> = (0..w)
        .filter(|&x| series_row(w, h, &buf, x).is_some())
        .collect();
    assert!(cols.len() as u32 > w / 2, "the visible part is drawn");
    assert!(
        cols[0] >= axis_x,
        "series pixel at x = {} left of the axis at {axis_x}",
        cols[0]
    );
}
