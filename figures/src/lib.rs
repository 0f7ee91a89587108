//! Figures for the examples of contact2d (line charts, contact-status
//! maps, deformed meshes), each written as `<stem>.svg` and `<stem>.png`
//! with plotters. Legends sit in a band outside the data, so they never
//! hide it; mesh panels are true scale and share one colour bar.
//!
//! An unpublished member of the workspace (`publish = false`): the
//! examples reach it as a path-only dev-dependency of contact2d, so the
//! published crate carries neither this code, nor plotters, nor the font.
//!
//! Text uses the embedded DejaVu Sans (`fonts/DejaVuSans.ttf` in this
//! crate, licence in `fonts/DejaVuSans-LICENSE.txt`) so that figures look
//! the same on every machine. plotters' bitmap backend neither
//! anti-aliases lines nor places glyphs between pixels, so the PNG is
//! drawn at `SUPERSAMPLE` times its size and averaged down. Invalid input
//! is an error, not a panic.

#![forbid(unsafe_code)]

use std::error::Error;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use contact2d::prelude::PairStatus;
use plotters::chart::MeshStyle;
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::register_font;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// What every drawing function returns.
pub type PlotResult = Result<(), Box<dyn Error>>;
/// What drawing on a backend returns.
type Drawn<DB, T = ()> = Result<T, DrawingAreaErrorKind<<DB as DrawingBackend>::ErrorType>>;

/// The Okabe–Ito palette, distinguishable with the common colour-vision
/// deficiencies, in the order series get their colours.
pub const PALETTE: [RGBColor; 7] = [
    RGBColor(0, 114, 178),   // blue
    RGBColor(213, 94, 0),    // vermillion
    RGBColor(0, 158, 115),   // bluish green
    RGBColor(204, 121, 167), // reddish purple
    RGBColor(230, 159, 0),   // orange
    RGBColor(86, 180, 233),  // sky blue
    RGBColor(0, 0, 0),       // black
];
const TEXT: RGBColor = RGBColor(20, 20, 20);
const AXIS: RGBColor = RGBColor(60, 60, 60);
const GRID: RGBColor = RGBColor(226, 226, 226);

/// The colour and legend text of a contact status, the same in every figure.
pub fn status_style(status: PairStatus) -> (RGBColor, &'static str) {
    match status {
        PairStatus::Open => (RGBColor(222, 222, 222), "open"),
        PairStatus::Stick => (PALETTE[0], "stick"),
        PairStatus::Slip => (PALETTE[1], "slip"),
    }
}

/// The legend of [`status_style`], each colour shown by `sample`.
fn status_legend(sample: Sample) -> Vec<(&'static str, RGBColor, Sample)> {
    let entry = |s| (status_style(s).1, status_style(s).0, sample);
    let all = [PairStatus::Open, PairStatus::Stick, PairStatus::Slip];
    all.map(entry).to_vec()
}

const FAMILY: &str = "sans-serif";
static FONT_BYTES: &[u8] = include_bytes!("../fonts/DejaVuSans.ttf");
const TITLE_PX: f64 = 22.0;
const LABEL_PX: f64 = 17.0;
const TICK_PX: f64 = 14.0;
/// How many times larger (per direction) than the PNG its drawing is.
const SUPERSAMPLE: u32 = 3;

/// Drawing pixels per image pixel (1 for the SVG, [`SUPERSAMPLE`] for the
/// PNG): sizes are given in image pixels.
#[derive(Clone, Copy)]
struct Px(f64);

impl Px {
    fn n(self, v: f64) -> u32 {
        (v * self.0).round() as u32
    }
    fn i(self, v: f64) -> i32 {
        (v * self.0).round() as i32
    }
    fn font(self, px: f64) -> TextStyle<'static> {
        (FAMILY, px * self.0).into_font().color(&TEXT)
    }
    fn line(self, color: impl Color, width: f64) -> ShapeStyle {
        color.stroke_width(self.n(width).max(1))
    }
}

/// A figure drawn the same way on the SVG and the PNG backend.
trait Figure {
    fn size(&self) -> (u32, u32);
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>, k: Px) -> Drawn<DB>;
}

