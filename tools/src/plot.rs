//! Figures in the style of the paper, written as PNG and SVG with `plotters`.
//!
//! Two kinds: a top view of an arena with trajectories ([`Scene`], Fig. 5, 8, 10 — walls, obstacles,
//! numbered target positions, each trajectory's start marked with a square) and stacked time series
//! with vertical lines at switching moments ([`TimeSeries`], Fig. 9). Plots take plain geometry in
//! metres so they do not depend on the simulator's types. Every file is written atomically (rendered
//! to a temporary file in the destination directory, then renamed). Text is set in DejaVu Sans,
//! embedded in the binary (the `dejavu` crate, rasterised by `ab_glyph`), so a plot needs no system
//! font library and looks the same on every machine.

use std::fmt;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use plotters::coord::Shift;
use plotters::prelude::*;

/// A point in the arena's plane, metres.
pub type Point = (f64, f64);

/// How a line is drawn; the paper uses black and gray lines on white.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Shade {
    /// Black (the paper: OA behaviour, or the vector method).
    Black,
    /// Gray (the paper: GS behaviour, or the RC method).
    Gray,
    /// Blue, for a third series.
    Blue,
    /// Red, for targets and a fourth series.
    Red,
    /// Green, for a fifth series.
    Green,
}

impl Shade {
    fn colour(self) -> RGBColor {
        match self {
            Self::Black => RGBColor(0, 0, 0),
            Self::Gray => RGBColor(150, 150, 150),
            Self::Blue => RGBColor(31, 90, 180),
            Self::Red => RGBColor(210, 30, 30),
            Self::Green => RGBColor(30, 150, 60),
        }
    }
}

/// One trajectory: poses in order, drawn as a polyline. Its first point is marked with a square
/// when `mark_start` is set.
#[derive(Clone, Debug, PartialEq)]
pub struct Trajectory {
    /// Positions, metres.
    pub points: Vec<Point>,
    /// Line shade.
    pub shade: Shade,
    /// Legend label (empty: no legend entry).
    pub label: String,
    /// Draw the paper's small square at the first point.
    pub mark_start: bool,
}

/// A labelled target position (the paper's numbered squares).
#[derive(Clone, Debug, PartialEq)]
pub struct TargetMark {
    /// Centre, metres.
    pub position: Point,
    /// Half the side of the drawn square, metres.
    pub half_size: f64,
    /// Label drawn beside it (e.g. "1").
    pub label: String,
}

/// A top view of an arena with trajectories (Fig. 5, 8, 10).
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Scene {
    /// Title drawn above the plot.
    pub title: String,
    /// Wall segments, metres.
    pub walls: Vec<(Point, Point)>,
    /// Obstacles as closed polygons (corners in order), metres, with an optional label ("A").
    pub obstacles: Vec<(Vec<Point>, String)>,
    /// Target positions.
    pub targets: Vec<TargetMark>,
    /// Trajectories.
    pub trajectories: Vec<Trajectory>,
    /// Points marked with a cross (e.g. collisions).
    pub crosses: Vec<Point>,
}

impl Scene {
    /// The smallest box holding every wall, obstacle, target and trajectory point, with a margin.
    pub fn bounds(&self) -> (Point, Point) {
        let mut lo = (f64::INFINITY, f64::INFINITY);
        let mut hi = (f64::NEG_INFINITY, f64::NEG_INFINITY);
        let mut take = |p: Point| {
            if p.0.is_finite() && p.1.is_finite() {
                lo = (lo.0.min(p.0), lo.1.min(p.1));
                hi = (hi.0.max(p.0), hi.1.max(p.1));
            }
        };
        for &(a, b) in &self.walls {
            take(a);
            take(b);
        }
        for (poly, _) in &self.obstacles {
            poly.iter().copied().for_each(&mut take);
        }
        for t in &self.targets {
            take((t.position.0 - t.half_size, t.position.1 - t.half_size));
            take((t.position.0 + t.half_size, t.position.1 + t.half_size));
        }
        for t in &self.trajectories {
            t.points.iter().copied().for_each(&mut take);
        }
        if !lo.0.is_finite() {
            return ((-1.0, -1.0), (1.0, 1.0));
        }
        let margin = 0.05 * (hi.0 - lo.0).max(hi.1 - lo.1).max(0.1);
        ((lo.0 - margin, lo.1 - margin), (hi.0 + margin, hi.1 + margin))
    }
}

/// One named series of a time-series panel: `(time, value)` pairs.
#[derive(Clone, Debug, PartialEq)]
pub struct Series {
    /// Legend label.
    pub label: String,
    /// Line shade.
    pub shade: Shade,
    /// Samples `(x, y)`.
    pub points: Vec<Point>,
}

