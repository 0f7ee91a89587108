//! A bitmap-backend wrapper for the PNG output of the figures: text with
//! correct glyph spacing, and anti-aliased slanted lines and circles.

use std::sync::OnceLock;

use ab_glyph::{point, Font, FontRef, PxScale, ScaleFont};
use plotters::prelude::DrawingBackend;
use plotters::style::text_anchor::{HPos, VPos};
use plotters_backend::{
    BackendColor, BackendCoord, BackendStyle, BackendTextStyle, DrawingErrorKind,
};

use super::FONT_BYTES;

/// The embedded font, parsed for [`Smooth`].
fn glyph_font() -> Option<&'static FontRef<'static>> {
    static FONT: OnceLock<Option<FontRef<'static>>> = OnceLock::new();
    FONT.get_or_init(|| FontRef::try_from_slice(FONT_BYTES).ok())
        .as_ref()
}

/// A bitmap backend wrapper that draws text, slanted lines and circles
/// itself.
///
/// plotters 0.3.7 rasterises text with ab_glyph but places each glyph
/// without its left side bearing, so letters are unevenly spaced ("tim e"),
/// and it draws lines without anti-aliasing, so curves look jagged. This
/// wrapper lays glyphs out properly (advances, kerning, bearings, sub-pixel
/// positions), draws slanted lines and circles anti-aliased (coverage from
/// the distance of each pixel centre to the shape), and passes everything
/// else (axis-aligned lines, rectangles, polygons, which must stay crisp and
/// seamless) to the wrapped backend.
pub(super) struct Smooth<B>(pub(super) B);

impl<B: DrawingBackend> Smooth<B> {
    /// Draws a shape given by its coverage of pixels: `coverage(k, x, y)` is
    /// the coverage, by part `k` of the shape, of the pixel whose centre is
    /// `(x, y)`, evaluated over the pixels of that part's box
    /// `boxes[k] = [x0, x1, y0, y1]`. Where parts overlap the larger
    /// coverage counts, so that the shape is the union of its parts.
    fn fill_coverage(
        &mut self,
        boxes: &[[f32; 4]],
        coverage: impl Fn(usize, f32, f32) -> f32,
        color: BackendColor,
    ) -> Result<(), DrawingErrorKind<B::ErrorType>> {
        let (w, h) = self.0.get_size();
        let clamp_box = |b: &[f32; 4]| {
            let x0 = b[0].floor().max(0.0) as i64;
            let x1 = (b[1].ceil() as i64).min(i64::from(w) - 1);
            let y0 = b[2].floor().max(0.0) as i64;
            let y1 = (b[3].ceil() as i64).min(i64::from(h) - 1);
            (x0, x1, y0, y1)
        };
        let (mut gx0, mut gx1, mut gy0, mut gy1) = (i64::MAX, i64::MIN, i64::MAX, i64::MIN);
        for b in boxes {
            let (x0, x1, y0, y1) = clamp_box(b);
            if x0 <= x1 && y0 <= y1 {
                gx0 = gx0.min(x0);
                gx1 = gx1.max(x1);
                gy0 = gy0.min(y0);
                gy1 = gy1.max(y1);
            }
        }
        if gx0 > gx1 {
            return Ok(());
        }
        let stride = (gx1 - gx0 + 1) as usize;
        let mut buffer = vec![0f32; stride * (gy1 - gy0 + 1) as usize];
        for (k, b) in boxes.iter().enumerate() {
            let (x0, x1, y0, y1) = clamp_box(b);
            for y in y0..=y1 {
                for x in x0..=x1 {
                    let c = coverage(k, x as f32 + 0.5, y as f32 + 0.5);
                    let cell = &mut buffer[(y - gy0) as usize * stride + (x - gx0) as usize];
                    if c > *cell {
                        *cell = c;
                    }
                }
            }
        }
        for (i, &c) in buffer.iter().enumerate() {
            if c > 1.0 / 255.0 {
                let (x, y) = (gx0 + (i % stride) as i64, gy0 + (i / stride) as i64);
                self.0.draw_pixel(
                    (x as i32, y as i32),
                    BackendColor {
                        alpha: color.alpha * f64::from(c.min(1.0)),
                        rgb: color.rgb,
                    },
                )?;
            }
        }
        Ok(())
    }
}

/// Coverage of a pixel whose centre is at distance `d` from the middle of a
/// band `half` wide on each side (a one-pixel linear ramp at the edges).
fn band(d: f32, half: f32) -> f32 {
    (half + 0.5 - d).clamp(0.0, 1.0)
}

