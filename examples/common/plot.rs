//! Figures for the examples: line charts, contact-status maps and deformed
//! meshes, each written both as an SVG file and as a PNG file.
//!
//! The drawing is done by [plotters](https://docs.rs/plotters) with its
//! pure-Rust backends, and all text uses the DejaVu Sans font embedded in
//! the example binaries (`DejaVuSans.ttf` beside this file, licence in
//! `DejaVuSans-LICENSE.txt`), so no system font or image library is needed.
//! The PNG files go through a small wrapper of the bitmap backend
//! (`plot/raster.rs`) that draws text with correct glyph spacing and lines
//! anti-aliased, which plotters 0.3.7 does not.
//!
//! `cargo run --release --example plot_gallery` draws one figure of each
//! kind from synthetic data into `out/plot_gallery/`.
//!
//! # Usage
//!
//! An example declares the shared module and calls one function per figure.
//! Every function takes a *stem*: a path without extension, to which `.svg`
//! and `.png` are appended. Missing parent directories are created.
//!
//! ```ignore
//! mod common;
//! use common::plot::{line_chart, LineChart, LineStyle, Series};
//! use std::path::Path;
//!
//! // Time in seconds, plotted in milliseconds.
//! let t: Vec<f64> = (0..=200).map(|k| k as f64 * 1e-4).collect();
//! let computed: Vec<(f64, f64)> = t.iter().map(|&t| (t * 1e3, (400.0 * t).sin())).collect();
//! let exact: Vec<(f64, f64)> = t.iter().map(|&t| (t * 1e3, (410.0 * t).sin())).collect();
//! line_chart(
//!     Path::new("out/my_example/displacement"), // writes displacement.svg and .png
//!     &LineChart {
//!         title: "Tip displacement",
//!         x_label: "time (ms)",
//!         y_label: "u (mm)",
//!         series: vec![
//!             Series::new("computed", computed),
//!             Series::new("exact", exact).with_style(LineStyle::Dashed),
//!         ],
//!         ..LineChart::default()
//!     },
//! )?;
//! ```
//!
//! The three figure types are
//!
//! * [`line_chart`]: curves y(x) with a legend, linear or logarithmic axes
//!   ([`LineChart`], [`Series`], [`LineStyle`], [`LegendPos`], [`Scale`]);
//! * [`status_map`]: a time × contact-pair map of open / stick / slip
//!   ([`StatusMap`], [`CellStatus`]);
//! * [`mesh_panels`]: deformed quadrilateral meshes side by side, drawn to
//!   scale (one metre is as long in x as in y), optionally coloured by an
//!   element field with a colour bar, with rigid walls and marked nodes
//!   ([`MeshFigure`], [`MeshPanel`], [`Wall`], [`NodeMark`]).
//!
//! # Conventions
//!
//! * Units are the caller's business: put them in the axis labels, and scale
//!   the data first if needed (plot time in ms rather than s). Tick labels
//!   are formatted compactly all the same: values of order 1e-5 come out as
//!   `2×10⁻⁵`, with one exponent per axis.
//! * Colours come from [`PALETTE`] (Okabe–Ito, readable with the common
//!   colour-vision deficiencies); fields use [`viridis`]; contact statuses
//!   always have the colours of [`CellStatus::color`].
//! * Sizes are in pixels; the SVG has the same size as the PNG. Figures
//!   are drawn on white.
//! * Errors are returned, never panicked: invalid input (mismatched lengths,
//!   reversed ranges) gives a [`PlotError`], and file-system or drawing
//!   failures are passed on.

use std::error::Error;
use std::fmt;
use std::ops::Range;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use plotters::coord::ranged1d::{KeyPointHint, NoDefaultFormatting, ValueFormatter};
use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::{
    BitMapBackend, Cartesian2d, ChartBuilder, ChartContext, Circle, Color, DrawingArea,
    DrawingBackend, FontStyle, FontTransform, IntoDrawingArea, IntoFont, PathElement, Polygon,
    RGBColor, Ranged, Rectangle, SVGBackend, ShapeStyle, Text, TextStyle, WHITE,
};
use plotters::style::text_anchor::{HPos, Pos, VPos};

use raster::Smooth;

/// What every drawing function returns.
pub type PlotResult = Result<(), Box<dyn Error>>;

/// Invalid input to one of the drawing functions.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct PlotError(pub String);

impl fmt::Display for PlotError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "plot: {}", self.0)
    }
}

impl Error for PlotError {}

fn invalid(message: impl Into<String>) -> Box<dyn Error> {
    Box::new(PlotError(message.into()))
}

// ---------------------------------------------------------------------------
// Colours
// ---------------------------------------------------------------------------

/// A colour given by its red, green and blue components.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Rgb(pub u8, pub u8, pub u8);

impl Rgb {
    fn c(self) -> RGBColor {
        RGBColor(self.0, self.1, self.2)
    }
}

/// The Okabe–Ito palette, distinguishable with the common colour-vision
/// deficiencies, in the order series get their colours (yellow, the least
/// visible on white, last).
pub const PALETTE: [Rgb; 8] = [
    Rgb(0, 114, 178),   // blue
    Rgb(213, 94, 0),    // vermillion
    Rgb(0, 158, 115),   // bluish green
    Rgb(204, 121, 167), // reddish purple
    Rgb(230, 159, 0),   // orange
    Rgb(86, 180, 233),  // sky blue
    Rgb(0, 0, 0),       // black
    Rgb(240, 228, 66),  // yellow
];

/// The colour of series number `index` (cycles through [`PALETTE`]).
pub fn palette(index: usize) -> Rgb {
    PALETTE[index % PALETTE.len()]
}

/// The viridis colour map (perceptually uniform, colour-blind safe, readable
/// in grey scale) at `t` in [0, 1]; values outside are clamped, NaN gives
/// the low end.
pub fn viridis(t: f64) -> Rgb {
    // Nine samples of matplotlib's viridis at t = 0, 1/8, ..., 1.
    const STOPS: [(u8, u8, u8); 9] = [
        (68, 1, 84),
        (71, 45, 123),
        (59, 82, 139),
        (44, 114, 142),
        (33, 145, 140),
        (40, 174, 128),
        (94, 201, 98),
        (173, 220, 48),
        (253, 231, 37),
    ];
    let t = if t.is_nan() { 0.0 } else { t.clamp(0.0, 1.0) };
    let u = t * (STOPS.len() - 1) as f64;
    let i = (u.floor() as usize).min(STOPS.len() - 2);
    let f = u - i as f64;
    let lerp = |a: u8, b: u8| (a as f64 + f * (b as f64 - a as f64)).round() as u8;
    let (a, b) = (STOPS[i], STOPS[i + 1]);
    Rgb(lerp(a.0, b.0), lerp(a.1, b.1), lerp(a.2, b.2))
}

const TEXT_COLOR: RGBColor = RGBColor(20, 20, 20);
const AXIS_COLOR: RGBColor = RGBColor(60, 60, 60);
const GRID_COLOR: RGBColor = RGBColor(226, 226, 226);
const LEGEND_BORDER: RGBColor = RGBColor(170, 170, 170);

// ---------------------------------------------------------------------------
// Contact status
// ---------------------------------------------------------------------------

/// The state of one contact pair at the end of one time step.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum CellStatus {
    /// The gap is open: no contact force.
    Open,
    /// In contact, no relative tangential motion.
    Stick,
    /// In contact and sliding.
    Slip,
}

impl CellStatus {
    /// All statuses, in legend order.
    pub const ALL: [CellStatus; 3] = [CellStatus::Open, CellStatus::Stick, CellStatus::Slip];

    /// The colour used for this status in every figure: light grey, blue,
    /// vermillion.
    pub fn color(self) -> Rgb {
        match self {
            CellStatus::Open => Rgb(222, 222, 222),
            CellStatus::Stick => PALETTE[0],
            CellStatus::Slip => PALETTE[1],
        }
    }

    /// The legend text: "open", "stick" or "slip".
    pub fn label(self) -> &'static str {
        match self {
            CellStatus::Open => "open",
            CellStatus::Stick => "stick",
            CellStatus::Slip => "slip",
        }
    }
}

// ---------------------------------------------------------------------------
// Fonts and sizes
// ---------------------------------------------------------------------------

/// The font family name the embedded font is registered under.
const FAMILY: &str = "sans-serif";
static FONT_BYTES: &[u8] = include_bytes!("DejaVuSans.ttf");

const TITLE_PX: f64 = 22.0;
const PANEL_TITLE_PX: f64 = 17.0;
const LABEL_PX: f64 = 17.0;
const TICK_PX: f64 = 14.0;
const LEGEND_PX: f64 = 14.0;
const TICK_MARK: i32 = 5;

/// Registers the embedded font once; text cannot be drawn before.
fn ensure_font() -> Result<(), PlotError> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let ok = *REGISTERED.get_or_init(|| {
        plotters::style::register_font(FAMILY, FontStyle::Normal, FONT_BYTES).is_ok()
    });
    if ok {
        Ok(())
    } else {
        Err(PlotError("the embedded font could not be read".into()))
    }
}

fn text_style(px: f64) -> TextStyle<'static> {
    (FAMILY, px).into_font().color(&TEXT_COLOR)
}

/// Width and height in pixels of `text` at `px` (an estimate if the font
/// fails, which cannot happen once [`ensure_font`] succeeded).
fn text_size(text: &str, px: f64) -> (u32, u32) {
    (FAMILY, px)
        .into_font()
        .box_size(text)
        .unwrap_or(((text.chars().count() as f64 * px * 0.6) as u32, px as u32))
}

fn text_width(text: &str, px: f64) -> u32 {
    text_size(text, px).0
}

// ---------------------------------------------------------------------------
// Ticks
// ---------------------------------------------------------------------------

/// How an axis maps values to the screen.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Scale {
    /// Uniform.
    #[default]
    Linear,
    /// Logarithmic (base 10); values that are not positive are left out.
    Log,
}

/// As many "nice" tick values (multiples of 1, 2, 2.5 or 5 times a power
/// of ten) inside `[lo, hi]` as fit in `max_ticks`. Empty if the range is
/// empty or not finite.
pub fn nice_ticks(lo: f64, hi: f64, max_ticks: usize) -> Vec<f64> {
    linear_ticks(lo, hi, max_ticks, false).0
}

