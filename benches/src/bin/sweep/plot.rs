//! The sweep's two log-log plots against N, one line per mode, as SVG.

use std::error::Error;
use std::path::Path;

use coop_planner::Mode;
use plotters::prelude::*;

use crate::tables::Row;

/// A log-log plot of `value(row)` against N, one line per mode. Text goes into the SVG as
/// `<text>` elements (plotters without its `ttf` feature loads no font).
pub fn draw(
    path: &Path,
    title: &str,
    y_label: &str,
    legend: SeriesLabelPosition,
    rows: &[Row],
    value: impl Fn(&Row) -> f64,
) -> Result<(), Box<dyn Error>> {
    let x_min = rows.iter().map(|r| r.steps).min().unwrap_or(1) as f64;
    let x_max = rows.iter().map(|r| r.steps).max().unwrap_or(10) as f64;
    let ys: Vec<f64> = rows.iter().map(&value).collect();
    let y_min = ys.iter().copied().fold(f64::INFINITY, f64::min);
    let y_max = ys.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    // Whole decades around the data.
    let y_range = 10f64.powf(y_min.log10().floor())..10f64.powf(y_max.log10().ceil() + 0.01);

    let root = SVGBackend::new(path, (800, 560)).into_drawing_area();
    root.fill(&WHITE)?;
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 22))
        .margin(16)
        .x_label_area_size(48)
        .y_label_area_size(80)
        .build_cartesian_2d((x_min * 0.8..x_max * 1.25).log_scale(), y_range.log_scale())?;
    chart
        .configure_mesh()
        .x_desc("N (steps)")
        .y_desc(y_label)
        .y_label_formatter(&|y| format!("{y:.0e}"))
        .x_label_formatter(&|x| format!("{x:.0}"))
        .draw()?;
    let colours = [
        RGBColor(200, 30, 30),
        RGBColor(230, 130, 0),
        RGBColor(150, 40, 170),
        RGBColor(30, 60, 200),
        RGBColor(0, 140, 60),
    ];
    for (mode, colour) in Mode::ALL.into_iter().zip(colours) {
        let points: Vec<(f64, f64)> = rows
            .iter()
            .filter(|r| r.mode == mode)
            .map(|r| (r.steps as f64, value(r)))
            .collect();
        chart
            .draw_series(LineSeries::new(
                points.iter().copied(),
                colour.stroke_width(2),
            ))?
            .label(mode.as_str())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], colour));
        chart.draw_series(points.iter().map(|&p| Circle::new(p, 3, colour.filled())))?;
    }
    chart
        .configure_series_labels()
        .position(legend)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()?;
    root.present()?;
    Ok(())
}
