//! Line plots (SVG) shared by the example commands.

use plotters::prelude::*;
use std::path::Path;

/// Plot `series` against `t` into an SVG file at `path`, titled `title`.
pub fn lines(path: &Path, title: &str, t: &[f64], series: &[(&str, Vec<f64>)]) -> Result<(), Box<dyn std::error::Error>> {
    let root = SVGBackend::new(path, (900, 420)).into_drawing_area();
    root.fill(&WHITE)?;
    let (lo, hi) = series.iter().flat_map(|(_, v)| v.iter()).fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| (a.min(x), b.max(x)));
    let pad = 0.05 * (hi - lo).max(1e-12);
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 20))
        .margin(12)
        .x_label_area_size(36)
        .y_label_area_size(64)
        .build_cartesian_2d(t[0]..*t.last().unwrap(), (lo - pad)..(hi + pad))?;
    chart.configure_mesh().x_desc("t [s]").draw()?;
    let colors = [RED, BLUE, GREEN, MAGENTA];
    for (k, (name, v)) in series.iter().enumerate() {
        let c = colors[k % colors.len()];
        chart.draw_series(LineSeries::new(t.iter().copied().zip(v.iter().copied()), c.stroke_width(2)))?.label(*name).legend(move |(x, y)| {
            PathElement::new(vec![(x, y), (x + 18, y)], c.stroke_width(2))
        });
    }
    chart.configure_series_labels().background_style(WHITE.mix(0.8)).border_style(BLACK).draw()?;
    root.present()?;
    Ok(())
}