/// Draws `figure` into `<stem>.svg` and `<stem>.png`.
fn render(stem: &Path, figure: &impl Figure) -> PlotResult {
    static FONT: OnceLock<bool> = OnceLock::new();
    let register = || register_font(FAMILY, FontStyle::Normal, FONT_BYTES).is_ok();
    if !*FONT.get_or_init(register) {
        return Err("plot: the embedded font could not be read".into());
    }
    let (w, h) = figure.size();
    if let Some(dir) = stem.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir)?;
    }
    let path = |extension: &str| {
        let mut name = stem.as_os_str().to_owned();
        name.push(extension);
        PathBuf::from(name)
    };
    let (svg_path, png_path) = (path(".svg"), path(".png"));
    let svg = SVGBackend::new(&svg_path, (w, h));
    paint(svg.into_drawing_area(), figure, 1.0)?;
    let (s, w, h) = (SUPERSAMPLE as usize, w as usize, h as usize);
    let mut fine = vec![0u8; 3 * w * s * h * s];
    let size = ((w * s) as u32, (h * s) as u32);
    let bitmap = BitMapBackend::with_buffer(&mut fine, size);
    paint(bitmap.into_drawing_area(), figure, s as f64)?;
    // Each image pixel is the mean of its s x s drawing pixels.
    let mut image = vec![0u8; 3 * w * h];
    for (i, value) in image.iter_mut().enumerate() {
        let (c, x, y) = (i % 3, (i / 3) % w, i / (3 * w));
        let at = |d: usize| 3 * ((y * s + d / s) * w * s + x * s + d % s) + c;
        let sum: usize = (0..s * s).map(|d| usize::from(fine[at(d)])).sum();
        *value = ((sum + s * s / 2) / (s * s)) as u8;
    }
    let size = (w as u32, h as u32);
    let mut png = BitMapBackend::new(&png_path, size);
    png.blit_bitmap((0, 0), size, &image)?;
    Ok(png.present()?)
}

/// Draws `figure` on a white `area` at `k` drawing pixels per image pixel.
fn paint<DB: DrawingBackend>(area: DrawingArea<DB, Shift>, f: &impl Figure, k: f64) -> Drawn<DB> {
    area.fill(&WHITE)?;
    f.draw(&area, Px(k))?;
    area.present()
}

/// Draws `title` atop `area`, `shift` image pixels right of its middle; returns the rest.
fn titled<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    (title, size, shift): (&str, f64, f64),
    k: Px,
) -> Drawn<DB, DrawingArea<DB, Shift>> {
    let at = (
        area.dim_in_pixel().0 as i32 / 2 + k.i(shift),
        k.i(0.45 * size),
    );
    let style = k.font(size).pos(Pos::new(HPos::Center, VPos::Top));
    area.draw(&Text::new(title.to_string(), at, style))?;
    Ok(area.split_vertically(k.n(1.9 * size)).1)
}

/// A tick label: decimals without trailing zeros, or `m×10ⁿ` if very large or small.
fn tick(v: &f64) -> String {
    let trim = |s: String| {
        let t = s.trim_end_matches('0').trim_end_matches('.');
        if t == "-0" { "0" } else { t }.to_string()
    };
    let a = v.abs();
    if a == 0.0 || (1e-3..1e5).contains(&a) {
        return trim(format!("{v:.6}"));
    }
    let e = a.log10().floor() as i32;
    const DIGITS: [char; 10] = ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'];
    let sup = |c: char| c.to_digit(10).map_or('⁻', |d| DIGITS[d as usize]);
    let exponent: String = e.to_string().chars().map(sup).collect();
    let mantissa = trim(format!("{:.3}", v / 10f64.powi(e)));
    format!("{mantissa}×10{exponent}")
}

/// `v`, or 0 if it is within round-off (1e-9 of the axis span) of 0.
fn snap_to_zero(v: f64, span: f64) -> f64 {
    if v.abs() <= 1e-9 * span {
        0.0
    } else {
        v
    }
}

/// The range of the finite `values`, or `(0, 1)` if there are none.
fn range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let extend = |(l, h): (f64, f64), v: f64| (l.min(v), h.max(v));
    let start = (f64::INFINITY, f64::NEG_INFINITY);
    let (lo, hi) = values.filter(|v| v.is_finite()).fold(start, extend);
    [(lo, hi), (0.0, 1.0)][usize::from(lo > hi)]
}

/// The range of `values` plus 5 % on each side (of `|value|`, or 1, if all equal).
fn padded(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = range(values);
    let span = if hi > lo { hi - lo } else { lo.abs() };
    let span = if span > 0.0 { span } else { 1.0 };
    (lo - 0.05 * span, hi + 0.05 * span)
}

