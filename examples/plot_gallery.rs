//! Draws one figure of each kind that the examples use, from synthetic data,
//! into `out/plot_gallery/` (SVG and PNG). It is the smoke test and the
//! showcase of `examples/common/plot.rs`: run it and look at the pictures.
//!
//! ```sh
//! cargo run --release --example plot_gallery
//! ```

mod common;

use std::error::Error;
use std::path::Path;

use common::plot::{
    line_chart, mesh_panels, status_legend, status_map, CellStatus, LegendPos, LineChart,
    LineStyle, MeshFigure, MeshPanel, NodeMark, Rgb, Scale, Series, StatusMap, Wall,
};

/// A small deterministic pseudo-random generator (no dependency needed).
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

fn main() -> Result<(), Box<dyn Error>> {
    let out = Path::new("out/plot_gallery");
    lines(out)?;
    edge_cases(out)?;
    statuses(out)?;
    meshes(out)?;
    robustness(&out.join("robustness"))?;
    println!("figures written to {}", out.display());
    Ok(())
}

/// Four curves in the four line styles.
fn lines(out: &Path) -> Result<(), Box<dyn Error>> {
    let t: Vec<f64> = (0..=400).map(|k| k as f64 * 0.05).collect(); // ms
    let curve = |f: &dyn Fn(f64) -> f64| t.iter().map(|&t| (t, f(t))).collect::<Vec<_>>();
    let sampled: Vec<(f64, f64)> = (0..=20)
        .map(|k| {
            let t = k as f64;
            (t, 0.8 * (-0.12 * t).exp() * (0.9 * t).cos())
        })
        .collect();
    line_chart(
        &out.join("line_chart"),
        &LineChart {
            title: "Displacement of three points of a vibrating bar",
            x_label: "time (ms)",
            y_label: "displacement (mm)",
            series: vec![
                Series::new("x = 0 (computed)", curve(&|t| (0.9 * t).sin())),
                Series::new("x = L/2 (computed)", curve(&|t| 0.6 * (0.9 * t).cos()))
                    .with_style(LineStyle::Dashed),
                Series::new("x = L (exact)", curve(&|t| 0.4 * (1.8 * t).sin()))
                    .with_style(LineStyle::Dotted)
                    .with_color(Rgb(0, 0, 0)),
                Series::new("damped, every 1 ms", sampled).with_style(LineStyle::Markers),
            ],
            ..LineChart::default()
        },
    )?;
    Ok(())
}

/// Tiny values, constant data, a log-log convergence plot.
fn edge_cases(out: &Path) -> Result<(), Box<dyn Error>> {
    // Time in seconds of order 1e-4 and values of order 1e-6: the tick
    // labels must stay short.
    let tiny: Vec<(f64, f64)> = (0..=100)
        .map(|k| {
            let t = k as f64 * 2e-6;
            (t, 3e-6 * (t / 2e-5).sin())
        })
        .collect();
    let constant: Vec<(f64, f64)> = (0..=10).map(|k| (k as f64 * 2e-6, 1.5e-6)).collect();
    line_chart(
        &out.join("small_values"),
        &LineChart {
            title: "Small values in SI units",
            x_label: "time (s)",
            y_label: "gap (m)",
            series: vec![
                Series::new("gap", tiny),
                Series::new("constant", constant).with_style(LineStyle::Dashed),
            ],
            legend: LegendPos::LowerLeft,
            ..LineChart::default()
        },
    )?;
    let flat: Vec<(f64, f64)> = (0..=50).map(|k| (k as f64, 2.0)).collect();
    line_chart(
        &out.join("constant"),
        &LineChart {
            title: "Constant data",
            x_label: "step",
            y_label: "energy (J)",
            series: vec![Series::new("total energy", flat)],
            ..LineChart::default()
        },
    )?;
    let dts = [1e-3, 5e-4, 2.5e-4, 1.25e-4, 6.25e-5, 3.125e-5];
    let err1: Vec<(f64, f64)> = dts.iter().map(|&h| (h, 30.0 * h)).collect();
    let err2: Vec<(f64, f64)> = dts.iter().map(|&h| (h, 4e3 * h * h)).collect();
    line_chart(
        &out.join("convergence"),
        &LineChart {
            title: "Error against time step",
            x_label: "time step Δt (s)",
            y_label: "max displacement error (m)",
            series: vec![
                Series::new("first order", err1).with_style(LineStyle::LineAndMarkers),
                Series::new("second order", err2).with_style(LineStyle::LineAndMarkers),
            ],
            x_scale: Scale::Log,
            y_scale: Scale::Log,
            ..LineChart::default()
        },
    )?;
    Ok(())
}