/// Nice ticks inside `[lo, hi]` with their labels, formatted as on the
/// figures: one exponent for the whole axis when the values are very large
/// or very small, otherwise plain decimals with as few digits as the step
/// needs.
pub fn tick_labels(lo: f64, hi: f64, max_ticks: usize) -> Vec<(f64, String)> {
    let (ticks, step) = linear_ticks(lo, hi, max_ticks, false);
    let format = TickFormat::new(lo, hi, step);
    ticks.into_iter().map(|v| (v, format.format(v))).collect()
}

/// How many multiples of `step` lie in `[lo, hi]`.
fn tick_count(lo: f64, hi: f64, step: f64) -> f64 {
    (hi / step + 1e-9).floor() - (lo / step - 1e-9).ceil() + 1.0
}

/// The smallest nice step (1, 2, 2.5 or 5 times a power of ten; 1, 2 or 5
/// and at least 1 for `integer`) that puts at most `max_ticks` ticks in
/// `[lo, hi]`.
fn nice_step(lo: f64, hi: f64, max_ticks: usize, integer: bool) -> f64 {
    let span = hi - lo;
    let raw = span / max_ticks.max(1) as f64;
    if !(raw.is_finite() && raw > 0.0) {
        return 1.0;
    }
    let mantissas: &[f64] = if integer {
        &[1.0, 2.0, 5.0]
    } else {
        &[1.0, 2.0, 2.5, 5.0]
    };
    let e0 = raw.log10().floor() as i32 - 1;
    for e in e0..e0 + 4 {
        for &m in mantissas {
            let step = m * 10f64.powi(e);
            if integer && step < 1.0 {
                continue;
            }
            if tick_count(lo, hi, step) <= max_ticks as f64 {
                return step;
            }
        }
    }
    10f64.powi(e0 + 4)
}

/// Ticks and their step.
fn linear_ticks(lo: f64, hi: f64, max_ticks: usize, integer: bool) -> (Vec<f64>, f64) {
    if max_ticks == 0 || !lo.is_finite() || !hi.is_finite() || hi <= lo {
        return (Vec::new(), 1.0);
    }
    let step = nice_step(lo, hi, max_ticks, integer);
    let first = (lo / step - 1e-9).ceil();
    let last = (hi / step + 1e-9).floor();
    let mut ticks = Vec::new();
    let mut k = first;
    while k <= last && ticks.len() < max_ticks {
        let v = k * step;
        ticks.push(if v.abs() < step * 1e-9 { 0.0 } else { v });
        k += 1.0;
    }
    (ticks, step)
}

/// Decimals needed to write multiples of `step` exactly (at most 12).
fn decimals_for(step: f64) -> usize {
    (0..12)
        .find(|&d| {
            let s = step * 10f64.powi(d as i32);
            (s - s.round()).abs() <= 1e-6 * s.max(1.0)
        })
        .unwrap_or(12)
}

fn superscript(exponent: i32) -> String {
    exponent
        .to_string()
        .chars()
        .map(|c| match c {
            '-' => '⁻',
            '0' => '⁰',
            '1' => '¹',
            '2' => '²',
            '3' => '³',
            '4' => '⁴',
            '5' => '⁵',
            '6' => '⁶',
            '7' => '⁷',
            '8' => '⁸',
            _ => '⁹',
        })
        .collect()
}

/// Writes `value` with `decimals` decimals, without a minus sign on zero.
fn fixed(value: f64, decimals: usize) -> String {
    let s = format!("{value:.decimals$}");
    if s.starts_with('-') && s[1..].chars().all(|c| c == '0' || c == '.') {
        s[1..].to_string()
    } else {
        s
    }
}

/// The tick-label format of one linear axis.
#[derive(Debug, Clone, Copy)]
struct TickFormat {
    decimals: usize,
    /// `Some(e)`: labels are written as mantissa×10^e.
    exponent: Option<i32>,
}

impl TickFormat {
    fn new(lo: f64, hi: f64, step: f64) -> Self {
        let magnitude = lo.abs().max(hi.abs());
        if !(magnitude > 0.0 && magnitude.is_finite() && step > 0.0 && step.is_finite()) {
            return TickFormat {
                decimals: 0,
                exponent: None,
            };
        }
        let e = magnitude.log10().floor() as i32;
        if !(-3..5).contains(&e) {
            TickFormat {
                decimals: decimals_for(step / 10f64.powi(e)),
                exponent: Some(e),
            }
        } else {
            TickFormat {
                decimals: decimals_for(step),
                exponent: None,
            }
        }
    }

    fn format(&self, value: f64) -> String {
        match self.exponent {
            Some(_) if value == 0.0 => "0".to_string(),
            None => fixed(value, self.decimals),
            Some(e) => {
                let mantissa = fixed(value / 10f64.powi(e), self.decimals);
                format!("{mantissa}×10{}", superscript(e))
            }
        }
    }
}

/// Ticks of a logarithmic axis: whole decades if there are at least three,
/// else 1, 2, 5 times powers of ten if they fit, else linear ticks.
fn log_ticks(lo: f64, hi: f64, max_ticks: usize) -> Vec<f64> {
    if !(lo > 0.0 && hi > lo && hi.is_finite()) || max_ticks == 0 {
        return Vec::new();
    }
    let k0 = (lo.log10() - 1e-9).ceil() as i32;
    let k1 = (hi.log10() + 1e-9).floor() as i32;
    let decades: Vec<f64> = (k0..=k1).map(|k| 10f64.powi(k)).collect();
    if decades.len() >= 3 {
        let every = decades.len().div_ceil(max_ticks).max(1);
        return decades.into_iter().step_by(every).collect();
    }
    let one_two_five: Vec<f64> = (k0 - 1..=k1)
        .flat_map(|k| [1.0, 2.0, 5.0].map(|m| m * 10f64.powi(k)))
        .filter(|&v| v >= lo * (1.0 - 1e-9) && v <= hi * (1.0 + 1e-9))
        .collect();
    if one_two_five.len() >= 2 && one_two_five.len() <= max_ticks {
        one_two_five
    } else if decades.len() == 2 {
        decades
    } else {
        nice_ticks(lo, hi, max_ticks)
    }
}

/// Whether `value` is a power of ten.
fn is_decade(value: f64) -> bool {
    value > 0.0 && {
        let e = value.log10().round() as i32;
        (value / 10f64.powi(e) - 1.0).abs() < 1e-9
    }
}

/// How the ticks of a logarithmic axis are written (one way per axis).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum LogLabels {
    /// Whole decades only: 10ⁿ.
    Decades,
    /// Plain decimals (all ticks between 0.001 and 10⁴).
    Plain,
    /// m×10ⁿ.
    Scientific,
}

impl LogLabels {
    fn for_ticks(ticks: &[f64]) -> Self {
        if ticks.iter().all(|&t| is_decade(t)) {
            LogLabels::Decades
        } else if ticks.iter().all(|t| (1e-3..1e4).contains(t)) {
            LogLabels::Plain
        } else {
            LogLabels::Scientific
        }
    }
}

/// The label of a tick on a logarithmic axis.
fn log_label(value: f64, style: LogLabels) -> String {
    if !(value > 0.0 && value.is_finite()) {
        return format!("{value}");
    }
    let e = value.log10().floor() as i32;
    let e = if is_decade(value) {
        value.log10().round() as i32
    } else {
        e
    };
    match style {
        LogLabels::Decades if is_decade(value) => format!("10{}", superscript(e)),
        LogLabels::Plain => fixed(value, decimals_for(value)),
        _ => {
            let m = value / 10f64.powi(e);
            format!("{}×10{}", fixed(m, decimals_for(m)), superscript(e))
        }
    }
}

/// One axis of a chart: a value range, its scale, and the number of labels
/// wanted; implements plotters' [`Ranged`] so that plotters draws our ticks
/// with our labels.
#[derive(Debug, Clone)]
struct Axis {
    lo: f64,
    hi: f64,
    log: bool,
    /// Ticks on whole numbers only (pair indices).
    integer: bool,
    /// Maximum number of labelled ticks.
    labels: usize,
}

impl Axis {
    fn new((lo, hi): (f64, f64), scale: Scale, labels: usize) -> Self {
        Axis {
            lo,
            hi,
            log: scale == Scale::Log,
            integer: false,
            labels,
        }
    }

    fn fwd(&self, v: f64) -> f64 {
        if self.log {
            v.log10()
        } else {
            v
        }
    }

    fn inv(&self, u: f64) -> f64 {
        if self.log {
            10f64.powf(u)
        } else {
            u
        }
    }

    /// Position of `v` in the range, 0 at `lo` and 1 at `hi`.
    fn unit(&self, v: f64) -> f64 {
        let (a, b) = (self.fwd(self.lo), self.fwd(self.hi));
        (self.fwd(v) - a) / (b - a)
    }

    fn ticks(&self, max: usize) -> Vec<f64> {
        if self.log {
            log_ticks(self.lo, self.hi, max)
        } else {
            linear_ticks(self.lo, self.hi, max, self.integer).0
        }
    }

    fn label(&self, v: f64) -> String {
        if self.log {
            log_label(v, LogLabels::for_ticks(&self.ticks(self.labels)))
        } else {
            let (_, step) = linear_ticks(self.lo, self.hi, self.labels, self.integer);
            TickFormat::new(self.lo, self.hi, step).format(v)
        }
    }

    /// The labels of the ticks this axis will show.
    fn tick_label_texts(&self) -> Vec<String> {
        self.ticks(self.labels)
            .into_iter()
            .map(|v| self.label(v))
            .collect()
    }

    fn widest_label(&self) -> u32 {
        self.tick_label_texts()
            .iter()
            .map(|s| text_width(s, TICK_PX))
            .max()
            .unwrap_or(0)
    }
}

impl Ranged for Axis {
    type FormatOption = NoDefaultFormatting;
    type ValueType = f64;

    fn map(&self, value: &f64, limit: (i32, i32)) -> i32 {
        let p = limit.0 as f64 + self.unit(*value) * (limit.1 - limit.0) as f64;
        if p.is_finite() {
            p.clamp(-1e7, 1e7).round() as i32
        } else {
            limit.0
        }
    }

    fn key_points<H: KeyPointHint>(&self, hint: H) -> Vec<f64> {
        // Light (minor) grid lines are not drawn: only the labelled ticks.
        if hint.weight().allow_light_points() {
            return Vec::new();
        }
        self.ticks(hint.max_num_points())
    }

    fn range(&self) -> Range<f64> {
        self.lo..self.hi
    }
}

impl ValueFormatter<f64> for Axis {
    fn format_ext(&self, value: &f64) -> String {
        self.label(*value)
    }
}

