//! PNG line plots with an embedded font (no system font libraries needed).

use anyhow::{anyhow, Result};
use plotters::prelude::*;
use std::path::Path;
use std::sync::Once;

mod marks;
use marks::{draw_markers, thin_to_pixels};
pub use marks::{Band, Marker, MarkerShape};

fn register_font() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        let _ = plotters::style::register_font(
            "sans-serif",
            FontStyle::Normal,
            dejavu::sans::regular(),
        );
    });
}

/// One curve: label and points.
pub struct Series {
    pub label: String,
    pub points: Vec<(f64, f64)>,
}

pub struct LinePlot<'a> {
    pub title: &'a str,
    pub x_label: &'a str,
    pub y_label: &'a str,
    pub x_range: (f64, f64),
    pub y_range: (f64, f64),
    /// A horizontal reference line (e.g. the setpoint), dashed in dark grey
    /// on top of the curves (a curve that settles on it does not hide it).
    pub reference: Option<(f64, &'a str)>,
    /// The x axis counts (iterations): integer ticks, printed without decimals.
    pub x_integer: bool,
    /// One micrometre is as long on both axes (orbits): the shorter range is
    /// widened about its centre to fill the plot.
    pub equal_aspect: bool,
    /// Image size in pixels (of the whole image; ignored in [`panels_plot`]).
    pub size: (u32, u32),
    /// Shaded bands, drawn under the curves.
    pub bands: &'a [Band],
    /// Markers, drawn over the curves.
    pub markers: &'a [Marker],
    /// Legend entries (in black) that explain marker shapes.
    pub marker_legend: &'a [(MarkerShape, &'a str)],
    /// The title's largest font size [px].
    pub title_font_max: f64,
}

impl Default for LinePlot<'_> {
    fn default() -> Self {
        Self {
            title: "",
            x_label: "",
            y_label: "",
            x_range: (0.0, 1.0),
            y_range: (0.0, 1.0),
            reference: None,
            x_integer: false,
            equal_aspect: false,
            size: (1000, 640),
            bands: &[],
            markers: &[],
            marker_legend: &[],
            title_font_max: TITLE_FONT_MAX,
        }
    }
}

const COLOURS: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
];

const MARGIN: u32 = 16;
/// Room right of the plot for the half of the last x tick label that sticks out.
const RIGHT_MARGIN: u32 = 40;
const X_LABEL_AREA: u32 = 48;
const Y_LABEL_AREA: u32 = 72;
const TITLE_FONT_MAX: f64 = 24.0;
const TITLE_FONT_MIN: f64 = 12.0;
const LABEL_FONT: f64 = 16.0;
/// DejaVu Sans: the mean advance of a character, as a share of the font size.
const CHAR_WIDTH_PER_SIZE: f64 = 0.6;

/// The title's font size: the largest up to 24 px at which it fits the width.
pub fn title_font_size(title: &str, width_px: u32) -> f64 {
    title_font_size_up_to(title, width_px, TITLE_FONT_MAX)
}

/// The largest font size up to `max_px` at which `title` fits the width.
fn title_font_size_up_to(title: &str, width_px: u32, max_px: f64) -> f64 {
    let room = f64::from(width_px.saturating_sub(2 * MARGIN));
    let chars = title.chars().count().max(1) as f64;
    (room / (chars * CHAR_WIDTH_PER_SIZE)).clamp(TITLE_FONT_MIN, max_px.max(TITLE_FONT_MIN))
}

/// Decimals that tell apart ticks spaced about a tenth of `range` (plotters
/// steps by 1, 2 or 5 times a power of ten).
fn tick_decimals(range: (f64, f64)) -> usize {
    let raw_step = (range.1 - range.0).abs() / 10.0;
    if !(raw_step > 0.0 && raw_step.is_finite()) {
        return 1;
    }
    (-raw_step.log10().floor()).max(0.0) as usize
}

/// A tick label with `decimals` digits; never "-0" or "-0.0".
pub fn tick_label(value: f64, decimals: usize) -> String {
    let text = format!("{value:.decimals$}");
    match text.strip_prefix('-') {
        Some(rest) if rest.chars().all(|c| c == '0' || c == '.') => rest.to_owned(),
        _ => text,
    }
}

