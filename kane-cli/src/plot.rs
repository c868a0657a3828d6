//! Line plots (SVG) shared by the example commands.

use plotters::prelude::*;
use std::path::Path;

/// Plot `series` against `t` into an SVG file at `path`, titled `title`.
pub fn lines(
    path: &Path,
    title: &str,
    t: &[f64],
    series: &[(&str, Vec<f64>)],
) -> Result<(), Box<dyn std::error::Error>> {
    let root = SVGBackend::new(path, (900, 420)).into_drawing_area();
    root.fill(&WHITE)?;
    let (lo, hi) = series
        .iter()
        .flat_map(|(_, v)| v.iter())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| (a.min(x), b.max(x)));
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
        chart
            .draw_series(LineSeries::new(t.iter().copied().zip(v.iter().copied()), c.stroke_width(2)))?
            .label(*name)
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], c.stroke_width(2)));
    }
    chart.configure_series_labels().background_style(WHITE.mix(0.8)).border_style(BLACK).draw()?;
    root.present()?;
    Ok(())
}

/// The whole decades around `[lo, hi]`, a little wider so that the end decades' ticks fall
/// inside the axis and are labelled too.
fn decades(lo: f64, hi: f64) -> (f64, f64) {
    let (below, above) = (10f64.powf(lo.log10().floor()), 10f64.powf(hi.log10().ceil()));
    (below * 0.8, above.max(10.0 * below) * 1.25)
}

/// A log axis's tick as a person writes it, decades only: `1e-5`, never the floating-point
/// noise `9.99999999999e-5`; the ticks between decades (2e-3, 3e-3, ...) stay unlabelled
/// grid lines, so labels never crowd.
fn tick(v: f64) -> String {
    let decade = v.log10().round();
    if (v / 10f64.powf(decade) - 1.0).abs() < 1e-6 { format!("1e{decade}") } else { String::new() }
}

/// A log-log plot into an SVG file at `path`: one line with markers per `(label, points)`.
pub fn loglog(
    path: &Path,
    title: &str,
    x_desc: &str,
    y_desc: &str,
    series: &[(&str, Vec<(f64, f64)>)],
) -> Result<(), Box<dyn std::error::Error>> {
    let root = SVGBackend::new(path, (800, 500)).into_drawing_area();
    root.fill(&WHITE)?;
    let pts = || series.iter().flat_map(|(_, v)| v.iter()).filter(|p| p.0 > 0.0 && p.1 > 0.0);
    let (xmin, xmax) = pts().fold((f64::INFINITY, 0.0f64), |(a, b), p| (a.min(p.0), b.max(p.0)));
    let (ymin, ymax) = pts().fold((f64::INFINITY, 0.0f64), |(a, b), p| (a.min(p.1), b.max(p.1)));
    let (x, y) = (decades(xmin, xmax), decades(ymin, ymax));
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 20))
        .margin(12)
        .margin_right(28)
        .x_label_area_size(40)
        .y_label_area_size(64)
        .build_cartesian_2d((x.0..x.1).log_scale(), (y.0..y.1).log_scale())?;
    chart
        .configure_mesh()
        .x_desc(x_desc)
        .y_desc(y_desc)
        .x_labels(30)
        .y_labels(30)
        .light_line_style(BLACK.mix(0.03))
        .x_label_formatter(&|v| tick(*v))
        .y_label_formatter(&|v| tick(*v))
        .draw()?;
    let colors = [RED, BLUE, GREEN, MAGENTA, BLACK, CYAN];
    for (k, (label, v)) in series.iter().enumerate() {
        let c = colors[k % colors.len()];
        let v: Vec<(f64, f64)> = v.iter().copied().filter(|p| p.0 > 0.0 && p.1 > 0.0).collect();
        chart
            .draw_series(LineSeries::new(v.clone(), c.stroke_width(2)))?
            .label(*label)
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], c.stroke_width(2)));
        chart.draw_series(v.into_iter().map(|p| Circle::new(p, 3, c.filled())))?;
    }
    chart.configure_series_labels().background_style(WHITE.mix(0.8)).border_style(BLACK).draw()?;
    root.present()?;
    Ok(())
}

#[cfg(test)]
mod tests {
    /// Log ticks are written as people write them, every decade of the data labelled: the
    /// four-bar's plot once said `9.99999999999e-5` and labelled its time axis twice.
    #[test]
    fn log_ticks_read_as_decades() {
        let path = std::env::temp_dir().join(format!("kane-loglog-{}.svg", std::process::id()));
        let rk4: Vec<(f64, f64)> = (0..8).map(|k| (1.5e-4 * 2f64.powi(k), 0.4 * 10f64.powi(-k))).collect();
        super::loglog(&path, "ticks", "wall time [s]", "error", &[("rk4", rk4)]).unwrap();
        let svg = std::fs::read_to_string(&path).unwrap();
        std::fs::remove_file(&path).ok();
        // The texts of the SVG's <text> elements.
        let texts: Vec<&str> =
            svg.split("<text").skip(1).filter_map(|t| Some(t.split_once('>')?.1.split('<').next()?.trim())).collect();
        assert!(!texts.iter().any(|t| t.contains("9999")), "floating-point noise in a tick label: {texts:?}");
        for decade in ["1e-4", "1e-3", "1e-2", "1e-8", "1e-5", "1e-1", "1e0"] {
            assert!(texts.contains(&decade), "decade {decade} is not labelled: {texts:?}");
        }
        assert!(!texts.contains(&"2e-3"), "ticks between decades are labelled: {texts:?}");
    }
}