/// One panel (one y axis) of a [`TimeSeries`].
#[derive(Clone, Debug, PartialEq)]
pub struct Panel {
    /// Y axis label, with its unit.
    pub y_label: String,
    /// Series drawn in this panel.
    pub series: Vec<Series>,
}

/// Stacked panels sharing one x axis, with vertical lines at marked moments (Fig. 9).
#[derive(Clone, Debug, PartialEq, Default)]
pub struct TimeSeries {
    /// Title above the first panel.
    pub title: String,
    /// X axis label, with its unit.
    pub x_label: String,
    /// Panels, top to bottom.
    pub panels: Vec<Panel>,
    /// X positions of the vertical lines (switching moments).
    pub markers: Vec<f64>,
}

/// Why a plot could not be written.
#[derive(Debug)]
pub enum PlotError {
    /// Drawing failed (the backend's message).
    Draw(String),
    /// Writing the file failed.
    Io {
        /// The file being written.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
}

impl fmt::Display for PlotError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Draw(m) => write!(f, "drawing failed: {m}"),
            Self::Io { path, source } => write!(f, "cannot write {}: {source}", path.display()),
        }
    }
}

impl std::error::Error for PlotError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            Self::Io { source, .. } => Some(source),
            Self::Draw(_) => None,
        }
    }
}

/// The font family every text of a plot is set in.
const FONT: &str = "sans-serif";

/// Registers the embedded DejaVu Sans as [`FONT`] with `plotters`, once per process.
fn register_font() -> Result<(), PlotError> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let ok = *REGISTERED
        .get_or_init(|| plotters::style::register_font(FONT, FontStyle::Normal, dejavu::sans::regular()).is_ok());
    if ok {
        Ok(())
    } else {
        Err(PlotError::Draw("the embedded DejaVu Sans font could not be parsed".into()))
    }
}

/// A tick's label as `plotters` prints it by default, without the sign of a zero: a key point
/// that lands a hair below 0 would read "-0.0".
fn tick_label(value: &f64) -> String {
    let text = plotters::data::float::FloatPrettyPrinter { allow_scientific: false, min_decimal: 1, max_decimal: 5 }
        .print(*value);
    match text.strip_prefix('-') {
        Some(zero) if zero.chars().all(|c| c == '0' || c == '.') => zero.to_string(),
        _ => text,
    }
}

fn draw_err<E: std::fmt::Debug>(e: E) -> PlotError {
    PlotError::Draw(format!("{e:?}"))
}

/// Pixel size of arena plots (the long side).
const SCENE_PIXELS: u32 = 800;
/// Pixel size of time-series plots.
const SERIES_SIZE: (u32, u32) = (1000, 720);

/// Writes `scene` as `<stem>.png` and `<stem>.svg`; returns both paths.
pub fn write_scene(scene: &Scene, stem: &Path) -> Result<[PathBuf; 2], PlotError> {
    let ((x0, y0), (x1, y1)) = scene.bounds();
    let aspect = ((y1 - y0) / (x1 - x0)).clamp(0.25, 4.0);
    let size = if aspect <= 1.0 {
        (SCENE_PIXELS, ((SCENE_PIXELS as f64) * aspect) as u32 + 60)
    } else {
        (((SCENE_PIXELS as f64) / aspect) as u32, SCENE_PIXELS + 60)
    };
    write_both(stem, size, Figure::Scene(scene))
}

/// Writes `series` as `<stem>.png` and `<stem>.svg`; returns both paths.
pub fn write_time_series(series: &TimeSeries, stem: &Path) -> Result<[PathBuf; 2], PlotError> {
    write_both(stem, SERIES_SIZE, Figure::Series(series))
}

/// What to draw, independent of the backend.
#[derive(Clone, Copy)]
enum Figure<'a> {
    Scene(&'a Scene),
    Series(&'a TimeSeries),
}

impl Figure<'_> {
    fn draw<DB: DrawingBackend>(self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
        match self {
            Self::Scene(s) => draw_scene(s, root),
            Self::Series(s) => draw_time_series(s, root),
        }
    }
}