/// The largest number of x ticks (at most `start`) whose labels fit side by
/// side in `width` pixels.
fn fit_x_labels(axis: &Axis, width: u32, start: usize) -> usize {
    let mut n = start.max(2);
    loop {
        let probe = Axis {
            labels: n,
            ..axis.clone()
        };
        let ticks = probe.ticks(n).len().max(1) as u32;
        let widest = probe.widest_label();
        if n <= 2 || ticks * (widest + 24) <= width {
            return n;
        }
        n -= 1;
    }
}

// ---------------------------------------------------------------------------
// Ranges and clipping
// ---------------------------------------------------------------------------

/// `[lo, hi]` padded by 5 % of its length, or widened around a constant.
fn pad_range(lo: f64, hi: f64) -> (f64, f64) {
    let span = hi - lo;
    let magnitude = lo.abs().max(hi.abs());
    if span <= 1e-12 * magnitude || span <= f64::MIN_POSITIVE {
        let half = if magnitude > 0.0 {
            0.1 * magnitude
        } else {
            1.0
        };
        (lo - half, hi + half)
    } else {
        (lo - 0.05 * span, hi + 0.05 * span)
    }
}

/// The padded range of the finite values (positive ones on a log scale).
fn auto_range(values: impl Iterator<Item = f64>, scale: Scale) -> (f64, f64) {
    let log = scale == Scale::Log;
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.filter(|v| v.is_finite() && (!log || *v > 0.0)) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    match (lo <= hi, log) {
        (false, false) => (0.0, 1.0),
        (false, true) => (1.0, 10.0),
        (true, false) => pad_range(lo, hi),
        (true, true) => {
            let (a, b) = (lo.log10(), hi.log10());
            let (a, b) = if b - a < 1e-9 {
                (a - 0.5, b + 0.5)
            } else {
                (a - 0.05 * (b - a), b + 0.05 * (b - a))
            };
            (10f64.powf(a), 10f64.powf(b))
        }
    }
}

/// Checks a range given by the caller.
fn explicit_range(
    (lo, hi): (f64, f64),
    scale: Scale,
    what: &str,
) -> Result<(f64, f64), Box<dyn Error>> {
    if !(lo.is_finite() && hi.is_finite()) || lo > hi {
        return Err(invalid(format!(
            "{what} = ({lo}, {hi}) is not a finite increasing range"
        )));
    }
    if scale == Scale::Log && lo <= 0.0 {
        return Err(invalid(format!(
            "{what} = ({lo}, {hi}) must be positive on a logarithmic axis"
        )));
    }
    if lo == hi {
        return Ok(if scale == Scale::Log {
            (lo / 3.0, hi * 3.0)
        } else {
            pad_range(lo, hi)
        });
    }
    Ok((lo, hi))
}

type Pt = (f64, f64);

/// The part of segment `p`-`q` inside the box `[x0, x1] × [y0, y1]`
/// (Liang–Barsky).
fn clip_segment(p: Pt, q: Pt, [x0, x1, y0, y1]: [f64; 4]) -> Option<(Pt, Pt)> {
    let (dx, dy) = (q.0 - p.0, q.1 - p.1);
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (pk, qk) in [
        (-dx, p.0 - x0),
        (dx, x1 - p.0),
        (-dy, p.1 - y0),
        (dy, y1 - p.1),
    ] {
        if pk == 0.0 {
            if qk < 0.0 {
                return None;
            }
        } else {
            let r = qk / pk;
            if pk < 0.0 {
                if r > t1 {
                    return None;
                }
                t0 = t0.max(r);
            } else {
                if r < t0 {
                    return None;
                }
                t1 = t1.min(r);
            }
        }
    }
    Some((
        (p.0 + t0 * dx, p.1 + t0 * dy),
        (p.0 + t1 * dx, p.1 + t1 * dy),
    ))
}

/// The visible pieces of a polyline: split at non-finite points and
/// clipped to the box.
fn clip_polyline(points: &[Pt], bounds: [f64; 4]) -> Vec<Vec<Pt>> {
    let mut pieces = Vec::new();
    let mut current: Vec<Pt> = Vec::new();
    let mut previous: Option<Pt> = None;
    let inside =
        |p: Pt| p.0 >= bounds[0] && p.0 <= bounds[1] && p.1 >= bounds[2] && p.1 <= bounds[3];
    for &p in points {
        if !(p.0.is_finite() && p.1.is_finite()) {
            if !current.is_empty() {
                pieces.push(std::mem::take(&mut current));
            }
            previous = None;
            continue;
        }
        match previous {
            None => {
                if inside(p) {
                    current.push(p);
                }
            }
            Some(q) => match clip_segment(q, p, bounds) {
                Some((a, b)) => {
                    if current.last() != Some(&a) {
                        if !current.is_empty() {
                            pieces.push(std::mem::take(&mut current));
                        }
                        current.push(a);
                    }
                    current.push(b);
                }
                None => {
                    if !current.is_empty() {
                        pieces.push(std::mem::take(&mut current));
                    }
                }
            },
        }
        previous = Some(p);
    }
    if !current.is_empty() {
        pieces.push(current);
    }
    pieces
}

// ---------------------------------------------------------------------------
// Output
// ---------------------------------------------------------------------------

/// A figure that can be drawn on any plotters backend.
trait Figure {
    fn size(&self) -> (u32, u32);
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> PlotResult
    where
        DB::ErrorType: 'static;
}

fn with_extension(stem: &Path, extension: &str) -> PathBuf {
    let mut name = stem.as_os_str().to_owned();
    name.push(".");
    name.push(extension);
    PathBuf::from(name)
}

/// Draws `figure` into `<stem>.svg` and `<stem>.png`.
fn render(stem: &Path, figure: &impl Figure) -> PlotResult {
    ensure_font()?;
    if stem.as_os_str().is_empty() {
        return Err(invalid("empty output path"));
    }
    let (w, h) = figure.size();
    if !(100..=10_000).contains(&w) || !(100..=10_000).contains(&h) {
        return Err(invalid(format!(
            "figure size {w} x {h} px is outside 100..=10000"
        )));
    }
    if let Some(dir) = stem.parent() {
        if !dir.as_os_str().is_empty() {
            std::fs::create_dir_all(dir)?;
        }
    }
    let svg = with_extension(stem, "svg");
    {
        let root = SVGBackend::new(&svg, (w, h)).into_drawing_area();
        root.fill(&WHITE)?;
        figure.draw(&root)?;
        root.present()?;
    }
    let png = with_extension(stem, "png");
    {
        let root = Smooth(BitMapBackend::new(&png, (w, h))).into_drawing_area();
        root.fill(&WHITE)?;
        figure.draw(&root)?;
        root.present()?;
    }
    Ok(())
}

/// PNG drawing with correct text and anti-aliased lines (see [`Smooth`]).
mod raster;

/// Draws `title` centred at the top of `area` and returns the rest.
fn draw_title<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    title: &str,
    px: f64,
) -> Result<DrawingArea<DB, Shift>, Box<dyn Error>>
where
    DB::ErrorType: 'static,
{
    if title.is_empty() {
        return Ok(area.clone());
    }
    let (w, _) = area.dim_in_pixel();
    let pad = (px * 0.45).round() as i32;
    area.draw(&Text::new(
        title.to_string(),
        (w as i32 / 2, pad),
        text_style(px).pos(Pos::new(HPos::Center, VPos::Top)),
    ))?;
    Ok(area.split_vertically(title_height(px)).1)
}

/// Height taken by a title drawn by [`draw_title`].
fn title_height(px: f64) -> u32 {
    px as u32 + 2 * (px * 0.45).round() as u32
}

/// Closes the frame around a plotting area whose left and bottom axes
/// plotters has drawn (just outside the area): lines along its top and
/// right edges, meeting the axes.
fn close_frame<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>) -> PlotResult
where
    DB::ErrorType: 'static,
{
    let (w, h) = area.dim_in_pixel();
    let (w, h) = (w as i32, h as i32);
    area.draw(&PathElement::new(
        vec![(-1, 0), (w - 1, 0), (w - 1, h)],
        AXIS_COLOR.stroke_width(1),
    ))?;
    Ok(())
}

/// The same for a plotting area with only a right axis: lines along its
/// top, left and bottom edges.
fn close_frame_left<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>) -> PlotResult
where
    DB::ErrorType: 'static,
{
    let (w, h) = area.dim_in_pixel();
    let (w, h) = (w as i32, h as i32);
    area.draw(&PathElement::new(
        vec![(w, 0), (0, 0), (0, h - 1), (w, h - 1)],
        AXIS_COLOR.stroke_width(1),
    ))?;
    Ok(())
}

/// What a legend entry shows next to its text.
#[derive(Debug, Clone, Copy)]
enum Swatch {
    Line(LineStyle, RGBColor),
    Square(RGBColor),
    Dot(RGBColor),
}

const LEGEND_PAD: i32 = 8;
/// Distance between a legend box and the frame of the plotting area.
const LEGEND_INSET: i32 = 10;
const LEGEND_SAMPLE: i32 = 32;
const LEGEND_GAP: i32 = 8;

fn legend_row_height() -> i32 {
    (LEGEND_PX * 1.55).round() as i32
}

/// Size in pixels of a legend box with these texts.
fn legend_size(texts: &[&str]) -> (i32, i32) {
    let widest = texts
        .iter()
        .map(|t| text_width(t, LEGEND_PX))
        .max()
        .unwrap_or(0) as i32;
    (
        2 * LEGEND_PAD + LEGEND_SAMPLE + LEGEND_GAP + widest,
        2 * LEGEND_PAD + legend_row_height() * texts.len() as i32 - 4,
    )
}