/// Widens the shorter range about its centre so that a data unit spans as
/// many pixels on both axes of a `plot_px` (width, height) area.
pub fn equal_aspect_ranges(
    x: (f64, f64),
    y: (f64, f64),
    plot_px: (u32, u32),
) -> ((f64, f64), (f64, f64)) {
    let (w, h) = (f64::from(plot_px.0.max(1)), f64::from(plot_px.1.max(1)));
    let (dx, dy) = (x.1 - x.0, y.1 - y.0);
    let units_per_px = (dx / w).max(dy / h);
    let widen = |r: (f64, f64), px: f64| {
        let (centre, half) = (0.5 * (r.0 + r.1), 0.5 * units_per_px * px);
        (centre - half, centre + half)
    };
    (widen(x, w), widen(y, h))
}

/// Where the legend covers the fewest data: the corner, of the four, whose
/// box of `legend_share` (width, height, as shares of the plot) holds the
/// fewest points of the curves (segments sampled, so a line crossing a corner
/// counts). Ties go to the upper right, upper left, lower right, lower left.
pub fn legend_position(
    curves: &[&[(f64, f64)]],
    x_range: (f64, f64),
    y_range: (f64, f64),
    legend_share: (f64, f64),
) -> SeriesLabelPosition {
    let corners = [
        (SeriesLabelPosition::UpperRight, true, true),
        (SeriesLabelPosition::UpperLeft, false, true),
        (SeriesLabelPosition::LowerRight, true, false),
        (SeriesLabelPosition::LowerLeft, false, false),
    ];
    let share = |v: f64, r: (f64, f64)| (v - r.0) / (r.1 - r.0);
    let mut counts = [0usize; 4];
    let mut tally = |u: f64, v: f64| {
        for (count, (_, right, upper)) in counts.iter_mut().zip(&corners) {
            let in_x = if *right {
                u >= 1.0 - legend_share.0
            } else {
                u <= legend_share.0
            };
            let in_y = if *upper {
                v >= 1.0 - legend_share.1
            } else {
                v <= legend_share.1
            };
            *count += usize::from(in_x && in_y);
        }
    };
    for points in curves {
        if let [(x, y)] = points {
            tally(share(*x, x_range), share(*y, y_range));
        }
        for pair in points.windows(2) {
            let ((u0, v0), (u1, v1)) = (
                (share(pair[0].0, x_range), share(pair[0].1, y_range)),
                (share(pair[1].0, x_range), share(pair[1].1, y_range)),
            );
            // Samples no more than 1 % of the plot apart along the segment,
            // and the segment's end.
            let samples = ((u1 - u0).abs().max((v1 - v0).abs()) / 0.01)
                .ceil()
                .clamp(1.0, 1e4) as usize;
            for k in 0..=samples {
                let t = k as f64 / samples as f64;
                tally(u0 + t * (u1 - u0), v0 + t * (v1 - v0));
            }
        }
    }
    let best = (0..4).min_by_key(|&k| (counts[k], k)).unwrap_or(0);
    corners[best].0.clone()
}

type Area<'a> = DrawingArea<BitMapBackend<'a>, plotters::coord::Shift>;

/// One chart of a figure: its axes and its curves.
pub struct Panel<'a> {
    pub plot: LinePlot<'a>,
    pub series: &'a [Series],
}

/// A line plot, one chart filling a `plot.size` PNG.
pub fn line_plot(path: &Path, plot: &LinePlot<'_>, series: &[Series]) -> Result<()> {
    let root = open_png(path, plot.size)?;
    draw_chart(&root, plot, series).map_err(|e| anyhow!("plotting {}: {e}", path.display()))?;
    root.present()
        .map_err(|e| anyhow!("plotting {}: {e}", path.display()))
}

/// Charts side by side in one `size` PNG under a common `title` (whose
/// font is at most `title_font_max` px).
pub fn panels_plot(
    path: &Path,
    size: (u32, u32),
    title: &str,
    title_font_max: f64,
    panels: &[Panel<'_>],
) -> Result<()> {
    let err = |e: &dyn std::fmt::Display| anyhow!("plotting {}: {e}", path.display());
    let root = open_png(path, size)?;
    let title_size = title_font_size_up_to(title, size.0, title_font_max);
    let body = root
        .titled(title, ("sans-serif", title_size))
        .map_err(|e| err(&e))?;
    for (area, panel) in body
        .split_evenly((1, panels.len().max(1)))
        .iter()
        .zip(panels)
    {
        draw_chart(area, &panel.plot, panel.series).map_err(|e| err(&e))?;
    }
    root.present().map_err(|e| err(&e))
}

fn open_png(path: &Path, size: (u32, u32)) -> Result<Area<'_>> {
    register_font();
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir)?;
    }
    let root = BitMapBackend::new(path, size).into_drawing_area();
    root.fill(&WHITE)
        .map_err(|e| anyhow!("plotting {}: {e}", path.display()))?;
    Ok(root)
}