fn write_both(stem: &Path, size: (u32, u32), figure: Figure<'_>) -> Result<[PathBuf; 2], PlotError> {
    register_font()?;
    let png = stem.with_extension("png");
    let svg = stem.with_extension("svg");
    let io = |path: &Path| {
        let path = path.to_path_buf();
        move |source| PlotError::Io { path, source }
    };

    // SVG: render into a string, then write atomically.
    let mut text = String::new();
    {
        let root = SVGBackend::with_string(&mut text, size).into_drawing_area();
        figure.draw(&root)?;
        root.present().map_err(draw_err)?;
    }
    crate::atomic::write_file(&svg, text.as_bytes()).map_err(io(&svg))?;

    // PNG: plotters encodes by file extension, so it renders into a temporary `.png` beside the
    // target, which then gets the same permissions, sync and rename as every other output.
    let tmp = crate::atomic::temp_beside(&png).map_err(io(&png))?;
    {
        let root = BitMapBackend::new(tmp.path(), size).into_drawing_area();
        figure.draw(&root)?;
        root.present().map_err(draw_err)?;
    }
    crate::atomic::persist(tmp, &png).map_err(io(&png))?;
    Ok([png, svg])
}

fn draw_scene<DB: DrawingBackend>(scene: &Scene, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
    root.fill(&WHITE).map_err(draw_err)?;
    let ((x0, y0), (x1, y1)) = scene.bounds();
    let mut chart = ChartBuilder::on(root)
        .caption(&scene.title, (FONT, 20))
        .margin(10)
        .x_label_area_size(35)
        .y_label_area_size(45)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(draw_err)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc("x (m)")
        .y_desc("y (m)")
        .x_label_formatter(&tick_label)
        .y_label_formatter(&tick_label)
        .label_style((FONT, 13))
        .draw()
        .map_err(draw_err)?;

    let wall = ShapeStyle::from(&BLACK).stroke_width(3);
    for &(a, b) in &scene.walls {
        chart.draw_series(std::iter::once(PathElement::new(vec![a, b], wall))).map_err(draw_err)?;
    }
    let obstacle_fill = RGBColor(200, 200, 200).filled();
    for (poly, label) in &scene.obstacles {
        chart.draw_series(std::iter::once(Polygon::new(poly.clone(), obstacle_fill))).map_err(draw_err)?;
        let mut outline = poly.clone();
        if let Some(&first) = poly.first() {
            outline.push(first);
        }
        chart.draw_series(std::iter::once(PathElement::new(outline, BLACK.stroke_width(1)))).map_err(draw_err)?;
        if !label.is_empty() && !poly.is_empty() {
            let n = poly.len() as f64;
            let c = (poly.iter().map(|p| p.0).sum::<f64>() / n, poly.iter().map(|p| p.1).sum::<f64>() / n);
            chart
                .draw_series(std::iter::once(Text::new(label.clone(), c, (FONT, 16).into_font())))
                .map_err(draw_err)?;
        }
    }
    let red = Shade::Red.colour();
    for t in &scene.targets {
        let (cx, cy) = t.position;
        let h = t.half_size;
        chart
            .draw_series(std::iter::once(Rectangle::new([(cx - h, cy - h), (cx + h, cy + h)], red.mix(0.6).filled())))
            .map_err(draw_err)?;
        chart
            .draw_series(std::iter::once(Rectangle::new([(cx - h, cy - h), (cx + h, cy + h)], red.stroke_width(1))))
            .map_err(draw_err)?;
        if !t.label.is_empty() {
            chart
                .draw_series(std::iter::once(Text::new(
                    t.label.clone(),
                    (cx + h * 1.3, cy + h * 1.3),
                    (FONT, 16).into_font().color(&BLACK),
                )))
                .map_err(draw_err)?;
        }
    }
    for t in &scene.trajectories {
        let colour = t.shade.colour();
        let series = chart
            .draw_series(std::iter::once(PathElement::new(t.points.clone(), colour.stroke_width(2))))
            .map_err(draw_err)?;
        if !t.label.is_empty() {
            series
                .label(t.label.clone())
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], colour.stroke_width(2)));
        }
        if let (true, Some(&(sx, sy))) = (t.mark_start, t.points.first()) {
            let h = 0.012 * (x1 - x0).max(y1 - y0);
            chart
                .draw_series(std::iter::once(Rectangle::new(
                    [(sx - h, sy - h), (sx + h, sy + h)],
                    colour.stroke_width(2),
                )))
                .map_err(draw_err)?;
        }
    }
    if !scene.crosses.is_empty() {
        chart.draw_series(scene.crosses.iter().map(|&p| Cross::new(p, 5, red.stroke_width(2)))).map_err(draw_err)?;
    }
    if scene.trajectories.iter().any(|t| !t.label.is_empty()) {
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font((FONT, 13))
            .position(legend_corner(scene))
            .draw()
            .map_err(draw_err)?;
    }
    Ok(())
}