/// A chart builder with margins `[left, right, others]` and label areas
/// `[bottom, left]` (in image pixels).
fn builder<'a, 'b, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    margins: [f64; 3],
    areas: [f64; 2],
    k: Px,
) -> ChartBuilder<'a, 'b, DB> {
    let mut builder = ChartBuilder::on(area);
    let [l, r, m] = margins.map(|v| k.n(v));
    builder.margin(m).margin_left(l).margin_right(r);
    let [bottom, left] = areas.map(|v| k.n(v));
    builder.x_label_area_size(bottom).y_label_area_size(left);
    builder
}

type Chart<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// The tick-label formatters of a chart's two axes: [`tick`], with ticks at
/// round-off distance from zero (`-5.6e-17` for 0) labelled 0.
struct TickLabels {
    x: Box<dyn Fn(&f64) -> String>,
    y: Box<dyn Fn(&f64) -> String>,
}

fn tick_labels<DB: DrawingBackend>(chart: &Chart<'_, DB>) -> TickLabels {
    let span = |r: std::ops::Range<f64>| (r.end - r.start).abs();
    let (x_span, y_span) = (span(chart.x_range()), span(chart.y_range()));
    TickLabels {
        x: Box::new(move |v| tick(&snap_to_zero(*v, x_span))),
        y: Box::new(move |v| tick(&snap_to_zero(*v, y_span))),
    }
}

/// Grid, ticks, tick labels and axis labels in the figures' style.
fn style_axes<'a, 'b, DB: DrawingBackend>(
    chart: &'b mut Chart<'a, DB>,
    (x_desc, y_desc): (&str, &str),
    (nx, ny): (usize, usize),
    ticks: &'b TickLabels,
    k: Px,
) -> MeshStyle<'a, 'b, RangedCoordf64, RangedCoordf64, DB> {
    let mut mesh = chart.configure_mesh();
    mesh.x_labels(nx).y_labels(ny).max_light_lines(0);
    mesh.bold_line_style(k.line(GRID, 1.0));
    mesh.axis_style(k.line(AXIS, 1.0));
    mesh.label_style(k.font(TICK_PX));
    mesh.axis_desc_style(k.font(LABEL_PX));
    mesh.set_all_tick_mark_size(k.n(5.0));
    mesh.x_label_formatter(&*ticks.x)
        .y_label_formatter(&*ticks.y);
    mesh.x_desc(x_desc).y_desc(y_desc);
    mesh
}

/// A frame around the plotting area: plotters draws only the left and bottom axes.
fn frame<DB: DrawingBackend>(chart: &Chart<'_, DB>, k: Px) -> Drawn<DB> {
    let plot = chart.plotting_area().strip_coord_spec();
    let (w, h) = plot.dim_in_pixel();
    let corners = [(0, 0), (w as i32 - 1, h as i32 - 1)];
    plot.draw(&Rectangle::new(corners, k.line(AXIS, 1.0)))
}

/// How a legend entry shows its colour.
#[derive(Clone, Copy)]
enum Sample {
    Square,
    Dot,
    Line(LineStyle),
}

/// The dash and gap lengths of a dashed or dotted line (drawing pixels).
fn dashes(style: LineStyle, k: Px) -> Option<(u32, u32)> {
    match style {
        LineStyle::Dashed => Some((k.n(9.0), k.n(5.0))),
        LineStyle::Dotted => Some((k.n(2.0), k.n(4.0))),
        _ => None,
    }
}