fn draw_swatch<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    swatch: Swatch,
    (x, y): (i32, i32),
) -> PlotResult
where
    DB::ErrorType: 'static,
{
    let x1 = x + LEGEND_SAMPLE;
    match swatch {
        Swatch::Line(style, color) => {
            let stroke = color.stroke_width(2);
            match style {
                LineStyle::Solid => area.draw(&PathElement::new(vec![(x, y), (x1, y)], stroke))?,
                LineStyle::Dashed => {
                    area.draw(&DashedPathElement::new(vec![(x, y), (x1, y)], 9, 5, stroke))?
                }
                LineStyle::Dotted => {
                    area.draw(&DashedPathElement::new(vec![(x, y), (x1, y)], 2, 4, stroke))?
                }
                LineStyle::Markers => area.draw(&Circle::new(
                    ((x + x1) / 2, y),
                    MARKER_RADIUS,
                    color.filled(),
                ))?,
                LineStyle::LineAndMarkers => {
                    area.draw(&PathElement::new(vec![(x, y), (x1, y)], stroke))?;
                    area.draw(&Circle::new(
                        ((x + x1) / 2, y),
                        MARKER_RADIUS,
                        color.filled(),
                    ))?;
                }
            }
        }
        Swatch::Square(color) => {
            let half = (LEGEND_PX * 0.5) as i32;
            let c = (x + x1) / 2;
            let corners = [(c - half, y - half), (c + half, y + half)];
            area.draw(&Rectangle::new(corners, color.filled()))?;
            area.draw(&Rectangle::new(corners, AXIS_COLOR.stroke_width(1)))?;
        }
        Swatch::Dot(color) => {
            let c = ((x + x1) / 2, y);
            area.draw(&Circle::new(c, NODE_RADIUS, color.filled()))?;
            area.draw(&Circle::new(
                c,
                NODE_RADIUS,
                RGBColor(0, 0, 0).stroke_width(1),
            ))?;
        }
    }
    Ok(())
}

/// Draws a legend box with its top-left corner at `origin`.
fn draw_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[(&str, Swatch)],
    origin: (i32, i32),
    framed: bool,
) -> PlotResult
where
    DB::ErrorType: 'static,
{
    if entries.is_empty() {
        return Ok(());
    }
    let texts: Vec<&str> = entries.iter().map(|e| e.0).collect();
    let (w, h) = legend_size(&texts);
    let (x0, y0) = origin;
    if framed {
        let corners = [(x0, y0), (x0 + w, y0 + h)];
        area.draw(&Rectangle::new(corners, WHITE.mix(0.9).filled()))?;
        area.draw(&Rectangle::new(corners, LEGEND_BORDER.stroke_width(1)))?;
    }
    let row = legend_row_height();
    for (i, (label, swatch)) in entries.iter().enumerate() {
        let y = y0 + LEGEND_PAD + row * i as i32 + (row - 4) / 2;
        draw_swatch(area, *swatch, (x0 + LEGEND_PAD, y))?;
        area.draw(&Text::new(
            label.to_string(),
            (x0 + LEGEND_PAD + LEGEND_SAMPLE + LEGEND_GAP, y),
            text_style(LEGEND_PX).pos(Pos::new(HPos::Left, VPos::Center)),
        ))?;
    }
    Ok(())
}

/// Configures and draws the grid, ticks, tick labels and axis labels.
#[allow(clippy::too_many_arguments)]
fn draw_axes<DB: DrawingBackend>(
    chart: &mut AxesChart<'_, DB>,
    (nx, ny): (usize, usize),
    x_label: &str,
    y_label: &str,
    grid: bool,
) -> PlotResult
where
    DB::ErrorType: 'static,
{
    let mut mesh = chart.configure_mesh();
    mesh.x_labels(nx)
        .y_labels(ny)
        .max_light_lines(0)
        .bold_line_style(GRID_COLOR.stroke_width(1))
        .axis_style(AXIS_COLOR.stroke_width(1))
        .label_style(text_style(TICK_PX))
        .axis_desc_style(text_style(LABEL_PX))
        .set_all_tick_mark_size(TICK_MARK);
    if !grid {
        mesh.disable_mesh();
    }
    if !x_label.is_empty() {
        mesh.x_desc(x_label);
    }
    if !y_label.is_empty() {
        mesh.y_desc(y_label);
    }
    mesh.draw()?;
    Ok(())
}

/// A chart with our axes.
type AxesChart<'a, DB> = ChartContext<'a, DB, Cartesian2d<Axis, Axis>>;

/// Width of a left label area holding tick labels `widest` px wide and,
/// if present, a rotated axis label.
fn y_label_area(widest: u32, has_label: bool) -> u32 {
    widest + TICK_MARK as u32 + 8 + if has_label { LABEL_PX as u32 + 12 } else { 4 }
}

/// Height of a bottom label area.
fn x_label_area(has_label: bool) -> u32 {
    TICK_PX as u32 + TICK_MARK as u32 + 10 + if has_label { LABEL_PX as u32 + 10 } else { 2 }
}

// ---------------------------------------------------------------------------
// Line charts
// ---------------------------------------------------------------------------

/// How a series is drawn. The colour is chosen separately
/// ([`Series::color`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum LineStyle {
    /// A continuous line.
    #[default]
    Solid,
    /// A dashed line.
    Dashed,
    /// A dotted line.
    Dotted,
    /// A filled circle at each point, no line.
    Markers,
    /// A continuous line with a filled circle at each point.
    LineAndMarkers,
}

const MARKER_RADIUS: i32 = 4;

/// One curve of a [`LineChart`].
#[derive(Debug, Clone, Default)]
pub struct Series<'a> {
    /// Legend text; series with an empty name get no legend entry.
    pub name: &'a str,
    /// The points `(x, y)`, drawn in order. A non-finite coordinate breaks
    /// the line there (so does a value that is not positive on a log axis).
    pub points: Vec<(f64, f64)>,
    /// Line or markers.
    pub style: LineStyle,
    /// `None`: the colour of the series' position in [`PALETTE`].
    pub color: Option<Rgb>,
}

impl<'a> Series<'a> {
    /// A solid series in the automatic colour.
    pub fn new(name: &'a str, points: Vec<(f64, f64)>) -> Self {
        Series {
            name,
            points,
            style: LineStyle::Solid,
            color: None,
        }
    }

    /// The same series drawn with `style`.
    pub fn with_style(mut self, style: LineStyle) -> Self {
        self.style = style;
        self
    }

    /// The same series in an explicit colour.
    pub fn with_color(mut self, color: Rgb) -> Self {
        self.color = Some(color);
        self
    }
}

/// Where the legend of a [`LineChart`] goes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum LegendPos {
    /// A corner of the plotting area where the legend hides no data (tried
    /// in the order upper right, upper left, lower right, lower left), or
    /// else outside, right of the plotting area.
    #[default]
    Auto,
    /// Upper right corner of the plotting area.
    UpperRight,
    /// Upper left corner.
    UpperLeft,
    /// Lower right corner.
    LowerRight,
    /// Lower left corner.
    LowerLeft,
    /// Outside the plotting area, at its upper right.
    Outside,
    /// No legend.
    Hidden,
}

/// A chart of curves y(x), for [`line_chart`].
///
/// Construct it with `..LineChart::default()` for the fields you do not
/// need.
#[derive(Debug, Clone)]
pub struct LineChart<'a> {
    /// Title above the chart ("" for none).
    pub title: &'a str,
    /// x-axis label, with its unit, e.g. "time (ms)".
    pub x_label: &'a str,
    /// y-axis label, with its unit.
    pub y_label: &'a str,
    /// The curves; colours are assigned in this order.
    pub series: Vec<Series<'a>>,
    /// `None`: the data range plus 5 % on each side.
    pub x_range: Option<(f64, f64)>,
    /// `None`: the range of the data inside the x range, plus 5 %.
    pub y_range: Option<(f64, f64)>,
    /// Legend placement.
    pub legend: LegendPos,
    /// Linear or logarithmic x axis.
    pub x_scale: Scale,
    /// Linear or logarithmic y axis.
    pub y_scale: Scale,
    /// Size in pixels (of the PNG; the SVG has the same size in its units).
    pub size: (u32, u32),
}

impl Default for LineChart<'_> {
    fn default() -> Self {
        LineChart {
            title: "",
            x_label: "",
            y_label: "",
            series: Vec::new(),
            x_range: None,
            y_range: None,
            legend: LegendPos::Auto,
            x_scale: Scale::Linear,
            y_scale: Scale::Linear,
            size: (900, 560),
        }
    }
}

/// Draws a [`LineChart`] into `<stem>.svg` and `<stem>.png`.
pub fn line_chart(stem: &Path, chart: &LineChart) -> PlotResult {
    // Invalid ranges are reported before any file is created.
    chart.ranges()?;
    render(stem, chart)
}

impl LineChart<'_> {
    /// The x and y ranges shown.
    fn ranges(&self) -> Result<[(f64, f64); 2], Box<dyn Error>> {
        let points = || self.series.iter().flat_map(|s| s.points.iter().copied());
        let x = match self.x_range {
            Some(r) => explicit_range(r, self.x_scale, "x_range")?,
            None => auto_range(points().map(|p| p.0), self.x_scale),
        };
        let y = match self.y_range {
            Some(r) => explicit_range(r, self.y_scale, "y_range")?,
            None => auto_range(
                points().filter(|p| p.0 >= x.0 && p.0 <= x.1).map(|p| p.1),
                self.y_scale,
            ),
        };
        Ok([x, y])
    }
}

/// The corner for an automatic legend: the first of upper right, upper
/// left, lower right, lower left whose legend-sized box (as fractions of the
/// plotting area) covers no data; `None` if every corner does. Lines count
/// by points sampled along them, in unit coordinates of the plotting area.
fn choose_corner(pieces: &[Vec<Pt>], markers: &[Pt], box_frac: (f64, f64)) -> Option<LegendPos> {
    let corners = [
        LegendPos::UpperRight,
        LegendPos::UpperLeft,
        LegendPos::LowerRight,
        LegendPos::LowerLeft,
    ];
    let (bw, bh) = box_frac;
    let hit = |corner: LegendPos, (u, v): Pt| -> bool {
        let in_x = match corner {
            LegendPos::UpperRight | LegendPos::LowerRight => u >= 1.0 - bw,
            _ => u <= bw,
        };
        let in_y = match corner {
            LegendPos::UpperRight | LegendPos::UpperLeft => v >= 1.0 - bh,
            _ => v <= bh,
        };
        in_x && in_y
    };
    let mut counts = [0usize; 4];
    let mut count = |p: Pt| {
        for (c, corner) in counts.iter_mut().zip(corners) {
            if hit(corner, p) {
                *c += 1;
            }
        }
    };
    for piece in pieces {
        for w in piece.windows(2) {
            let (a, b) = (w[0], w[1]);
            let steps = (((b.0 - a.0).hypot(b.1 - a.1) / 0.01).ceil() as usize).clamp(1, 200);
            for s in 0..steps {
                let t = s as f64 / steps as f64;
                count((a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1)));
            }
        }
        if let Some(&last) = piece.last() {
            count(last);
        }
    }
    for &m in markers {
        count(m);
    }
    (0..4).find(|&i| counts[i] == 0).map(|i| corners[i])
}