pub(crate) fn colour_of(series: Option<usize>) -> RGBColor {
    series.map_or(BLACK, |i| COLOURS[i % COLOURS.len()])
}

fn draw_chart(area: &Area<'_>, plot: &LinePlot<'_>, series: &[Series]) -> Result<(), String> {
    let err = |e: &dyn std::fmt::Display| e.to_string();
    let width = area.dim_in_pixel().0;
    let title_size = title_font_size_up_to(plot.title, width, plot.title_font_max);
    let build = |x_range: (f64, f64), y_range: (f64, f64)| {
        ChartBuilder::on(area)
            .caption(plot.title, ("sans-serif", title_size))
            .margin(MARGIN)
            .margin_right(RIGHT_MARGIN)
            .x_label_area_size(X_LABEL_AREA)
            .y_label_area_size(Y_LABEL_AREA)
            .build_cartesian_2d(x_range.0..x_range.1, y_range.0..y_range.1)
    };
    let (mut x_range, mut y_range) = (plot.x_range, plot.y_range);
    let mut chart = build(x_range, y_range).map_err(|e| err(&e))?;
    if plot.equal_aspect {
        let plot_px = chart.plotting_area().dim_in_pixel();
        (x_range, y_range) = equal_aspect_ranges(x_range, y_range, plot_px);
        chart = build(x_range, y_range).map_err(|e| err(&e))?;
    }
    draw_mesh(&mut chart, plot, x_range, y_range).map_err(|e| err(&e))?;
    let clamp_y = |y: f64| y.clamp(y_range.0, y_range.1);
    for band in plot.bands {
        let colour = colour_of(Some(band.series));
        let upper = band.points.iter().map(|&(x, _, hi)| (x, clamp_y(hi)));
        let lower = band.points.iter().rev().map(|&(x, lo, _)| (x, clamp_y(lo)));
        chart
            .draw_series(std::iter::once(Polygon::new(
                upper.chain(lower).collect::<Vec<_>>(),
                colour.mix(0.18).filled(),
            )))
            .map_err(|e| err(&e))?;
    }
    let mut labels: Vec<&str> = series.iter().map(|s| s.label.as_str()).collect();
    for (i, s) in series.iter().enumerate() {
        let colour = colour_of(Some(i));
        let points = thin_to_pixels(&s.points, |p| chart.backend_coord(p));
        chart
            .draw_series(LineSeries::new(points, colour.stroke_width(2)))
            .map_err(|e| err(&e))?
            .label(s.label.as_str())
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(2))
            });
    }
    if let Some((level, label)) = plot.reference {
        labels.push(label);
        let grey = RGBColor(60, 60, 60);
        chart
            .draw_series(DashedLineSeries::new(
                vec![(x_range.0, level), (x_range.1, level)],
                10,
                6,
                grey.stroke_width(2),
            ))
            .map_err(|e| err(&e))?
            .label(label)
            .legend(move |(x, y)| {
                plotters::element::DashedPathElement::new(
                    vec![(x, y), (x + 20, y)],
                    6,
                    4,
                    grey.stroke_width(2),
                )
            });
    }
    draw_markers(&mut chart, plot, x_range, y_range).map_err(|e| err(&e))?;
    labels.extend(plot.marker_legend.iter().map(|(_, l)| *l));
    draw_legend(&mut chart, plot, series, &labels, x_range, y_range).map_err(|e| err(&e))
}

pub(crate) type Chart<'a> = ChartContext<
    'a,
    BitMapBackend<'a>,
    Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
>;

fn draw_mesh(
    chart: &mut Chart<'_>,
    plot: &LinePlot<'_>,
    x_range: (f64, f64),
    y_range: (f64, f64),
) -> Result<(), String> {
    let (x_decimals, y_decimals) = (
        if plot.x_integer {
            0
        } else {
            tick_decimals(x_range)
        },
        tick_decimals(y_range),
    );
    let x_format = |v: &f64| tick_label(*v, x_decimals);
    let y_format = |v: &f64| tick_label(*v, y_decimals);
    let x_ticks = if plot.x_integer {
        // At most one tick per integer, so no two ticks print the same number.
        ((x_range.1 - x_range.0).floor() as usize + 1).clamp(2, 10)
    } else {
        10
    };
    chart
        .configure_mesh()
        .x_desc(plot.x_label)
        .y_desc(plot.y_label)
        .x_labels(x_ticks)
        .x_label_formatter(&x_format)
        .y_label_formatter(&y_format)
        .label_style(("sans-serif", LABEL_FONT))
        .draw()
        .map_err(|e| e.to_string())
}