/// Draws legend entries (a colour sample, then the text) in rows centred in
/// a band atop `area`; returns the rest of it, so that no data goes under
/// the legend.
fn legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[(&str, RGBColor, Sample)],
    k: Px,
) -> Drawn<DB, DrawingArea<DB, Shift>> {
    let (r, font, row) = (k.i(6.0), k.font(TICK_PX), k.i(24.0));
    let (sample, spacing) = (k.i(34.0), k.i(28.0));
    let width = area.dim_in_pixel().0 as i32 - 2 * spacing;
    let used = |row: &Vec<(usize, i32)>| row.iter().map(|e| e.1 + spacing).sum::<i32>();
    let mut rows: Vec<Vec<(usize, i32)>> = Vec::new();
    for (i, (label, _, _)) in entries.iter().enumerate() {
        let w = sample + k.i(8.0) + area.estimate_text_size(label, &font)?.0 as i32;
        match rows.last_mut() {
            Some(row) if used(row) + w <= width => row.push((i, w)),
            _ => rows.push(vec![(i, w)]),
        }
    }
    for (j, entries_of_row) in rows.iter().enumerate() {
        let total = used(entries_of_row) - spacing;
        let (mut x, y) = (width / 2 + spacing - total / 2, row / 2 + j as i32 * row);
        for &(i, w) in entries_of_row {
            let (label, color, how) = entries[i];
            let (line, edge) = (k.line(color, 2.0), k.line(BLACK, 1.0));
            let centre = (x + sample / 2, y);
            let corners = [(centre.0 - r, y - r), (centre.0 + r, y + r)];
            match how {
                Sample::Square => [color.filled(), edge]
                    .into_iter()
                    .try_for_each(|s| area.draw(&Rectangle::new(corners, s)))?,
                Sample::Dot => [color.filled(), edge]
                    .into_iter()
                    .try_for_each(|s| area.draw(&Circle::new(centre, r, s)))?,
                Sample::Line(style) => {
                    let path = vec![(x, y), (x + sample, y)];
                    match dashes(style, k) {
                        Some((d, g)) => area.draw(&DashedPathElement::new(path, d, g, line))?,
                        None => area.draw(&PathElement::new(path, line))?,
                    }
                    if style == LineStyle::LineAndMarkers {
                        area.draw(&Circle::new(centre, k.i(4.0), line))?;
                    }
                }
            }
            let style = font.clone().pos(Pos::new(HPos::Left, VPos::Center));
            let at = (x + sample + k.i(8.0), y);
            area.draw(&Text::new(label.to_string(), at, style))?;
            x += w + spacing;
        }
    }
    Ok(area.split_vertically((rows.len() as i32 * row) as u32).1)
}

/// How a series is drawn (its colour is that of its place in [`PALETTE`]);
/// `LineAndMarkers` is solid with a circle at each point.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum LineStyle {
    #[default]
    Solid,
    Dashed,
    Dotted,
    LineAndMarkers,
}

/// One curve of a [`LineChart`].
#[derive(Debug, Clone, Default)]
pub struct Series<'a> {
    /// Legend text; series with an empty name get no legend entry.
    pub name: &'a str,
    /// The points `(x, y)`, drawn in order; non-finite points are left out.
    pub data: Vec<(f64, f64)>,
    /// How the line is drawn.
    pub style: LineStyle,
}

impl<'a> Series<'a> {
    /// A series named `name` (empty: no legend entry).
    pub fn new(name: &'a str, data: Vec<(f64, f64)>, style: LineStyle) -> Self {
        Series { name, data, style }
    }
}

/// A chart of curves y(x) with a legend, 900 x 560 pixels, for
/// [`line_chart`]; the axes span the data plus 5 %.
#[derive(Debug, Clone, Default)]
pub struct LineChart<'a> {
    /// Title, x-axis label and y-axis label (with units, e.g. "time (ms)").
    pub labels: [&'a str; 3],
    /// The curves; colours are assigned in this order.
    pub series: Vec<Series<'a>>,
}

/// Draws a [`LineChart`] into `<stem>.svg` and `<stem>.png`.
pub fn line_chart(stem: &Path, chart: &LineChart) -> PlotResult {
    render(stem, chart)
}