/// One series prepared for drawing, in axis-transformed coordinates
/// (log10 of the value on a log axis).
struct Prepared {
    color: RGBColor,
    style: LineStyle,
    /// Visible pieces of the line (empty for markers only).
    pieces: Vec<Vec<Pt>>,
    /// Visible markers (empty for lines only).
    markers: Vec<Pt>,
}

impl Figure for LineChart<'_> {
    fn size(&self) -> (u32, u32) {
        self.size
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> PlotResult
    where
        DB::ErrorType: 'static,
    {
        let [xr, yr] = self.ranges()?;
        let area = draw_title(root, self.title, TITLE_PX)?;
        let (w, h) = area.dim_in_pixel();
        let (margin_top, margin_left, margin_bottom) = (8u32, 10u32, 8u32);

        // Vertical layout and the y axis.
        let x_area = x_label_area(!self.x_label.is_empty());
        let plot_h = h
            .saturating_sub(x_area + margin_top + margin_bottom)
            .max(50);
        let y_axis = Axis::new(yr, self.y_scale, ((plot_h / 55) as usize).clamp(3, 10));
        let y_area = y_label_area(y_axis.widest_label(), !self.y_label.is_empty());
        let x_axis = Axis::new(xr, self.x_scale, 10);

        // The series, clipped to the axes' box in transformed coordinates.
        let bounds = [
            x_axis.fwd(xr.0),
            x_axis.fwd(xr.1),
            y_axis.fwd(yr.0),
            y_axis.fwd(yr.1),
        ];
        let inside =
            |p: &Pt| p.0 >= bounds[0] && p.0 <= bounds[1] && p.1 >= bounds[2] && p.1 <= bounds[3];
        let prepared: Vec<Prepared> = self
            .series
            .iter()
            .enumerate()
            .map(|(i, series)| {
                let transformed: Vec<Pt> = series
                    .points
                    .iter()
                    .map(|&(x, y)| (x_axis.fwd(x), y_axis.fwd(y)))
                    .collect();
                let line = !matches!(series.style, LineStyle::Markers);
                let markers =
                    matches!(series.style, LineStyle::Markers | LineStyle::LineAndMarkers);
                Prepared {
                    color: series.color.unwrap_or(palette(i)).c(),
                    style: series.style,
                    pieces: if line {
                        clip_polyline(&transformed, bounds)
                    } else {
                        Vec::new()
                    },
                    markers: if markers {
                        transformed.into_iter().filter(|p| inside(p)).collect()
                    } else {
                        Vec::new()
                    },
                }
            })
            .collect();
        let legend: Vec<(&str, Swatch)> = self
            .series
            .iter()
            .zip(&prepared)
            .filter(|(s, _)| !s.name.is_empty())
            .map(|(s, p)| (s.name, Swatch::Line(s.style, p.color)))
            .collect();

        // Horizontal layout; where the legend goes.
        let last_label = x_axis
            .tick_label_texts()
            .last()
            .cloned()
            .unwrap_or_default();
        let mut margin_right = (text_width(&last_label, TICK_PX) / 2 + 8).max(20);
        let texts: Vec<&str> = legend.iter().map(|e| e.0).collect();
        let (lw, lh) = legend_size(&texts);
        let corner = if legend.is_empty() {
            LegendPos::Hidden
        } else if self.legend == LegendPos::Auto {
            let pw = w.saturating_sub(margin_left + y_area + margin_right).max(1);
            let unit = |p: &Pt| {
                (
                    (p.0 - bounds[0]) / (bounds[1] - bounds[0]),
                    (p.1 - bounds[2]) / (bounds[3] - bounds[2]),
                )
            };
            let pieces: Vec<Vec<Pt>> = prepared
                .iter()
                .flat_map(|p| {
                    p.pieces
                        .iter()
                        .map(|piece| piece.iter().map(unit).collect())
                })
                .collect();
            let markers: Vec<Pt> = prepared
                .iter()
                .flat_map(|p| p.markers.iter().map(unit))
                .collect();
            let box_fraction = (
                f64::from(lw as u32 + 2 * LEGEND_INSET as u32) / f64::from(pw),
                f64::from(lh as u32 + 2 * LEGEND_INSET as u32) / f64::from(plot_h),
            );
            choose_corner(&pieces, &markers, box_fraction).unwrap_or(LegendPos::Outside)
        } else {
            self.legend
        };
        if corner == LegendPos::Outside {
            margin_right = margin_right.max(lw as u32 + 2 * LEGEND_INSET as u32 + 4);
        }
        let plot_w = w
            .saturating_sub(margin_left + y_area + margin_right)
            .max(50);
        let nx = fit_x_labels(&x_axis, plot_w, ((plot_w / 110) as usize).clamp(3, 10));
        let x_axis = Axis {
            labels: nx,
            ..x_axis
        };

        let mut chart = ChartBuilder::on(&area)
            .margin_top(margin_top)
            .margin_left(margin_left)
            .margin_bottom(margin_bottom)
            .margin_right(margin_right)
            .x_label_area_size(x_area)
            .y_label_area_size(y_area)
            .build_cartesian_2d(x_axis.clone(), y_axis.clone())?;
        draw_axes(
            &mut chart,
            (x_axis.labels, y_axis.labels),
            self.x_label,
            self.y_label,
            true,
        )?;

        let back = |p: &Pt| (x_axis.inv(p.0), y_axis.inv(p.1));
        for series in &prepared {
            let stroke: ShapeStyle = series.color.stroke_width(2);
            for piece in series.pieces.iter().filter(|p| p.len() >= 2) {
                let data: Vec<Pt> = piece.iter().map(back).collect();
                match series.style {
                    LineStyle::Dashed => {
                        chart.draw_series(std::iter::once(DashedPathElement::new(
                            data, 9, 5, stroke,
                        )))?;
                    }
                    LineStyle::Dotted => {
                        chart.draw_series(std::iter::once(DashedPathElement::new(
                            data, 2, 4, stroke,
                        )))?;
                    }
                    _ => {
                        chart.draw_series(std::iter::once(PathElement::new(data, stroke)))?;
                    }
                }
            }
            chart.draw_series(
                series
                    .markers
                    .iter()
                    .map(|p| Circle::new(back(p), MARKER_RADIUS, series.color.filled())),
            )?;
        }

        let plot = chart.plotting_area().strip_coord_spec();
        close_frame(&plot)?;
        let (pw, ph) = plot.dim_in_pixel();
        let (pw, ph) = (pw as i32, ph as i32);
        let origin = match corner {
            LegendPos::UpperLeft => Some((LEGEND_INSET, LEGEND_INSET)),
            LegendPos::LowerLeft => Some((LEGEND_INSET, ph - lh - LEGEND_INSET)),
            LegendPos::LowerRight => Some((pw - lw - LEGEND_INSET, ph - lh - LEGEND_INSET)),
            LegendPos::UpperRight | LegendPos::Auto => Some((pw - lw - LEGEND_INSET, LEGEND_INSET)),
            LegendPos::Outside | LegendPos::Hidden => None,
        };
        if let Some(origin) = origin {
            draw_legend(&plot, &legend, origin, true)?;
        } else if corner == LegendPos::Outside {
            let x0 = w as i32 - margin_right as i32 + LEGEND_INSET;
            draw_legend(&area, &legend, (x0, margin_top as i32), true)?;
        }
        Ok(())
    }
}

// ---------------------------------------------------------------------------
// Status maps
// ---------------------------------------------------------------------------

/// A time × contact-pair map of contact statuses, for [`status_map`].
///
/// Step `k` covers the time interval from the end of step `k - 1` (from
/// `start_time` for the first step) to `times[k]`; pair `j` of that step is
/// drawn as a rectangle over that interval at height `j`, coloured by
/// `status[k][j]` ([`CellStatus::color`]). Steps may list different numbers
/// of pairs; a missing pair leaves its cell blank.
#[derive(Debug, Clone)]
pub struct StatusMap<'a> {
    /// Title above the map.
    pub title: &'a str,
    /// x-axis label, e.g. "time (ms)".
    pub x_label: &'a str,
    /// y-axis label, e.g. "contact pair".
    pub y_label: &'a str,
    /// Time at the start of the first step (in the unit of `times`).
    pub start_time: f64,
    /// Time at the end of each step, increasing.
    pub times: &'a [f64],
    /// `status[k][j]`: pair `j` at the end of step `k`.
    pub status: &'a [Vec<CellStatus>],
    /// Size in pixels.
    pub size: (u32, u32),
}

impl Default for StatusMap<'_> {
    fn default() -> Self {
        StatusMap {
            title: "",
            x_label: "",
            y_label: "",
            start_time: 0.0,
            times: &[],
            status: &[],
            size: (900, 480),
        }
    }
}

/// Draws a [`StatusMap`] into `<stem>.svg` and `<stem>.png`.
pub fn status_map(stem: &Path, map: &StatusMap) -> PlotResult {
    if map.times.len() != map.status.len() {
        return Err(invalid(format!(
            "status map: {} times but {} status rows",
            map.times.len(),
            map.status.len()
        )));
    }
    let mut previous = map.start_time;
    if !previous.is_finite() {
        return Err(invalid("status map: start_time is not finite"));
    }
    for (k, &t) in map.times.iter().enumerate() {
        if !t.is_finite() || t < previous {
            return Err(invalid(format!(
                "status map: times[{k}] = {t} does not follow {previous}"
            )));
        }
        previous = t;
    }
    render(stem, map)
}