/// The corner of a scene whose legend would hide the least: no target if any corner allows, then
/// the fewest obstacle and trajectory points. Of equal corners the first of upper right, upper
/// left, lower right, lower left.
fn legend_corner(scene: &Scene) -> SeriesLabelPosition {
    // The legend's extent as a fraction of the plot (two or three entries at 13 px on 800 px).
    const WIDTH: f64 = 0.25;
    const HEIGHT: f64 = 0.12;
    let ((x0, y0), (x1, y1)) = scene.bounds();
    let (w, h) = ((x1 - x0) * WIDTH, (y1 - y0) * HEIGHT);
    let corners = [
        (SeriesLabelPosition::UpperRight, (x1 - w, y1 - h)),
        (SeriesLabelPosition::UpperLeft, (x0, y1 - h)),
        (SeriesLabelPosition::LowerRight, (x1 - w, y0)),
        (SeriesLabelPosition::LowerLeft, (x0, y0)),
    ];
    let hidden = |&(lx, ly): &(f64, f64)| {
        let inside = |p: &Point| p.0 >= lx && p.0 <= lx + w && p.1 >= ly && p.1 <= ly + h;
        let targets = scene
            .targets
            .iter()
            .filter(|t| {
                let (c, r) = (t.position, t.half_size);
                c.0 + r >= lx && c.0 - r <= lx + w && c.1 + r >= ly && c.1 - r <= ly + h
            })
            .count();
        // Obstacles cover the legend's box where a 5 × 3 grid of its points lies inside one.
        let grid = (0..5).flat_map(|i| (0..3).map(move |j| (lx + w * i as f64 / 4.0, ly + h * j as f64 / 2.0)));
        let covered = grid.filter(|p| scene.obstacles.iter().any(|(poly, _)| contains(poly, *p))).count();
        let path: usize = scene.trajectories.iter().map(|t| t.points.iter().filter(|p| inside(p)).count()).sum();
        (targets, 20 * covered + path)
    };
    corners.into_iter().min_by_key(|(_, at)| hidden(at)).map_or(SeriesLabelPosition::UpperRight, |(corner, _)| corner)
}

/// Whether `p` lies inside the polygon `poly` (even-odd rule).
fn contains(poly: &[Point], p: Point) -> bool {
    let mut inside = false;
    for (i, &a) in poly.iter().enumerate() {
        let b = poly[(i + 1) % poly.len()];
        if (a.1 > p.1) != (b.1 > p.1) && p.0 < a.0 + (p.1 - a.1) * (b.0 - a.0) / (b.1 - a.1) {
            inside = !inside;
        }
    }
    inside
}

