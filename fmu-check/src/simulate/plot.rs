//! The `--plot` PNG of a cross-check: one panel per output, the band (the
//! green area), the reference (black) and the result (blue), the samples
//! outside the band in red.

use super::band::{Band, Verdict};
use anyhow::{anyhow, Result};
use plotters::prelude::*;
use std::path::Path;

/// What one panel shows.
pub struct Panel<'a> {
    /// The output's name.
    pub name: &'a str,
    /// Its band.
    pub band: &'a Band,
    /// The result's times and values.
    pub result: (&'a [f64], &'a [f64]),
    /// The band's verdict on the result.
    pub verdict: &'a Verdict,
}

const PANEL_HEIGHT: u32 = 260;
const WIDTH: u32 = 1000;

/// The font of the labels, built in (no system font is needed).
fn register_font() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        let _ = plotters::style::register_font(
            "sans-serif",
            FontStyle::Normal,
            dejavu::sans::regular(),
        );
    });
}

/// Writes the panels into the PNG `path`, one under the other.
pub fn plot(path: &Path, panels: &[Panel<'_>]) -> Result<()> {
    register_font();
    let err = |e: &dyn std::fmt::Display| anyhow!("plotting {}: {e}", path.display());
    let height = PANEL_HEIGHT * panels.len().max(1) as u32;
    let root = BitMapBackend::new(path, (WIDTH, height)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(&e))?;
    for (area, panel) in root
        .split_evenly((panels.len().max(1), 1))
        .iter()
        .zip(panels)
    {
        draw(area, panel).map_err(|e| err(&e))?;
    }
    root.present().map_err(|e| err(&e))
}

type Area<'a> = DrawingArea<BitMapBackend<'a>, plotters::coord::Shift>;

fn draw(area: &Area<'_>, panel: &Panel<'_>) -> Result<(), String> {
    let err = |e: &dyn std::fmt::Display| e.to_string();
    let band = panel.band;
    let (t, y) = panel.result;
    let finite = |v: &&f64| v.is_finite();
    let values = band.lower.iter().chain(&band.upper).chain(y).filter(finite);
    let (low, high) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &v| {
        (l.min(v), h.max(v))
    });
    let margin = ((high - low) * 0.05).max(1e-12);
    let x_range = band.time[0]..band.time[band.time.len() - 1];
    let caption = match panel.verdict.first {
        Some(first) => format!(
            "{}: outside the band from t = {} ({} of {} samples)",
            panel.name, first.time, panel.verdict.outside, panel.verdict.samples
        ),
        None => format!("{}: within the band", panel.name),
    };
    let mut chart = ChartBuilder::on(area)
        .caption(caption, ("sans-serif", 18))
        .margin(8)
        .x_label_area_size(28)
        .y_label_area_size(70)
        .build_cartesian_2d(x_range, (low - margin)..(high + margin))
        .map_err(|e| err(&e))?;
    chart
        .configure_mesh()
        .x_desc("time")
        .label_style(("sans-serif", 13))
        .draw()
        .map_err(|e| err(&e))?;
    let green = RGBColor(0, 128, 0);
    let upper = band.time.iter().zip(&band.upper).map(|(&t, &u)| (t, u));
    let lower = band
        .time
        .iter()
        .zip(&band.lower)
        .rev()
        .map(|(&t, &l)| (t, l));
    let band_fill = green.mix(0.15).filled();
    chart
        .draw_series(std::iter::once(Polygon::new(
            upper.chain(lower).collect::<Vec<_>>(),
            band_fill,
        )))
        .map_err(|e| err(&e))?
        .label("band")
        .legend(move |(x, y)| Rectangle::new([(x, y - 5), (x + 20, y + 5)], band_fill));
    let reference = band.time.iter().zip(&band.reference).map(|(&t, &r)| (t, r));
    chart
        .draw_series(LineSeries::new(reference, BLACK.stroke_width(1)))
        .map_err(|e| err(&e))?
        .label("reference")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK.stroke_width(1)));
    let result = t.iter().zip(y).filter(|(_, v)| v.is_finite());
    let blue = RGBColor(31, 119, 180);
    chart
        .draw_series(LineSeries::new(
            result.clone().map(|(&t, &v)| (t, v)),
            blue.stroke_width(2),
        ))
        .map_err(|e| err(&e))?
        .label("result")
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], blue.stroke_width(2)));
    let outside = result.filter(|(&t, &v)| band.judges(t) && !band.contains(t, v));
    chart
        .draw_series(outside.map(|(&t, &v)| Circle::new((t, v), 3, RED.filled())))
        .map_err(|e| err(&e))?
        .label("outside the band")
        .legend(|(x, y)| Circle::new((x + 10, y), 3, RED.filled()));
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .label_font(("sans-serif", 13))
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK.mix(0.3))
        .draw()
        .map_err(|e| err(&e))
}