impl Figure for StatusMap<'_> {
    fn size(&self) -> (u32, u32) {
        self.size
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> PlotResult
    where
        DB::ErrorType: 'static,
    {
        let pairs = self.status.iter().map(Vec::len).max().unwrap_or(0);
        let t_end = self.times.last().copied().unwrap_or(self.start_time);
        let xr = if t_end > self.start_time {
            (self.start_time, t_end)
        } else {
            // No steps, or steps of zero length.
            (self.start_time, self.start_time + 1.0)
        };
        let yr = (-0.5, pairs.max(1) as f64 - 0.5);

        let area = draw_title(root, self.title, TITLE_PX)?;
        let entries: Vec<(&str, Swatch)> = CellStatus::ALL
            .iter()
            .map(|s| (s.label(), Swatch::Square(s.color().c())))
            .collect();
        let texts: Vec<&str> = entries.iter().map(|e| e.0).collect();
        let (legend_w, _) = legend_size(&texts);
        let (w, h) = area.dim_in_pixel();
        let (main, side) = area.split_horizontally(w as i32 - legend_w - 16);

        let x_area = x_label_area(!self.x_label.is_empty());
        let plot_h_guess = h.saturating_sub(x_area + 20).max(50);
        let mut y_axis = Axis::new(
            yr,
            Scale::Linear,
            ((plot_h_guess / 40) as usize).clamp(2, 12),
        );
        y_axis.integer = true;
        let y_area = y_label_area(y_axis.widest_label(), !self.y_label.is_empty());
        let x_axis = Axis::new(xr, Scale::Linear, 10);
        let last_label = x_axis
            .tick_label_texts()
            .last()
            .cloned()
            .unwrap_or_default();
        let margin_right = (text_width(&last_label, TICK_PX) / 2 + 4).max(12);
        let plot_w_guess = (w as i32 - legend_w - 16).max(100) as u32 - y_area - margin_right - 10;
        let nx = fit_x_labels(
            &x_axis,
            plot_w_guess,
            ((plot_w_guess / 90) as usize).clamp(3, 10),
        );
        let x_axis = Axis {
            labels: nx,
            ..x_axis
        };
        let labels = (x_axis.labels, y_axis.labels);

        let margin_top = 8;
        let mut chart = ChartBuilder::on(&main)
            .margin_top(margin_top)
            .margin_left(10)
            .margin_bottom(8)
            .margin_right(margin_right)
            .x_label_area_size(x_area)
            .y_label_area_size(y_area)
            .build_cartesian_2d(x_axis, y_axis)?;
        let plot = chart.plotting_area().strip_coord_spec();
        let (_, ph) = plot.dim_in_pixel();
        // Filled rectangles leave out their last pixel row: the bottom row of
        // cells reaches one pixel further down, under the x axis.
        let below = 1.0 / f64::from(ph.max(2) - 1) * (yr.1 - yr.0);

        // One rectangle per run of equal statuses.
        let start = |k: usize| {
            if k == 0 {
                self.start_time
            } else {
                self.times[k - 1]
            }
        };
        let mut cells = Vec::new();
        for j in 0..pairs {
            let mut k = 0;
            while k < self.times.len() {
                let s = self.status[k].get(j).copied();
                let mut end = k;
                while end + 1 < self.times.len() && self.status[end + 1].get(j).copied() == s {
                    end += 1;
                }
                if let Some(s) = s {
                    cells.push(Rectangle::new(
                        [
                            (start(k), j as f64 - 0.5 - if j == 0 { below } else { 0.0 }),
                            (self.times[end], j as f64 + 0.5),
                        ],
                        s.color().c().filled(),
                    ));
                }
                k = end + 1;
            }
        }
        chart.draw_series(cells)?;
        draw_axes(&mut chart, labels, self.x_label, self.y_label, false)?;
        if pairs > 1 && ph as usize / pairs >= 8 {
            // Thin white separators between the rows.
            let sep = WHITE.stroke_width(1);
            chart.draw_series((1..pairs).map(|j| {
                PathElement::new(vec![(xr.0, j as f64 - 0.5), (xr.1, j as f64 - 0.5)], sep)
            }))?;
        }
        close_frame(&plot)?;
        draw_legend(&side, &entries, (4, margin_top), false)?;
        Ok(())
    }
}

// ---------------------------------------------------------------------------
// Mesh panels
// ---------------------------------------------------------------------------

/// A node drawn as a dot with a black outline, e.g. a contact node
/// coloured by its status.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NodeMark {
    /// Position (deformed), in the mesh's units.
    pub at: [f64; 2],
    /// Fill colour.
    pub color: Rgb,
}

impl NodeMark {
    /// A node coloured by a contact status ([`CellStatus::color`]).
    pub fn status(at: [f64; 2], status: CellStatus) -> Self {
        NodeMark {
            at,
            color: status.color(),
        }
    }
}

/// A rigid obstacle: a thick line, hatched on the obstacle's side.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Wall {
    /// The line y = constant across the whole panel, obstacle below.
    Floor(f64),
    /// The line y = constant across the whole panel, obstacle above.
    Ceiling(f64),
    /// A segment; the obstacle is on the right-hand side when walking from
    /// `from` to `to`.
    Segment {
        /// Start point.
        from: [f64; 2],
        /// End point.
        to: [f64; 2],
    },
}

/// One panel of a [`MeshFigure`].
#[derive(Debug, Clone, Default)]
pub struct MeshPanel {
    /// Title above the panel, e.g. "t = 0.05 s" or "mu = 0.4".
    pub title: String,
    /// The (deformed) elements, each by its four corners in order around
    /// the element.
    pub elements: Vec<[[f64; 2]; 4]>,
    /// One value per element to colour it by (empty: plain fill). NaN
    /// values are drawn grey.
    pub field: Vec<f64>,
    /// Elements of a reference configuration (e.g. undeformed), outlined in
    /// light grey behind the mesh; may be empty.
    pub reference: Vec<[[f64; 2]; 4]>,
    /// Highlighted nodes, drawn on top.
    pub nodes: Vec<NodeMark>,
    /// Rigid walls.
    pub walls: Vec<Wall>,
}

/// Meshes drawn to scale in panels side by side, for [`mesh_panels`].
///
/// Every panel has equal scales on x and y (shapes are not distorted); with
/// `same_scale` all panels also share one scale and one region, so that
/// sizes and positions can be compared across panels. The figure height follows from the width and the
/// shape of the meshes. When any panel has a field, one colour bar at the
/// right serves all panels (one colour range over all of them).
#[derive(Debug, Clone)]
pub struct MeshFigure<'a> {
    /// Title above all panels ("" for none).
    pub title: &'a str,
    /// x-axis label of every panel, e.g. "x (m)".
    pub x_label: &'a str,
    /// y-axis label of every panel.
    pub y_label: &'a str,
    /// The panels, laid out row by row.
    pub panels: Vec<MeshPanel>,
    /// Panels per row; 0 chooses: the fewest columns (so the largest
    /// drawing) that keep the figure at most 1.2 times as tall as wide.
    pub columns: usize,
    /// One scale (pixels per metre) and one visible region (the union of
    /// what all panels contain) for all panels, so that positions and sizes
    /// compare across panels; otherwise each panel is zoomed on its own
    /// content.
    pub same_scale: bool,
    /// Label of the colour bar, with its unit, e.g. "σ_yy (MPa)".
    pub field_label: &'a str,
    /// Colour range of the field; `None`: min and max over all panels.
    pub field_range: Option<(f64, f64)>,
    /// Legend entries explaining [`NodeMark`] colours, shown in a row
    /// under the panels (e.g. [`status_legend`]); may be empty.
    pub node_legend: Vec<(&'a str, Rgb)>,
    /// Figure width in pixels.
    pub width: u32,
}

impl Default for MeshFigure<'_> {
    fn default() -> Self {
        MeshFigure {
            title: "",
            x_label: "",
            y_label: "",
            panels: Vec::new(),
            columns: 0,
            same_scale: true,
            field_label: "",
            field_range: None,
            node_legend: Vec::new(),
            width: 1200,
        }
    }
}

/// Draws a [`MeshFigure`] into `<stem>.svg` and `<stem>.png`.
pub fn mesh_panels(stem: &Path, figure: &MeshFigure) -> PlotResult {
    let layout = MeshLayout::new(figure)?;
    render(stem, &MeshJob { figure, layout })
}

/// The node legend for marks coloured by [`CellStatus`]: open, stick, slip.
pub fn status_legend() -> Vec<(&'static str, Rgb)> {
    CellStatus::ALL
        .iter()
        .map(|s| (s.label(), s.color()))
        .collect()
}

/// Bounding box `[x0, x1, y0, y1]` of everything in a panel, padded.
fn panel_bounds(panel: &MeshPanel) -> [f64; 4] {
    let mut b = [
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    ];
    let add_x = |b: &mut [f64; 4], x: f64| {
        if x.is_finite() {
            b[0] = b[0].min(x);
            b[1] = b[1].max(x);
        }
    };
    let add_y = |b: &mut [f64; 4], y: f64| {
        if y.is_finite() {
            b[2] = b[2].min(y);
            b[3] = b[3].max(y);
        }
    };
    let corners = panel
        .elements
        .iter()
        .chain(panel.reference.iter())
        .flatten()
        .copied()
        .chain(panel.nodes.iter().map(|n| n.at));
    for [x, y] in corners {
        if x.is_finite() && y.is_finite() {
            add_x(&mut b, x);
            add_y(&mut b, y);
        }
    }
    for wall in &panel.walls {
        match *wall {
            Wall::Floor(y) | Wall::Ceiling(y) => add_y(&mut b, y),
            Wall::Segment { from, to } => {
                for [x, y] in [from, to] {
                    if x.is_finite() && y.is_finite() {
                        add_x(&mut b, x);
                        add_y(&mut b, y);
                    }
                }
            }
        }
    }
    if b[0] > b[1] {
        b[0] = 0.0;
        b[1] = if b[2] <= b[3] {
            (b[3] - b[2]).max(1.0)
        } else {
            1.0
        };
    }
    if b[2] > b[3] {
        b[2] = 0.0;
        b[3] = (b[1] - b[0]).max(1.0);
    }
    let size = (b[1] - b[0]).max(b[3] - b[2]);
    let size = if size > 0.0 {
        size
    } else {
        b[0].abs().max(b[2].abs()).max(1.0) * 0.2
    };
    let pad = 0.06 * size;
    // Very thin bodies still get a visible height.
    let min_half = 0.08 * size;
    let (cx, cy) = (0.5 * (b[0] + b[1]), 0.5 * (b[2] + b[3]));
    let half_x = (0.5 * (b[1] - b[0]) + pad).max(min_half);
    let half_y = (0.5 * (b[3] - b[2]) + pad).max(min_half);
    [cx - half_x, cx + half_x, cy - half_y, cy + half_y]
}

/// Sizes of the parts of a mesh figure, in pixels.
#[derive(Debug, Clone)]
struct MeshLayout {
    width: u32,
    height: u32,
    columns: usize,
    /// Left edge and width of each column's cells, in the panel grid.
    col_x: Vec<u32>,
    col_w: Vec<u32>,
    /// Top edge and height of each row's cells.
    row_y: Vec<u32>,
    row_h: Vec<u32>,
    /// Whether the panels of a row carry the x-axis label (those with no
    /// panel below them).
    row_x_desc: Vec<bool>,
    panel_title_h: u32,
    /// Left label areas: first column (with the y-axis label) and others.
    y_area_first: u32,
    y_area_other: u32,
    /// Bottom label areas: with and without the x-axis label.
    x_area_desc: u32,
    x_area_plain: u32,
    strip_w: u32,
    legend_h: u32,
    bounds: Vec<[f64; 4]>,
    field: Option<(f64, f64)>,
    colorbar_ticks_w: u32,
    colorbar_label_w: u32,
}