fn draw_time_series<DB: DrawingBackend>(ts: &TimeSeries, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
    root.fill(&WHITE).map_err(draw_err)?;
    let root = root.titled(&ts.title, (FONT, 20)).map_err(draw_err)?;
    let count = ts.panels.len().max(1);
    let areas = root.split_evenly((count, 1));
    let (mut t0, mut t1) = (f64::INFINITY, f64::NEG_INFINITY);
    for s in ts.panels.iter().flat_map(|p| &p.series) {
        for &(x, _) in &s.points {
            if x.is_finite() {
                t0 = t0.min(x);
                t1 = t1.max(x);
            }
        }
    }
    if t0.partial_cmp(&t1) != Some(std::cmp::Ordering::Less) {
        (t0, t1) = (0.0, 1.0);
    }
    for (index, (panel, area)) in ts.panels.iter().zip(&areas).enumerate() {
        let (mut v0, mut v1) = (f64::INFINITY, f64::NEG_INFINITY);
        for &(_, y) in panel.series.iter().flat_map(|s| &s.points) {
            if y.is_finite() {
                v0 = v0.min(y);
                v1 = v1.max(y);
            }
        }
        if v0.partial_cmp(&v1) != Some(std::cmp::Ordering::Less) {
            (v0, v1) = if v0.is_finite() { (v0 - 1.0, v0 + 1.0) } else { (-1.0, 1.0) };
        }
        let pad = 0.05 * (v1 - v0);
        let last = index + 1 == count;
        let mut chart = ChartBuilder::on(area)
            .margin(8)
            .x_label_area_size(if last { 35 } else { 10 })
            .y_label_area_size(60)
            .build_cartesian_2d(t0..t1, (v0 - pad)..(v1 + pad))
            .map_err(draw_err)?;
        let mut mesh = chart.configure_mesh();
        mesh.disable_mesh()
            .y_desc(panel.y_label.as_str())
            .x_label_formatter(&tick_label)
            .y_label_formatter(&tick_label)
            .label_style((FONT, 12));
        if last {
            mesh.x_desc(ts.x_label.as_str());
        } else {
            mesh.x_labels(0);
        }
        mesh.draw().map_err(draw_err)?;
        for &m in &ts.markers {
            chart
                .draw_series(std::iter::once(PathElement::new(
                    vec![(m, v0 - pad), (m, v1 + pad)],
                    RGBColor(90, 90, 90).stroke_width(1),
                )))
                .map_err(draw_err)?;
        }
        for s in &panel.series {
            let colour = s.shade.colour();
            chart
                .draw_series(std::iter::once(PathElement::new(s.points.clone(), colour.stroke_width(1))))
                .map_err(draw_err)?
                .label(s.label.clone())
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], colour.stroke_width(2)));
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font((FONT, 12))
            .position(SeriesLabelPosition::UpperRight)
            .draw()
            .map_err(draw_err)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square_scene() -> Scene {
        let c = [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)];
        Scene {
            title: "test".into(),
            walls: (0..4).map(|i| (c[i], c[(i + 1) % 4])).collect(),
            obstacles: vec![(vec![(0.4, 0.4), (0.6, 0.4), (0.6, 0.6), (0.4, 0.6)], "A".into())],
            targets: vec![TargetMark { position: (0.9, 0.9), half_size: 0.03, label: "1".into() }],
            trajectories: vec![Trajectory {
                points: vec![(0.1, 0.1), (0.2, 0.3), (0.5, 0.8)],
                shade: Shade::Gray,
                label: "RC".into(),
                mark_start: true,
            }],
            crosses: vec![(0.5, 0.5)],
        }
    }

    #[test]
    fn bounds_hold_everything_with_margin() {
        let ((x0, y0), (x1, y1)) = square_scene().bounds();
        assert!(x0 < 0.0 && y0 < 0.0 && x1 > 1.0 && y1 > 1.0);
        assert!(x1 - x0 < 1.2);
    }

    #[test]
    fn the_legend_goes_where_it_hides_no_target_and_the_least_ink() {
        let mut scene = square_scene();
        // The target sits in the upper right and the path runs through the upper left.
        scene.trajectories[0].points = (0..50).map(|k| (0.05, 0.7 + 0.005 * k as f64)).collect();
        assert!(matches!(legend_corner(&scene), SeriesLabelPosition::LowerRight));
        // An obstacle over the lower right sends it to the lower left.
        scene.obstacles.push((vec![(0.6, -0.1), (1.1, -0.1), (1.1, 0.3), (0.6, 0.3)], String::new()));
        assert!(matches!(legend_corner(&scene), SeriesLabelPosition::LowerLeft));
        assert!(contains(&scene.obstacles[1].0, (0.8, 0.1)) && !contains(&scene.obstacles[1].0, (0.5, 0.1)));
    }

    #[test]
    fn tick_labels_print_as_plotters_does_but_never_a_negative_zero() {
        let near_zero = -2.7e-17; // a key point a hair below 0
        let labels: Vec<String> = [near_zero, -0.0, 0.0, -0.3, 0.25, 20.0, -1e-7].iter().map(tick_label).collect();
        assert_eq!(labels, ["0.0", "0.0", "0.0", "-0.3", "0.25", "20.0", "0.0"]);
    }

    #[test]
    fn scene_and_series_write_png_and_svg() {
        let dir = tempfile::tempdir().unwrap();
        let [png, svg] = write_scene(&square_scene(), &dir.path().join("scene")).unwrap();
        let bytes = std::fs::read(&png).unwrap();
        assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
        let text = std::fs::read_to_string(&svg).unwrap();
        assert!(text.contains("<svg") && text.trim_end().ends_with("</svg>"));

        let ts = TimeSeries {
            title: "states".into(),
            x_label: "time (s)".into(),
            panels: vec![Panel {
                y_label: "x".into(),
                series: vec![Series { label: "a".into(), shade: Shade::Black, points: vec![(0.0, 1.0), (1.0, 2.0)] }],
            }],
            markers: vec![0.5],
        };
        let [png, _] = write_time_series(&ts, &dir.path().join("ts")).unwrap();
        assert_eq!(&std::fs::read(png).unwrap()[..4], b"\x89PNG");
        // No temporaries left behind.
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 4);
        // Ordinary permissions, as every other output (temporary files are created 0600).
        #[cfg(unix)]
        for entry in std::fs::read_dir(dir.path()).unwrap() {
            use std::os::unix::fs::PermissionsExt;
            let mode = entry.unwrap().metadata().unwrap().permissions().mode() & 0o777;
            assert_eq!(mode, 0o644);
        }
    }
}
