//! What the charts draw besides lines: shaded bands, markers (circles,
//! crosses, arrowheads), and the thinning of wide lines to whole pixels.

use super::{colour_of, Chart, LinePlot};
use plotters::prelude::*;

/// A shaded band about series `series` (in its colour): (x, lower, upper).
pub struct Band {
    pub series: usize,
    pub points: Vec<(f64, f64, f64)>,
}

/// The shape of a [`Marker`]; sizes are in pixels.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum MarkerShape {
    /// A hollow circle.
    Circle,
    /// A diagonal cross.
    Cross,
    /// A filled arrowhead whose tip is at the marker, pointing along
    /// `direction` (in data units: only its direction counts).
    Arrow { direction: (f64, f64) },
}

/// A point drawn on top of the curves, in the colour of series `series`
/// (black if None).
pub struct Marker {
    pub at: (f64, f64),
    pub shape: MarkerShape,
    pub series: Option<usize>,
}

/// Drops the points that fall within `MIN_SEGMENT_PX` of the last one kept
/// (the last point is always kept): plotters draws a wide line as one
/// polygon, whose sides fold into 1 px fragments where consecutive points
/// share a pixel.
pub(super) fn thin_to_pixels(
    points: &[(f64, f64)],
    to_px: impl Fn(&(f64, f64)) -> (i32, i32),
) -> Vec<(f64, f64)> {
    const MIN_SEGMENT_PX: i32 = 2;
    let mut kept: Vec<(f64, f64)> = Vec::with_capacity(points.len());
    let mut last_px: Option<(i32, i32)> = None;
    for (k, p) in points.iter().enumerate() {
        let px = to_px(p);
        let far = last_px
            .is_none_or(|q| (px.0 - q.0).pow(2) + (px.1 - q.1).pow(2) >= MIN_SEGMENT_PX.pow(2));
        if far {
            kept.push(*p);
            last_px = Some(px);
        } else if k + 1 == points.len() {
            // The end is where the curve ends: it replaces the last kept point.
            if kept.len() > 1 {
                kept.pop();
            }
            kept.push(*p);
        }
    }
    kept
}

/// The three vertices of an arrowhead with its tip at pixel `tip`, pointing
/// along the pixel direction `dir`.
fn arrowhead_px(tip: (f64, f64), dir: (f64, f64)) -> [(f64, f64); 3] {
    const LENGTH_PX: f64 = 16.0;
    const HALF_WIDTH_PX: f64 = 7.0;
    let norm = dir.0.hypot(dir.1).max(1e-12);
    let (ux, uy) = (dir.0 / norm, dir.1 / norm);
    let base = (tip.0 - LENGTH_PX * ux, tip.1 - LENGTH_PX * uy);
    [
        tip,
        (base.0 - HALF_WIDTH_PX * uy, base.1 + HALF_WIDTH_PX * ux),
        (base.0 + HALF_WIDTH_PX * uy, base.1 - HALF_WIDTH_PX * ux),
    ]
}

pub(super) fn draw_markers(
    chart: &mut Chart<'_>,
    plot: &LinePlot<'_>,
    x_range: (f64, f64),
    y_range: (f64, f64),
) -> Result<(), String> {
    let plot_px = chart.plotting_area().dim_in_pixel();
    // Data units per pixel; pixel rows run downwards.
    let per_px = (
        (x_range.1 - x_range.0) / f64::from(plot_px.0.max(1)),
        -(y_range.1 - y_range.0) / f64::from(plot_px.1.max(1)),
    );
    for m in plot.markers {
        let colour = colour_of(m.series);
        let drawn = match m.shape {
            MarkerShape::Circle => chart.draw_series(std::iter::once(Circle::new(
                m.at,
                6,
                colour.stroke_width(2),
            ))),
            MarkerShape::Cross => {
                chart.draw_series(std::iter::once(Cross::new(m.at, 7, colour.stroke_width(2))))
            }
            MarkerShape::Arrow { direction } => {
                let dir_px = (direction.0 / per_px.0, direction.1 / per_px.1);
                let vertices = arrowhead_px((0.0, 0.0), dir_px)
                    .map(|(u, v)| (m.at.0 + u * per_px.0, m.at.1 + v * per_px.1));
                chart.draw_series(std::iter::once(Polygon::new(
                    vertices.to_vec(),
                    colour.filled(),
                )))
            }
        };
        drawn.map_err(|e| e.to_string())?;
    }
    for &(shape, label) in plot.marker_legend {
        chart
            .draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())
            .map_err(|e| e.to_string())?
            .label(label)
            .legend(
                move |(x, y)| -> DynElement<'static, BitMapBackend, (i32, i32)> {
                    let c = (x + 10, y);
                    match shape {
                        MarkerShape::Circle => Circle::new(c, 6, BLACK.stroke_width(2)).into_dyn(),
                        MarkerShape::Cross => Cross::new(c, 7, BLACK.stroke_width(2)).into_dyn(),
                        MarkerShape::Arrow { .. } => {
                            let v = arrowhead_px((x as f64 + 18.0, y as f64), (1.0, 0.0))
                                .map(|(u, v)| (u.round() as i32, v.round() as i32));
                            Polygon::new(v.to_vec(), BLACK.filled()).into_dyn()
                        }
                    }
                },
            );
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wide_lines_step_at_least_two_pixels() {
        // One data unit per pixel along x: 0, 0.5, 1, ... 10.
        let points: Vec<(f64, f64)> = (0..=20).map(|k| (0.5 * k as f64, 0.0)).collect();
        let to_px = |p: &(f64, f64)| (p.0.round() as i32, p.1.round() as i32);
        let kept = thin_to_pixels(&points, to_px);
        assert_eq!(kept.first(), points.first());
        assert_eq!(kept.last(), points.last(), "the curve ends where it ends");
        for w in kept.windows(2) {
            let (a, b) = (to_px(&w[0]), to_px(&w[1]));
            assert!((b.0 - a.0).pow(2) + (b.1 - a.1).pow(2) >= 4, "{w:?}");
        }
        // A closed lap stays closed.
        let lap = [(0.0, 0.0), (5.0, 0.0), (5.0, 5.0), (0.2, 0.1), (0.0, 0.0)];
        assert_eq!(thin_to_pixels(&lap, to_px).last(), Some(&(0.0, 0.0)));
    }

    #[test]
    fn the_arrowhead_points_along_its_direction() {
        let [tip, left, right] = arrowhead_px((100.0, 50.0), (0.0, -3.0));
        assert_eq!(tip, (100.0, 50.0));
        // Pointing up the image (pixel y down): the base is below the tip.
        assert!(left.1 > tip.1 && right.1 > tip.1);
        assert!((left.1 - right.1).abs() < 1e-9 && (left.0 + right.0 - 200.0).abs() < 1e-9);
    }
}