const MESH_MARGIN: (u32, u32, u32, u32) = (6, 6, 8, 22); // top, bottom, left, right
const COLORBAR_W: u32 = 20;
const NODE_RADIUS: i32 = 5;

impl MeshLayout {
    fn new(figure: &MeshFigure) -> Result<Self, Box<dyn Error>> {
        ensure_font()?;
        let n = figure.panels.len();
        if n == 0 {
            return Err(invalid("mesh figure: no panels"));
        }
        for (i, p) in figure.panels.iter().enumerate() {
            if !p.field.is_empty() && p.field.len() != p.elements.len() {
                return Err(invalid(format!(
                    "mesh figure: panel {i} has {} field values for {} elements",
                    p.field.len(),
                    p.elements.len()
                )));
            }
        }
        let width = if figure.width == 0 {
            1200
        } else {
            figure.width
        };
        let mut bounds: Vec<[f64; 4]> = figure.panels.iter().map(panel_bounds).collect();
        if figure.same_scale {
            // One region for all: the union of the panels' regions.
            let union = bounds.iter().fold(
                [
                    f64::INFINITY,
                    f64::NEG_INFINITY,
                    f64::INFINITY,
                    f64::NEG_INFINITY,
                ],
                |u, b| {
                    [
                        u[0].min(b[0]),
                        u[1].max(b[1]),
                        u[2].min(b[2]),
                        u[3].max(b[3]),
                    ]
                },
            );
            bounds.iter_mut().for_each(|b| *b = union);
        }

        let has_field = figure.panels.iter().any(|p| !p.field.is_empty());
        let field = if has_field {
            Some(match figure.field_range {
                Some(r) => explicit_range(r, Scale::Linear, "field_range")?,
                None => {
                    let values = figure.panels.iter().flat_map(|p| p.field.iter().copied());
                    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
                    for v in values.filter(|v| v.is_finite()) {
                        lo = lo.min(v);
                        hi = hi.max(v);
                    }
                    if lo > hi {
                        (0.0, 1.0)
                    } else if hi - lo <= 1e-12 * lo.abs().max(hi.abs()) {
                        pad_range(lo, hi)
                    } else {
                        (lo, hi)
                    }
                }
            })
        } else {
            None
        };

        // Right strip: the colour bar, its tick labels and its label.
        let colorbar_ticks_w = field.map_or(0, |r| {
            Axis::new(r, Scale::Linear, 8).widest_label() + TICK_MARK as u32 + 8
        });
        let colorbar_label_w = if field.is_some() && !figure.field_label.is_empty() {
            LABEL_PX as u32 + 12
        } else {
            0
        };
        let strip_w = if field.is_some() {
            12 + COLORBAR_W + colorbar_ticks_w + colorbar_label_w + 6
        } else {
            0
        };
        let legend_h = if figure.node_legend.is_empty() {
            0
        } else {
            legend_row_height() as u32 + 14
        };
        let title_h = if figure.title.is_empty() {
            0
        } else {
            title_height(TITLE_PX)
        };
        let panel_title_h = if figure.panels.iter().any(|p| !p.title.is_empty()) {
            (PANEL_TITLE_PX * 1.8) as u32
        } else {
            4
        };
        let widest_y = bounds
            .iter()
            .map(|b| Axis::new((b[2], b[3]), Scale::Linear, 6).widest_label())
            .max()
            .unwrap_or(0)
            + 6;
        let y_area_first = y_label_area(widest_y, !figure.y_label.is_empty());
        let y_area_other = y_label_area(widest_y, false);
        let x_area_desc = x_label_area(!figure.x_label.is_empty());
        let x_area_plain = x_label_area(false);
        let (mt, mb, ml, mr) = MESH_MARGIN;
        let grid_w = width.saturating_sub(strip_w);
        let spans: Vec<(f64, f64)> = bounds.iter().map(|b| (b[1] - b[0], b[3] - b[2])).collect();
        let min_plot_h = if has_field { 160.0 } else { 100.0 };

        // The layout for a number of columns, and the figure height.
        let arrange = |columns: usize| {
            let rows = n.div_ceil(columns);
            let fixed = (y_area_first - y_area_other) + columns as u32 * (y_area_other + ml + mr);
            let plot_w = (grid_w.saturating_sub(fixed) / columns as u32).max(40);
            let pw = f64::from(plot_w);
            // As tall as the tallest panel needs at the scale that fits the
            // widest one.
            let plot_h = if figure.same_scale {
                let scale = spans.iter().map(|s| pw / s.0).fold(f64::INFINITY, f64::min);
                spans.iter().map(|s| scale * s.1).fold(0.0, f64::max)
            } else {
                spans.iter().map(|s| pw * s.1 / s.0).fold(0.0, f64::max)
            };
            let plot_h = plot_h.clamp(min_plot_h, 900.0).round() as u32;
            let row_x_desc: Vec<bool> = (0..rows)
                .map(|r| (r * columns..((r + 1) * columns).min(n)).any(|i| i + columns >= n))
                .collect();
            let row_h: Vec<u32> = row_x_desc
                .iter()
                .map(|&d| {
                    panel_title_h + mt + plot_h + mb + if d { x_area_desc } else { x_area_plain }
                })
                .collect();
            let height = title_h + row_h.iter().sum::<u32>() + legend_h + 4;
            (plot_w, row_x_desc, row_h, height)
        };
        let columns = if figure.columns > 0 {
            figure.columns.min(n)
        } else {
            (1..=n)
                .find(|&c| f64::from(arrange(c).3) <= 1.2 * f64::from(width))
                .unwrap_or(n)
        };
        let (plot_w, row_x_desc, row_h, height) = arrange(columns);
        let col_w: Vec<u32> = (0..columns)
            .map(|c| plot_w + ml + mr + if c == 0 { y_area_first } else { y_area_other })
            .collect();
        let col_x = col_w
            .iter()
            .scan(0, |x, w| {
                let left = *x;
                *x += w;
                Some(left)
            })
            .collect();
        let row_y = row_h
            .iter()
            .scan(0, |y, h| {
                let top = *y;
                *y += h;
                Some(top)
            })
            .collect();
        Ok(MeshLayout {
            width,
            height,
            columns,
            col_x,
            col_w,
            row_y,
            row_h,
            row_x_desc,
            panel_title_h,
            y_area_first,
            y_area_other,
            x_area_desc,
            x_area_plain,
            strip_w,
            legend_h,
            bounds,
            field,
            colorbar_ticks_w,
            colorbar_label_w,
        })
    }
}

struct MeshJob<'a, 'b> {
    figure: &'a MeshFigure<'b>,
    layout: MeshLayout,
}

/// Hatch lines on the right-hand side of the segment `a`-`b` (in data
/// units: `spacing` apart, `length` long, at 45 degrees).
fn hatch(a: Pt, b: Pt, spacing: f64, length: f64) -> Vec<(Pt, Pt)> {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let len = dx.hypot(dy);
    if !(len > 0.0 && spacing > 0.0 && len / spacing < 10_000.0) {
        return Vec::new();
    }
    let (ux, uy) = (dx / len, dy / len);
    // Right-hand normal, then 45 degrees back along the segment.
    let (nx, ny) = (uy, -ux);
    let s = std::f64::consts::FRAC_1_SQRT_2 * length;
    let (ox, oy) = (s * (nx - ux), s * (ny - uy));
    let count = (len / spacing).floor() as usize;
    (0..=count + 1)
        .map(|i| {
            let t = i as f64 * spacing;
            let p = (a.0 + t * ux, a.1 + t * uy);
            (p, (p.0 + ox, p.1 + oy))
        })
        .collect()
}