/// Distance from `p` to the segment `a`-`b`.
fn segment_distance(p: (f32, f32), a: (f32, f32), b: (f32, f32)) -> f32 {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let len2 = dx * dx + dy * dy;
    let t = if len2 > 0.0 {
        (((p.0 - a.0) * dx + (p.1 - a.1) * dy) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (p.0 - a.0 - t * dx).hypot(p.1 - a.1 - t * dy)
}

impl<B: DrawingBackend> DrawingBackend for Smooth<B> {
    type ErrorType = B::ErrorType;

    fn get_size(&self) -> (u32, u32) {
        self.0.get_size()
    }

    fn ensure_prepared(&mut self) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.0.ensure_prepared()
    }

    fn present(&mut self) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.0.present()
    }

    fn draw_pixel(
        &mut self,
        point: BackendCoord,
        color: BackendColor,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.0.draw_pixel(point, color)
    }

    fn draw_line<S: BackendStyle>(
        &mut self,
        from: BackendCoord,
        to: BackendCoord,
        style: &S,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.draw_path([from, to], style)
    }

    fn draw_rect<S: BackendStyle>(
        &mut self,
        upper_left: BackendCoord,
        bottom_right: BackendCoord,
        style: &S,
        fill: bool,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.0.draw_rect(upper_left, bottom_right, style, fill)
    }

    fn draw_path<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        path: I,
        style: &S,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        let points: Vec<BackendCoord> = path.into_iter().collect();
        let axis_aligned = points
            .windows(2)
            .all(|w| w[0].0 == w[1].0 || w[0].1 == w[1].1);
        let width = style.stroke_width();
        if axis_aligned || width == 0 || style.color().alpha == 0.0 {
            // Already crisp, or nothing to draw.
            return self.0.draw_path(points, style);
        }
        // Round-capped segments between the pixel centres.
        let half = 0.5 * width as f32;
        let centres: Vec<(f32, f32)> = points
            .iter()
            .map(|p| (p.0 as f32 + 0.5, p.1 as f32 + 0.5))
            .collect();
        let segments: Vec<((f32, f32), (f32, f32))> =
            centres.windows(2).map(|w| (w[0], w[1])).collect();
        let reach = half + 1.0;
        let boxes: Vec<[f32; 4]> = segments
            .iter()
            .map(|(a, b)| {
                [
                    a.0.min(b.0) - reach,
                    a.0.max(b.0) + reach,
                    a.1.min(b.1) - reach,
                    a.1.max(b.1) + reach,
                ]
            })
            .collect();
        self.fill_coverage(
            &boxes,
            |k, x, y| band(segment_distance((x, y), segments[k].0, segments[k].1), half),
            style.color(),
        )
    }

    fn draw_circle<S: BackendStyle>(
        &mut self,
        center: BackendCoord,
        radius: u32,
        style: &S,
        fill: bool,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        let (cx, cy) = (center.0 as f32 + 0.5, center.1 as f32 + 0.5);
        let r = radius as f32;
        let half = 0.5 * style.stroke_width().max(1) as f32;
        let reach = r + half + 1.0;
        let boxes = [[cx - reach, cx + reach, cy - reach, cy + reach]];
        self.fill_coverage(
            &boxes,
            |_, x, y| {
                let d = (x - cx).hypot(y - cy);
                if fill {
                    band(d, r)
                } else {
                    band((d - r).abs(), half)
                }
            },
            style.color(),
        )
    }

    fn fill_polygon<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        vertices: I,
        style: &S,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.0.fill_polygon(vertices, style)
    }

    fn blit_bitmap(
        &mut self,
        pos: BackendCoord,
        size: (u32, u32),
        src: &[u8],
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.0.blit_bitmap(pos, size, src)
    }

    fn draw_text<S: BackendTextStyle>(
        &mut self,
        text: &str,
        style: &S,
        pos: BackendCoord,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        let Some(font) = glyph_font() else {
            return self.0.draw_text(text, style, pos);
        };
        let color = style.color();
        if color.alpha == 0.0 {
            return Ok(());
        }
        let scale = PxScale::from(style.size() as f32);
        let scaled = font.as_scaled(scale);
        // Lay out along a baseline at y = ascent (top of the text at 0).
        let mut caret = 0.0f32;
        let mut previous = None;
        let mut glyphs = Vec::new();
        for c in text.chars() {
            let id = scaled.glyph_id(c);
            if let Some(p) = previous {
                caret += scaled.kern(p, id);
            }
            glyphs.push((id, caret));
            caret += scaled.h_advance(id);
            previous = Some(id);
        }
        let (width, height) = (caret, scaled.ascent() - scaled.descent());
        let anchor = style.anchor();
        let dx = match anchor.h_pos {
            HPos::Left => 0.0,
            HPos::Center => -width / 2.0,
            HPos::Right => -width,
        };
        let dy = match anchor.v_pos {
            VPos::Top => 0.0,
            VPos::Center => -height / 2.0,
            VPos::Bottom => -height,
        };
        let transform = style.transform();
        let (w, h) = self.get_size();
        let mut result = Ok(());
        for (id, x) in glyphs {
            let glyph = id.with_scale_and_position(scale, point(x + dx, scaled.ascent() + dy));
            let Some(outline) = font.outline_glyph(glyph) else {
                continue;
            };
            let bounds = outline.px_bounds();
            let backend = &mut self.0;
            outline.draw(|gx, gy, coverage| {
                if result.is_err() || coverage <= 0.0 {
                    return;
                }
                let (tx, ty) = transform.transform(
                    bounds.min.x as i32 + gx as i32,
                    bounds.min.y as i32 + gy as i32,
                );
                let (px, py) = (pos.0 + tx, pos.1 + ty);
                if px >= 0 && py >= 0 && (px as u32) < w && (py as u32) < h {
                    result = backend.draw_pixel(
                        (px, py),
                        BackendColor {
                            alpha: color.alpha * f64::from(coverage.min(1.0)),
                            rgb: color.rgb,
                        },
                    );
                }
            });
            if result.is_err() {
                break;
            }
        }
        result
    }
}