fn draw_legend(
    chart: &mut Chart<'_>,
    plot: &LinePlot<'_>,
    series: &[Series],
    labels: &[&str],
    x_range: (f64, f64),
    y_range: (f64, f64),
) -> Result<(), String> {
    let plot_px = chart.plotting_area().dim_in_pixel();
    let longest = labels.iter().map(|l| l.chars().count()).max().unwrap_or(0) as f64;
    let legend_px = (
        longest * LABEL_FONT * CHAR_WIDTH_PER_SIZE + 50.0,
        labels.len() as f64 * (LABEL_FONT + 6.0) + 20.0,
    );
    let legend_share = (
        legend_px.0 / f64::from(plot_px.0.max(1)),
        legend_px.1 / f64::from(plot_px.1.max(1)),
    );
    let reference_line: Vec<(f64, f64)> = plot.reference.map_or_else(Vec::new, |(level, _)| {
        vec![(x_range.0, level), (x_range.1, level)]
    });
    let band_edges: Vec<Vec<(f64, f64)>> = plot
        .bands
        .iter()
        .flat_map(|b| {
            [
                b.points.iter().map(|p| (p.0, p.1)).collect(),
                b.points.iter().map(|p| (p.0, p.2)).collect(),
            ]
        })
        .collect();
    let marker_points: Vec<[(f64, f64); 1]> = plot.markers.iter().map(|m| [m.at]).collect();
    let mut curves: Vec<&[(f64, f64)]> = series.iter().map(|s| s.points.as_slice()).collect();
    curves.push(&reference_line);
    curves.extend(band_edges.iter().map(Vec::as_slice));
    curves.extend(marker_points.iter().map(|p| p.as_slice()));
    let position = legend_position(&curves, x_range, y_range, legend_share);
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.9))
        .border_style(BLACK)
        .label_font(("sans-serif", LABEL_FONT))
        .position(position)
        .draw()
        .map_err(|e| e.to_string())
}

/// Keeps at most `max_points` evenly spaced samples, for a lighter plot.
pub fn decimate(x: &[f64], y: &[f64], max_points: usize) -> Vec<(f64, f64)> {
    let stride = (x.len() / max_points.max(1)).max(1);
    x.iter()
        .zip(y)
        .step_by(stride)
        .map(|(&a, &b)| (a, b))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tick_labels_never_print_negative_zero() {
        assert_eq!(tick_label(-0.0, 1), "0.0");
        assert_eq!(tick_label(-0.04, 1), "0.0");
        assert_eq!(tick_label(-1e-17, 0), "0");
        assert_eq!(tick_label(-0.5, 1), "-0.5");
        assert_eq!(tick_decimals((0.0, 1200.0)), 0);
        assert_eq!(tick_decimals((0.0, 1.0)), 1);
        assert_eq!(tick_decimals((-0.2, 0.2)), 2);
    }

    #[test]
    fn a_long_title_gets_a_smaller_font_that_fits() {
        let long = "Load capacity, D = 50 mm, L = 50 mm, C = 0.1 mm, 200 rpm, 0.042 Pa s, no field (paper Figure 9)";
        let size = title_font_size(long, 1000);
        assert!(size < TITLE_FONT_MAX);
        assert!(long.len() as f64 * size * CHAR_WIDTH_PER_SIZE <= f64::from(1000 - 2 * MARGIN));
        assert_eq!(title_font_size("short", 1000), TITLE_FONT_MAX);
    }

    #[test]
    fn equal_aspect_gives_both_axes_the_same_scale() {
        let (x, y) = equal_aspect_ranges((0.0, 50.0), (-47.0, 0.0), (800, 400));
        let (sx, sy) = ((x.1 - x.0) / 800.0, (y.1 - y.0) / 400.0);
        assert!((sx - sy).abs() < 1e-12);
        // Nothing is cut off: both ranges contain the data's.
        assert!(x.0 <= 0.0 && x.1 >= 50.0 && y.0 <= -47.0 && y.1 >= 0.0);
    }

    #[test]
    fn the_legend_goes_where_there_is_no_data() {
        // A curve falling from the upper left to the lower right, as Figure 7's.
        let falling = Series {
            label: "a".into(),
            points: (0..=100).map(|k| (k as f64, 100.0 - k as f64)).collect(),
        };
        let flat_top = Series {
            label: "b".into(),
            points: (0..=100).map(|k| (k as f64, 98.0)).collect(),
        };
        let p = legend_position(
            &[&falling.points, &flat_top.points],
            (0.0, 100.0),
            (0.0, 100.0),
            (0.2, 0.2),
        );
        assert!(matches!(p, SeriesLabelPosition::LowerLeft), "{p:?}");
    }
}