/// Contact spreading from the middle of a contact surface, sticking in the
/// centre and slipping at the edges, with some noise.
fn statuses(out: &Path) -> Result<(), Box<dyn Error>> {
    let pairs = 24;
    let steps = 300;
    let dt = 0.02; // ms
    let mut rng = Lcg(7);
    let times: Vec<f64> = (1..=steps).map(|k| k as f64 * dt).collect();
    let status: Vec<Vec<CellStatus>> = times
        .iter()
        .map(|&t| {
            let radius = (t / 4.0 * pairs as f64 / 2.0).min(pairs as f64 / 2.0 + 1.0)
                * if t > 4.5 {
                    ((6.0 - t) / 1.5).max(0.0)
                } else {
                    1.0
                };
            (0..pairs)
                .map(|j| {
                    let d = (j as f64 + 0.5 - pairs as f64 / 2.0).abs();
                    let noise = rng.next();
                    if d > radius || noise < 0.02 {
                        CellStatus::Open
                    } else if d > 0.6 * radius || noise > 0.97 {
                        CellStatus::Slip
                    } else {
                        CellStatus::Stick
                    }
                })
                .collect()
        })
        .collect();
    status_map(
        &out.join("status_map"),
        &StatusMap {
            title: "Contact status of the pairs along the contact surface",
            x_label: "time (ms)",
            y_label: "contact pair",
            start_time: 0.0,
            times: &times,
            status: &status,
            ..StatusMap::default()
        },
    )?;
    Ok(())
}

/// A block on a rigid floor sheared progressively, in three panels.
fn meshes(out: &Path) -> Result<(), Box<dyn Error>> {
    let (length, height) = (1.0, 0.25); // m
    let (nx, ny) = (16, 4);
    let node = |i: usize, j: usize| [length * i as f64 / nx as f64, height * j as f64 / ny as f64];
    let quads = |map: &dyn Fn([f64; 2]) -> [f64; 2]| {
        let mut v = Vec::new();
        for j in 0..ny {
            for i in 0..nx {
                v.push([
                    map(node(i, j)),
                    map(node(i + 1, j)),
                    map(node(i + 1, j + 1)),
                    map(node(i, j + 1)),
                ]);
            }
        }
        v
    };
    let undeformed = quads(&|p| p);
    let mut panels = Vec::new();
    for (k, &t) in [0.01, 0.03, 0.05].iter().enumerate() {
        let shear = 0.6 * t / 0.05;
        let map = |[x, y]: [f64; 2]| {
            let s = y / height;
            [
                x + shear * height * s * s,
                y * (1.0 - 0.15 * shear * (1.0 - x)),
            ]
        };
        let elements = quads(&map);
        let field: Vec<f64> = (0..ny)
            .flat_map(|j| (0..nx).map(move |i| (i, j)))
            .map(|(i, j)| {
                let x = (i as f64 + 0.5) / nx as f64;
                let y = (j as f64 + 0.5) / ny as f64;
                -(40.0 * shear) * (1.0 - 0.7 * y) * (0.3 + (std::f64::consts::PI * x).sin())
            })
            .collect();
        let nodes: Vec<NodeMark> = (0..=nx)
            .map(|i| {
                let at = map(node(i, 0));
                let status = if k == 0 {
                    CellStatus::Stick
                } else if (i as f64) < nx as f64 * (0.2 + 0.3 * k as f64) {
                    CellStatus::Slip
                } else if i == nx && k == 2 {
                    CellStatus::Open
                } else {
                    CellStatus::Stick
                };
                NodeMark::status(at, status)
            })
            .collect();
        panels.push(MeshPanel {
            title: format!("t = {t:.2} s"),
            elements,
            field,
            reference: undeformed.clone(),
            nodes,
            walls: vec![Wall::Floor(0.0)],
        });
    }
    mesh_panels(
        &out.join("mesh_panels"),
        &MeshFigure {
            title: "Sheared block on a rigid floor",
            x_label: "x (m)",
            y_label: "y (m)",
            panels,
            same_scale: true,
            field_label: "stress σxx (MPa)",
            node_legend: status_legend(),
            ..MeshFigure::default()
        },
    )?;

    // Panels of different sizes on one scale in a 2 x 2 grid, no field.
    let squares: Vec<MeshPanel> = [0.5, 1.0, 1.5, 2.0]
        .iter()
        .map(|&size| {
            let s = size / 2.0;
            let mut elements = Vec::new();
            for j in 0..2 {
                for i in 0..2 {
                    let (x, y) = (i as f64 * s, j as f64 * s);
                    elements.push([[x, y], [x + s, y], [x + s, y + s], [x, y + s]]);
                }
            }
            MeshPanel {
                title: format!("side {size} m"),
                elements,
                walls: vec![Wall::Segment {
                    from: [-0.1, -0.1],
                    to: [size + 0.1, -0.1],
                }],
                ..MeshPanel::default()
            }
        })
        .collect();
    mesh_panels(
        &out.join("mesh_grid"),
        &MeshFigure {
            title: "Squares on one scale",
            x_label: "x (m)",
            y_label: "y (m)",
            panels: squares,
            columns: 2,
            same_scale: true,
            width: 900,
            ..MeshFigure::default()
        },
    )?;
    Ok(())
}