impl<'a> Figure for LineChart<'a> {
    fn size(&self) -> (u32, u32) {
        (900, 560)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>, k: Px) -> Drawn<DB> {
        let color = |i: usize| PALETTE[i % PALETTE.len()];
        let entry = |(i, s): (usize, &Series<'a>)| (s.name, color(i), Sample::Line(s.style));
        let mut entries: Vec<_> = self.series.iter().enumerate().map(entry).collect();
        entries.retain(|e| !e.0.is_empty());
        let [title, x_label, y_label] = self.labels;
        let area = legend(&titled(root, (title, TITLE_PX, 0.0), k)?, &entries, k)?;
        let points = || self.series.iter().flat_map(|s| s.data.iter());
        let x = padded(points().map(|p| p.0));
        let y = padded(points().map(|p| p.1));
        let mut chart = builder(&area, [10.0, 20.0, 8.0], [52.0, 72.0], k);
        let mut chart = chart.build_cartesian_2d(x.0..x.1, y.0..y.1)?;
        let plot_h = chart.plotting_area().dim_in_pixel().1 as f64 / k.0;
        let labels = (10, (plot_h / 55.0).clamp(3.0, 10.0) as usize);
        let ticks = tick_labels(&chart);
        style_axes(&mut chart, (x_label, y_label), labels, &ticks, k).draw()?;
        for (i, series) in self.series.iter().enumerate() {
            let line = k.line(color(i), 2.0);
            let points = series.data.iter().copied();
            let points = points.filter(|p| p.0.is_finite() && p.1.is_finite());
            let marker = k.n(4.0) * u32::from(series.style == LineStyle::LineAndMarkers);
            match dashes(series.style, k) {
                Some((d, g)) => chart.draw_series(DashedLineSeries::new(points, d, g, line))?,
                None => chart.draw_series(LineSeries::new(points, line).point_size(marker))?,
            };
        }
        frame(&chart, k)
    }
}

/// A time × contact-pair map of statuses, 900 x 480 pixels, for [`status_map`]:
/// step `k` covers the time from `times[k - 1]` (`start_time` for the first)
/// to `times[k]`; pair `j` is a cell at height `j` coloured by `status[k][j]`.
#[derive(Debug, Clone, Default)]
pub struct StatusMap<'a> {
    /// Title, x-axis label (e.g. "time (ms)") and y-axis label.
    pub labels: [&'a str; 3],
    /// Time at the start of the first step (in the unit of `times`).
    pub start_time: f64,
    /// Time at the end of each step, increasing.
    pub times: &'a [f64],
    /// `status[k][j]`: pair `j` at the end of step `k`.
    pub status: &'a [Vec<PairStatus>],
}

/// Draws a [`StatusMap`] into `<stem>.svg` and `<stem>.png`.
pub fn status_map(stem: &Path, map: &StatusMap) -> PlotResult {
    let (times, rows) = (map.times.len(), map.status.len());
    if times != rows {
        return Err(format!("plot: {times} times but {rows} status rows").into());
    }
    let times = map.times.iter().copied();
    let previous = [map.start_time].into_iter().chain(times);
    let wrong = |&(p, &t): &(f64, &f64)| !(t.is_finite() && t >= p);
    if let Some((previous, t)) = previous.zip(map.times).find(wrong) {
        return Err(format!("plot: status-map time {t} does not follow {previous}").into());
    }
    render(stem, map)
}

impl Figure for StatusMap<'_> {
    fn size(&self) -> (u32, u32) {
        (900, 480)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>, k: Px) -> Drawn<DB> {
        let pairs = self.status.iter().map(Vec::len).max().unwrap_or(0);
        let (start, times) = (self.start_time, self.times);
        let last = times.last().copied().filter(|&t| t > start);
        let end = last.unwrap_or(start + 1.0);
        let [title, x_label, y_label] = self.labels;
        let main = titled(root, (title, TITLE_PX, 0.0), k)?;
        let main = legend(&main, &status_legend(Sample::Square), k)?;
        let rows = -0.5..pairs.max(1) as f64 - 0.5;
        let mut chart = builder(&main, [10.0, 16.0, 8.0], [52.0, 64.0], k);
        let mut chart = chart.build_cartesian_2d(start..end, rows)?;

        // One rectangle per run of equal statuses of a pair.
        let mut cells = Vec::new();
        let from = |s: usize| if s == 0 { start } else { times[s - 1] };
        for j in 0..pairs {
            let column: Vec<_> = self.status.iter().map(|r| r.get(j)).enumerate().collect();
            for run in column.chunk_by(|a, b| a.1 == b.1) {
                if let ((s, Some(status)), (last, _)) = (run[0], run[run.len() - 1]) {
                    let corners = [(from(s), j as f64 - 0.5), (times[last], j as f64 + 0.5)];
                    cells.push(Rectangle::new(corners, status_style(*status).0.filled()));
                }
            }
        }
        chart.draw_series(cells)?;
        // Thin white lines between the rows.
        let separator = |y| PathElement::new(vec![(start, y), (end, y)], k.line(WHITE, 1.0));
        chart.draw_series((1..pairs).map(|j| separator(j as f64 - 0.5)))?;
        // Whole pair numbers only.
        let integer = |v: &f64| format!("{v:.0}").repeat(usize::from(v.fract() == 0.0));
        let labels = (10, pairs.max(1));
        let ticks = tick_labels(&chart);
        let mut mesh = style_axes(&mut chart, (x_label, y_label), labels, &ticks, k);
        mesh.disable_mesh().y_label_formatter(&integer).draw()?;
        frame(&chart, k)
    }
}

/// A contact node drawn as a dot in its status colour ([`status_style`])
/// with a black outline, and its label (if any) above it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NodeMark {
    /// Position (deformed), in the mesh's units.
    pub at: [f64; 2],
    /// The status that colours the dot.
    pub status: PairStatus,
    /// Text above the dot on a white ground, e.g. "A"; empty: none.
    pub label: &'static str,
}