impl Figure for MeshJob<'_, '_> {
    fn size(&self) -> (u32, u32) {
        (self.layout.width, self.layout.height)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> PlotResult
    where
        DB::ErrorType: 'static,
    {
        let fig = self.figure;
        let l = &self.layout;
        let (mt, mb, ml, _) = MESH_MARGIN;
        let area = draw_title(root, fig.title, TITLE_PX)?;
        let (aw, ah) = area.dim_in_pixel();
        let (main, legend_area) = area.split_vertically(ah.saturating_sub(l.legend_h));
        let (grid, strip) = main.split_horizontally(aw.saturating_sub(l.strip_w));

        // Each panel's cell and label areas, and (by a first build, which
        // draws nothing) the size of its plotting area.
        let mut cells = Vec::new();
        let mut plot_dims = Vec::new();
        for i in 0..fig.panels.len() {
            let (r, c) = (i / l.columns, i % l.columns);
            let cell = grid
                .clone()
                .shrink((l.col_x[c], l.row_y[r]), (l.col_w[c], l.row_h[r]));
            let cell = PanelCell {
                body: cell.split_vertically(l.panel_title_h).1,
                y_area: if c == 0 {
                    l.y_area_first
                } else {
                    l.y_area_other
                },
                x_area: if l.row_x_desc[r] {
                    l.x_area_desc
                } else {
                    l.x_area_plain
                },
                y_desc: c == 0,
                x_desc: l.row_x_desc[r],
            };
            let chart = cell.builder().build_cartesian_2d(
                Axis::new((0.0, 1.0), Scale::Linear, 2),
                Axis::new((0.0, 1.0), Scale::Linear, 2),
            )?;
            let (w, h) = chart.plotting_area().dim_in_pixel();
            // The pixel range of an axis spans size - 1 pixels.
            plot_dims.push((w.max(2) as f64 - 1.0, h.max(2) as f64 - 1.0));
            cells.push(cell);
        }
        // Pixels per unit length that fit each panel, and the common one.
        let fits: Vec<f64> = l
            .bounds
            .iter()
            .zip(&plot_dims)
            .map(|(b, d)| (d.0 / (b[1] - b[0])).min(d.1 / (b[3] - b[2])))
            .collect();
        let common = fits.iter().copied().fold(f64::INFINITY, f64::min);

        for (i, (panel, cell)) in fig.panels.iter().zip(&cells).enumerate() {
            let b = l.bounds[i];
            let (pw, ph) = plot_dims[i];
            let scale = if fig.same_scale { common } else { fits[i] };
            let (cx, cy) = (0.5 * (b[0] + b[1]), 0.5 * (b[2] + b[3]));
            let xr = (cx - 0.5 * pw / scale, cx + 0.5 * pw / scale);
            let yr = (cy - 0.5 * ph / scale, cy + 0.5 * ph / scale);

            if !panel.title.is_empty() {
                let x_mid = (ml + cell.y_area) as i32 + pw as i32 / 2;
                grid.draw(&Text::new(
                    panel.title.clone(),
                    (
                        l.col_x[i % l.columns] as i32 + x_mid,
                        l.row_y[i / l.columns] as i32 + l.panel_title_h as i32 - 5,
                    ),
                    text_style(PANEL_TITLE_PX).pos(Pos::new(HPos::Center, VPos::Bottom)),
                ))?;
            }
            let x_axis = Axis::new(xr, Scale::Linear, 10);
            let nx = fit_x_labels(&x_axis, pw as u32, ((pw / 65.0) as usize).clamp(3, 9));
            let ny = ((ph / 45.0) as usize).clamp(3, 8);
            let x_axis = Axis {
                labels: nx,
                ..x_axis
            };
            let y_axis = Axis::new(yr, Scale::Linear, ny);
            let mut chart = cell.builder().build_cartesian_2d(x_axis, y_axis)?;
            draw_axes(
                &mut chart,
                (nx, ny),
                if cell.x_desc { fig.x_label } else { "" },
                if cell.y_desc { fig.y_label } else { "" },
                true,
            )?;
            draw_panel(&mut chart, panel, l.field, [xr.0, xr.1, yr.0, yr.1], scale)?;
            close_frame(&chart.plotting_area().strip_coord_spec())?;
        }

        if let Some(range) = l.field {
            let top = l.panel_title_h + mt;
            let last = l.row_h.len() - 1;
            let x_area = if l.row_x_desc[last] {
                l.x_area_desc
            } else {
                l.x_area_plain
            };
            let bottom = l.row_y[last] + l.row_h[last] - mb - x_area;
            draw_colorbar(&strip, l, fig.field_label, range, (top, bottom))?;
        }
        if !fig.node_legend.is_empty() {
            let entries: Vec<(&str, Swatch)> = fig
                .node_legend
                .iter()
                .map(|(t, c)| (*t, Swatch::Dot(c.c())))
                .collect();
            let (gw, _) = grid.dim_in_pixel();
            draw_legend_row(
                &legend_area,
                &entries,
                gw as i32 / 2,
                l.legend_h as i32 / 2 - 2,
            )?;
        }
        Ok(())
    }
}

/// One panel's place in a mesh figure.
struct PanelCell<DB: DrawingBackend> {
    /// The cell below the panel title.
    body: DrawingArea<DB, Shift>,
    y_area: u32,
    x_area: u32,
    /// Whether the panel shows the y-axis label, the x-axis label.
    y_desc: bool,
    x_desc: bool,
}

impl<DB: DrawingBackend> PanelCell<DB> {
    fn builder(&self) -> ChartBuilder<'_, '_, DB> {
        let (mt, mb, ml, mr) = MESH_MARGIN;
        let mut builder = ChartBuilder::on(&self.body);
        builder
            .margin_top(mt)
            .margin_bottom(mb)
            .margin_left(ml)
            .margin_right(mr)
            .x_label_area_size(self.x_area)
            .y_label_area_size(self.y_area);
        builder
    }
}

/// Draws one panel's content: wall hatching, reference outline, elements,
/// walls, nodes. `bounds` is the visible box, `scale` pixels per unit.
fn draw_panel<DB: DrawingBackend>(
    chart: &mut AxesChart<'_, DB>,
    panel: &MeshPanel,
    field: Option<(f64, f64)>,
    bounds: [f64; 4],
    scale: f64,
) -> PlotResult
where
    DB::ErrorType: 'static,
{
    let [x0, x1, ..] = bounds;
    let clipped = |a: Pt, b: Pt| clip_segment(a, b, bounds);
    let span = x1 - x0;
    let wall_segments: Vec<(Pt, Pt)> = panel
        .walls
        .iter()
        .map(|w| match *w {
            Wall::Floor(y) => ((x0 - span, y), (x1 + span, y)),
            Wall::Ceiling(y) => ((x1 + span, y), (x0 - span, y)),
            Wall::Segment { from, to } => ((from[0], from[1]), (to[0], to[1])),
        })
        .collect();

    // Hatching first, so that bodies cover it.
    let hatch_style = RGBColor(90, 90, 90).stroke_width(1);
    for &(a, b) in &wall_segments {
        let lines = hatch(a, b, 8.0 / scale, 12.0 / scale);
        chart.draw_series(
            lines
                .into_iter()
                .filter_map(|(p, q)| clipped(p, q))
                .map(|(p, q)| PathElement::new(vec![p, q], hatch_style)),
        )?;
    }

    let finite = |e: &[[f64; 2]; 4]| e.iter().all(|p| p[0].is_finite() && p[1].is_finite());
    let outline = |e: &[[f64; 2]; 4]| -> Vec<Pt> {
        let mut v: Vec<Pt> = e.iter().map(|p| (p[0], p[1])).collect();
        v.push(v[0]);
        v
    };
    let reference_style = RGBColor(175, 175, 175).stroke_width(1);
    chart.draw_series(
        panel
            .reference
            .iter()
            .filter(|e| finite(e))
            .map(|e| PathElement::new(outline(e), reference_style)),
    )?;
    let fill = |k: usize| -> RGBColor {
        match (field, panel.field.get(k)) {
            (Some((lo, hi)), Some(&v)) if v.is_finite() => viridis((v - lo) / (hi - lo)).c(),
            (Some(_), Some(_)) => RGBColor(160, 160, 160),
            _ => RGBColor(198, 219, 239),
        }
    };
    chart.draw_series(
        panel
            .elements
            .iter()
            .enumerate()
            .filter(|(_, e)| finite(e))
            .map(|(k, e)| Polygon::new(outline(e), fill(k).filled())),
    )?;
    let edge = if panel.field.is_empty() {
        RGBColor(40, 70, 110).stroke_width(1)
    } else {
        RGBColor(30, 30, 30).mix(0.55).stroke_width(1)
    };
    chart.draw_series(
        panel
            .elements
            .iter()
            .filter(|e| finite(e))
            .map(|e| PathElement::new(outline(e), edge)),
    )?;
    let wall_style = RGBColor(40, 40, 40).stroke_width(3);
    chart.draw_series(
        wall_segments
            .iter()
            .filter_map(|&(a, b)| clipped(a, b))
            .map(|(a, b)| PathElement::new(vec![a, b], wall_style)),
    )?;
    let inside = |p: &[f64; 2]| {
        p[0] >= bounds[0] && p[0] <= bounds[1] && p[1] >= bounds[2] && p[1] <= bounds[3]
    };
    for node in panel.nodes.iter().filter(|n| inside(&n.at)) {
        let c = (node.at[0], node.at[1]);
        chart.draw_series([
            Circle::new(c, NODE_RADIUS, node.color.c().filled()),
            Circle::new(c, NODE_RADIUS, RGBColor(0, 0, 0).stroke_width(1)),
        ])?;
    }
    Ok(())
}

/// Draws the colour bar in the right strip, its bar spanning the pixel rows
/// `top..bottom` of the strip.
fn draw_colorbar<DB: DrawingBackend>(
    strip: &DrawingArea<DB, Shift>,
    l: &MeshLayout,
    label: &str,
    (lo, hi): (f64, f64),
    (top, bottom): (u32, u32),
) -> PlotResult
where
    DB::ErrorType: 'static,
{
    let (sw, sh) = strip.dim_in_pixel();
    let bottom = bottom.max(top + 40).min(sh);
    let bar_h = bottom.saturating_sub(top);
    let ny = ((bar_h / 45) as usize).clamp(3, 8);
    let margin_right = sw.saturating_sub(12 + COLORBAR_W + l.colorbar_ticks_w);
    let mut chart = ChartBuilder::on(strip)
        .margin_top(top)
        .margin_bottom(sh - bottom)
        .margin_left(12)
        .margin_right(margin_right)
        .right_y_label_area_size(l.colorbar_ticks_w)
        .build_cartesian_2d(
            Axis::new((0.0, 1.0), Scale::Linear, 2),
            Axis::new((lo, hi), Scale::Linear, ny),
        )?;
    // Slightly wider than the range: the last pixel column is then filled
    // too (the axis line is drawn over the excess).
    let steps = 128;
    chart.draw_series((0..steps).map(|k| {
        let a = lo + (hi - lo) * k as f64 / steps as f64;
        let b = lo + (hi - lo) * (k + 1) as f64 / steps as f64;
        Rectangle::new(
            [(0.0, a), (1.05, b)],
            viridis((k as f64 + 0.5) / steps as f64).c().filled(),
        )
    }))?;
    chart
        .configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .y_labels(ny)
        .axis_style(AXIS_COLOR.stroke_width(1))
        .label_style(text_style(TICK_PX))
        .set_all_tick_mark_size(TICK_MARK)
        .draw()?;
    close_frame_left(&chart.plotting_area().strip_coord_spec())?;
    if !label.is_empty() {
        // Read from bottom to top, right of the tick labels.
        let x = (12 + COLORBAR_W + l.colorbar_ticks_w + l.colorbar_label_w / 2) as i32;
        strip.draw(&Text::new(
            label.to_string(),
            (x, ((top + bottom) / 2) as i32),
            text_style(LABEL_PX)
                .transform(FontTransform::Rotate270)
                .pos(Pos::new(HPos::Center, VPos::Center)),
        ))?;
    }
    Ok(())
}

/// Draws legend entries side by side, centred on `center_x`, vertically
/// centred on `y`.
fn draw_legend_row<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[(&str, Swatch)],
    center_x: i32,
    y: i32,
) -> PlotResult
where
    DB::ErrorType: 'static,
{
    const SPACING: i32 = 28;
    let widths: Vec<i32> = entries
        .iter()
        .map(|(t, _)| LEGEND_SAMPLE + LEGEND_GAP + text_width(t, LEGEND_PX) as i32)
        .collect();
    let total = widths.iter().sum::<i32>() + SPACING * (entries.len() as i32 - 1).max(0);
    let mut x = center_x - total / 2;
    for ((label, swatch), w) in entries.iter().zip(widths) {
        draw_swatch(area, *swatch, (x, y))?;
        area.draw(&Text::new(
            label.to_string(),
            (x + LEGEND_SAMPLE + LEGEND_GAP, y),
            text_style(LEGEND_PX).pos(Pos::new(HPos::Left, VPos::Center)),
        ))?;
        x += w + SPACING;
    }
    Ok(())
}