/// Degenerate input must still give a figure, invalid input an error, and
/// neither a panic.
fn robustness(out: &Path) -> Result<(), Box<dyn Error>> {
    // Valid but degenerate.
    line_chart(&out.join("no_series"), &LineChart::default())?;
    let gappy = vec![
        (0.0, 1.0),
        (1.0, f64::NAN),
        (2.0, 2.0),
        (3.0, 3.0),
        (f64::INFINITY, 1.0),
        (4.0, -1.0),
        (5.0, 0.5),
    ];
    line_chart(
        &out.join("gaps_and_clipping"),
        &LineChart {
            title: "Gaps at NaN, clipped to the given ranges",
            x_label: "x (m)",
            y_label: "y (m)",
            series: vec![
                Series::new("with gaps", gappy.clone()).with_style(LineStyle::LineAndMarkers),
                Series::new("one point", vec![(2.5, 0.0)]).with_style(LineStyle::Markers),
            ],
            x_range: Some((0.5, 4.5)),
            y_range: Some((0.0, 2.5)),
            ..LineChart::default()
        },
    )?;
    line_chart(
        &out.join("log_with_nonpositive"),
        &LineChart {
            series: vec![Series::new("y", gappy.clone())],
            y_scale: Scale::Log,
            ..LineChart::default()
        },
    )?;
    status_map(&out.join("empty_status"), &StatusMap::default())?;
    let empty_panel = MeshPanel {
        title: "empty".into(),
        ..MeshPanel::default()
    };
    let square = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
    let constant_field = MeshPanel {
        title: "constant field, one NaN".into(),
        elements: vec![square, square.map(|[x, y]| [x + 1.0, y])],
        field: vec![f64::NAN, 3.0],
        ..MeshPanel::default()
    };
    mesh_panels(
        &out.join("degenerate_meshes"),
        &MeshFigure {
            panels: vec![empty_panel, constant_field],
            same_scale: false,
            ..MeshFigure::default()
        },
    )?;

    // Invalid: each must be refused with an error.
    let refused = [
        line_chart(
            &out.join("bad"),
            &LineChart {
                x_range: Some((1.0, 0.0)),
                ..LineChart::default()
            },
        ),
        line_chart(
            &out.join("bad"),
            &LineChart {
                y_range: Some((0.0, 1.0)),
                y_scale: Scale::Log,
                ..LineChart::default()
            },
        ),
        status_map(
            &out.join("bad"),
            &StatusMap {
                times: &[1.0, 2.0],
                status: &[vec![CellStatus::Open]],
                ..StatusMap::default()
            },
        ),
        status_map(
            &out.join("bad"),
            &StatusMap {
                times: &[2.0, 1.0],
                status: &[vec![], vec![]],
                ..StatusMap::default()
            },
        ),
        mesh_panels(&out.join("bad"), &MeshFigure::default()),
        mesh_panels(
            &out.join("bad"),
            &MeshFigure {
                panels: vec![MeshPanel {
                    elements: vec![square],
                    field: vec![1.0, 2.0],
                    ..MeshPanel::default()
                }],
                ..MeshFigure::default()
            },
        ),
    ];
    for (i, result) in refused.iter().enumerate() {
        match result {
            Err(e) => println!("refused as expected: {e}"),
            Ok(()) => return Err(format!("invalid input {i} was accepted").into()),
        }
    }
    Ok(())
}