impl NodeMark {
    /// An unlabelled node coloured by `status`.
    pub fn status(at: [f64; 2], status: PairStatus) -> Self {
        let label = "";
        NodeMark { at, status, label }
    }
}

/// One panel of a [`MeshFigure`].
#[derive(Debug, Clone, Default)]
pub struct MeshPanel {
    /// Title above the panel, e.g. "t = 0.05 s".
    pub title: String,
    /// The (deformed) elements, each by its four corners in order.
    pub elements: Vec<[[f64; 2]; 4]>,
    /// One value per element to colour it by (empty: plain fill; NaN: grey).
    pub field: Vec<f64>,
    /// Highlighted nodes, drawn on top.
    pub nodes: Vec<NodeMark>,
    /// A rigid floor `y = level` (a thick line, hatched below) if any.
    pub floor: Option<f64>,
}

/// Meshes at true scale (a metre as long in x as in y) in panels, 1200
/// pixels wide, for [`mesh_panels`]: one colour bar (one range) serves all
/// panels, and if there are nodes, the status legend is under the panels.
#[derive(Debug, Clone, Default)]
pub struct MeshFigure<'a> {
    /// Title, x-axis label (bottom row), y-axis label (first column) and
    /// colour-bar label, with units, e.g. "x (m)".
    pub labels: [&'a str; 4],
    /// The panels, laid out row by row.
    pub panels: Vec<MeshPanel>,
    /// Panels per row (0: all in one row).
    pub columns: usize,
}

/// Draws a [`MeshFigure`] into `<stem>.svg` and `<stem>.png`.
pub fn mesh_panels(stem: &Path, figure: &MeshFigure) -> PlotResult {
    if figure.panels.is_empty() {
        return Err("plot: a mesh figure needs a panel".into());
    }
    for (i, p) in figure.panels.iter().enumerate() {
        let (f, e) = (p.field.len(), p.elements.len());
        if f != 0 && f != e {
            return Err(format!("plot: panel {i} has {f} field values for {e} elements").into());
        }
    }
    render(stem, figure)
}

/// Image pixels: width, panel margins and label areas, colour-bar strip, legend row.
const WIDTH: f64 = 1200.0;
const PANEL_MARGINS: [f64; 3] = [8.0, 22.0, 8.0];
const PANEL_AREAS: [f64; 2] = [52.0, 66.0];
const STRIP: f64 = 120.0;
const LEGEND_ROW: f64 = 36.0;

/// The region `[x0, x1, y0, y1]` every panel shows, field range, columns, rows, height.
type Layout = ([f64; 4], Option<(f64, f64)>, usize, usize, u32);

impl MeshFigure<'_> {
    fn has_nodes(&self) -> bool {
        self.panels.iter().any(|p| !p.nodes.is_empty())
    }

    fn layout(&self) -> Layout {
        // The panels' elements, nodes and floors, padded by 6 % of the larger side.
        let panels = &self.panels;
        let corners = panels.iter().flat_map(|p| p.elements.iter().flatten());
        let nodes = panels.iter().flat_map(|p| p.nodes.iter().map(|n| &n.at));
        let points = || corners.clone().chain(nodes.clone());
        let (x0, x1) = range(points().map(|p| p[0]));
        let floors = panels.iter().filter_map(|p| p.floor);
        let (y0, y1) = range(points().map(|p| p[1]).chain(floors));
        let pad = 0.06 * (x1 - x0).max(y1 - y0).max(f64::MIN_POSITIVE);
        let b = [x0 - pad, x1 + pad, y0 - pad, y1 + pad];
        let field = panels.iter().any(|p| !p.field.is_empty()).then(|| {
            let (lo, hi) = range(panels.iter().flat_map(|p| p.field.iter().copied()));
            [padded([lo].into_iter()), (lo, hi)][usize::from(hi > lo)]
        });
        let (n, c) = (panels.len(), self.columns);
        let columns = [c.min(n), n][usize::from(c == 0)];
        let rows = n.div_ceil(columns);
        // As tall as the tallest panel at the scale that fits the widest.
        let strip = STRIP * f64::from(u8::from(field.is_some()));
        let [left, right, others] = PANEL_MARGINS;
        let plot_w = (WIDTH - strip) / columns as f64 - PANEL_AREAS[1] - left - right;
        let plot_h = (plot_w / (b[1] - b[0]) * (b[3] - b[2])).clamp(100.0, 900.0);
        let cell_h = 1.9 * LABEL_PX + 2.0 * others + PANEL_AREAS[0] + plot_h;
        let legend = LEGEND_ROW * f64::from(u8::from(self.has_nodes()));
        let height = (1.9 * TITLE_PX + rows as f64 * cell_h + legend).round() as u32;
        (b, field, columns, rows, height)
    }
}

impl Figure for MeshFigure<'_> {
    fn size(&self) -> (u32, u32) {
        (WIDTH as u32, self.layout().4)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>, k: Px) -> Drawn<DB> {
        let (b, field, columns, rows, _) = self.layout();
        let [title, x_label, y_label, field_label] = self.labels;
        let area = titled(root, (title, TITLE_PX, 0.0), k)?;
        let (w, h) = area.dim_in_pixel();
        let (main, legend_area) =
            area.split_vertically(h - k.n(LEGEND_ROW) * u32::from(self.has_nodes()));
        let (grid, strip) = main.split_horizontally(w - k.n(STRIP) * u32::from(field.is_some()));

        // Each panel's chart, built once with a dummy range to measure its
        // plotting area; then the scale (pixels per metre) that fits. The
        // panel titles are centred over the plotting areas.
        let shift = 0.5 * (PANEL_AREAS[1] + PANEL_MARGINS[0] - PANEL_MARGINS[1]);
        let mut bodies = Vec::new();
        for (cell, panel) in grid.split_evenly((rows, columns)).iter().zip(&self.panels) {
            let body = titled(cell, (&panel.title, LABEL_PX, shift), k)?;
            let mut chart = builder(&body, PANEL_MARGINS, PANEL_AREAS, k);
            let chart = chart.build_cartesian_2d(0.0..1.0, 0.0..1.0)?;
            let (pw, ph) = chart.plotting_area().dim_in_pixel();
            bodies.push((body, (f64::from(pw.max(2) - 1), f64::from(ph.max(2) - 1))));
        }
        let fit = |(_, s): &(_, (f64, f64))| (s.0 / (b[1] - b[0])).min(s.1 / (b[3] - b[2]));
        let scale = bodies.iter().map(fit).fold(f64::INFINITY, f64::min);

        let mut plot_rows = (i32::MAX, 0);
        for (i, (&(ref body, (pw, ph)), panel)) in bodies.iter().zip(&self.panels).enumerate() {
            let pixel = k.0 / scale;
            let span = |c: f64, p: f64| (c - 0.5 * p / scale)..(c + 0.5 * p / scale);
            let (x, y) = (span(0.5 * (b[0] + b[1]), pw), span(0.5 * (b[2] + b[3]), ph));
            let mut chart = builder(body, PANEL_MARGINS, PANEL_AREAS, k);
            let mut chart = chart.build_cartesian_2d(x.clone(), y.clone())?;
            let x_desc = [x_label, ""][usize::from(i + columns < self.panels.len())];
            let y_desc = [y_label, ""][usize::from(i % columns != 0)];
            let labels = (pw / (40.0 * k.0), (ph / (45.0 * k.0)).clamp(3.0, 8.0));
            let labels = (labels.0 as usize, labels.1 as usize);
            let ticks = tick_labels(&chart);
            style_axes(&mut chart, (x_desc, y_desc), labels, &ticks, k).draw()?;

            // The floor's hatching (45 degrees, below), which the body
            // covers, then the body, then the floor line, then the nodes.
            if let Some(level) = panel.floor {
                let length = (12.0 * pixel / 2f64.sqrt()).min(level - y.start);
                let count = ((x.end - x.start - length) / (8.0 * pixel)) as usize;
                let hatch = (0..=count).map(|j| {
                    let from = x.start + length + j as f64 * 8.0 * pixel;
                    let to = (from - length, level - length);
                    PathElement::new(vec![(from, level), to], k.line(RGBColor(90, 90, 90), 1.0))
                });
                chart.draw_series(hatch)?;
            }
            let viridis = ViridisRGB::get_color_normalized::<f64>;
            let fill = |e: usize| match (field, panel.field.get(e)) {
                (Some((lo, hi)), Some(&v)) if v.is_finite() => viridis(v, lo, hi),
                (Some(_), Some(_)) => RGBColor(160, 160, 160),
                _ => RGBColor(198, 219, 239),
            };
            let finite = |e: &&[[f64; 2]; 4]| e.iter().flatten().all(|v| v.is_finite());
            let outlines: Vec<Vec<(f64, f64)>> = (panel.elements.iter().filter(finite))
                .map(|e| e.iter().chain(&e[..1]).map(|p| (p[0], p[1])).collect())
                .collect();
            let polygon = |(e, o): (usize, &Vec<_>)| Polygon::new(o.clone(), fill(e).filled());
            chart.draw_series(outlines.iter().enumerate().map(polygon))?;
            let edge = k.line(RGBColor(30, 30, 30).mix(0.55), 1.0);
            chart.draw_series(outlines.iter().map(|o| PathElement::new(o.clone(), edge)))?;
            if let Some(level) = panel.floor {
                let line = vec![(x.start, level), (x.end, level)];
                chart.draw_series([PathElement::new(line, k.line(RGBColor(40, 40, 40), 3.0))])?;
            }
            let visible = |n: &&NodeMark| x.contains(&n.at[0]) && y.contains(&n.at[1]);
            for node in panel.nodes.iter().filter(visible) {
                let (at, r) = ((node.at[0], node.at[1]), k.n(5.0));
                let dot = Circle::new(at, r, status_style(node.status).0.filled());
                chart.draw_series([dot, Circle::new(at, r, k.line(BLACK, 1.0))])?;
                if !node.label.is_empty() {
                    // Above the node: below it the panel ends at the floor's hatching.
                    let style = k.font(TICK_PX).pos(Pos::new(HPos::Center, VPos::Bottom));
                    let w = k.i(4.5 * node.label.len() as f64 + 3.0);
                    let (h, r) = (k.i(TICK_PX + 2.0), r as i32);
                    let corners = [(-w, -r - 3 - h), (w, -r - 3)];
                    let fill = Rectangle::new(corners, WHITE.filled());
                    let edge = Rectangle::new(corners, k.line(BLACK, 1.0));
                    let text = Text::new(node.label, (0, -r - 3), style);
                    chart.draw_series([EmptyElement::at(at) + fill + edge + text])?;
                }
            }
            frame(&chart, k)?;
            let (_, rows) = chart.plotting_area().get_pixel_range();
            plot_rows = (plot_rows.0.min(rows.start), plot_rows.1.max(rows.end));
        }

        if let Some((lo, hi)) = field {
            // The colour bar spans the panels' plotting areas vertically;
            // its label reads upwards, right of the tick labels.
            let (_, strip_top) = strip.get_base_pixel();
            let (sw, sh) = strip.dim_in_pixel();
            let top = (plot_rows.0 - strip_top).max(0) as u32;
            let bottom = (sh as i32 - (plot_rows.1 - strip_top)).max(0) as u32;
            let right = (sw - k.n(96.0)) as f64 / k.0;
            let mut bar = builder(&strip, [12.0, right, 0.0], [0.0, 0.0], k);
            bar.margin_top(top).margin_bottom(bottom);
            bar.right_y_label_area_size(k.n(64.0));
            let mut bar = bar.build_cartesian_2d(0.0..1.0, lo..hi)?;
            let step = |s: usize| {
                let (a, b) = (s as f64 / 128.0, (s + 1) as f64 / 128.0);
                let corners = [(0.0, lo + a * (hi - lo)), (1.0, lo + b * (hi - lo))];
                Rectangle::new(corners, ViridisRGB::get_color((a + b) / 2.0).filled())
            };
            bar.draw_series((0..128).map(step))?;
            let ny = (bar.plotting_area().dim_in_pixel().1 as f64 / (45.0 * k.0)) as usize;
            let ticks = tick_labels(&bar);
            let mut mesh = style_axes(&mut bar, ("", ""), (2, ny.clamp(3, 8)), &ticks, k);
            mesh.disable_mesh().disable_x_axis().draw()?;
            frame(&bar, k)?;
            let style = k.font(LABEL_PX).transform(FontTransform::Rotate270);
            let style = style.pos(Pos::new(HPos::Center, VPos::Center));
            let middle = (top as i32 + sh as i32 - bottom as i32) / 2;
            let at = (sw as i32 - k.i(12.0), middle);
            strip.draw(&Text::new(field_label.to_string(), at, style))?;
        }
        if self.has_nodes() {
            let (under_grid, _) = legend_area.split_horizontally(grid.dim_in_pixel().0);
            let dots = status_legend(Sample::Dot);
            legend(&under_grid.margin(k.n(6.0), 0, 0, 0), &dots, k)?;
        }
        Ok(())
    }
}
