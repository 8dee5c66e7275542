//! The comparison's charts, as SVG and PNG: relMSE against time and against spp (log-log, one
//! line per configuration, bars from the smallest to the largest run) and efficiency.

use std::path::Path;
use std::sync::OnceLock;

use plotters::coord::Shift;
use plotters::prelude::*;

use super::{Budget, CompareError, Comparison};

/// Fonts looked for to label the PNG charts (Debian's fonts-dejavu-core first).
const FONT_FILES: &[&str] = &[
    "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf",
    "/usr/share/fonts/TTF/DejaVuSans.ttf",
    "/usr/share/fonts/truetype/liberation/LiberationSans-Regular.ttf",
];

fn register_font() -> Result<(), CompareError> {
    static REGISTERED: OnceLock<Result<(), String>> = OnceLock::new();
    REGISTERED
        .get_or_init(|| {
            let bytes = FONT_FILES.iter().find_map(|path| std::fs::read(path).ok()).ok_or_else(|| {
                "no font to label the charts with: install fonts-dejavu-core (scripts/bootstrap does)"
                    .to_string()
            })?;
            plotters::style::register_font(
                "sans-serif",
                FontStyle::Normal,
                Box::leak(bytes.into_boxed_slice()),
            )
            .map_err(|_| "the chart font could not be read".to_string())
        })
        .clone()
        .map_err(CompareError::Message)
}

/// One configuration's points: x, then mean, smallest and largest relMSE over the runs.
struct Series {
    label: String,
    points: Vec<(f64, f64, f64, f64)>,
}

fn series(comparison: &Comparison, x_of: impl Fn(&super::BudgetResult) -> f64) -> Vec<Series> {
    comparison
        .results
        .iter()
        .map(|result| Series {
            label: result.label.clone(),
            points: result
                .budgets
                .iter()
                .map(|b| (x_of(b), b.relmse.mean, b.relmse.min, b.relmse.max))
                .collect(),
        })
        .collect()
}

/// Writes `NAME.svg` and `NAME.png` for each chart into `dir`; returns the names.
pub fn write_charts(comparison: &Comparison, dir: &Path) -> Result<Vec<String>, CompareError> {
    register_font()?;
    let mut names = Vec::new();
    let equal_time =
        comparison.results.iter().flat_map(|r| &r.budgets).all(|b| matches!(b.budget, Budget::Seconds(_)));
    let by_time = series(comparison, |b| b.seconds.mean);
    let time_chart =
        Chart::Lines { title: "relMSE against render time", x_label: "time [s]", series: &by_time };
    write_both(dir, "error_vs_time", &time_chart)?;
    names.push("error_vs_time".to_string());
    let mut by_spp = series(comparison, |b| b.spp.mean);
    for (series, result) in by_spp.iter_mut().zip(&comparison.results) {
        series.label = slope_label(&series.label, result.error_slope);
    }
    let spp_chart = Chart::Lines {
        title: "relMSE against samples per pixel",
        x_label: "samples per pixel",
        series: &by_spp,
    };
    write_both(dir, "error_vs_spp", &spp_chart)?;
    names.push("error_vs_spp".to_string());
    let title = if equal_time {
        "efficiency at the largest equal-time budget"
    } else {
        "efficiency at the largest budget"
    };
    let bars: Vec<(String, f64)> = comparison
        .results
        .iter()
        .filter_map(|r| r.budgets.last().map(|b| (r.label.clone(), b.efficiency.mean)))
        .collect();
    write_both(dir, "efficiency", &Chart::Bars { title, bars: &bars })?;
    names.push("efficiency".to_string());
    Ok(names)
}

/// A configuration's label with its fitted slope, as the error-vs-spp chart's legend shows it.
fn slope_label(label: &str, slope: Option<f64>) -> String {
    match slope {
        Some(slope) => format!("{label} (slope {slope:.2})"),
        None => label.to_string(),
    }
}

const SIZE: (u32, u32) = (900, 560);

enum Chart<'a> {
    Lines { title: &'a str, x_label: &'a str, series: &'a [Series] },
    Bars { title: &'a str, bars: &'a [(String, f64)] },
}

fn draw<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, chart: &Chart) -> Result<(), String> {
    match chart {
        Chart::Lines { title, x_label, series } => line_chart(area, title, x_label, series),
        Chart::Bars { title, bars } => bar_chart(area, title, bars),
    }
}

fn write_both(dir: &Path, name: &str, chart: &Chart) -> Result<(), CompareError> {
    let chart_error = |e: String| CompareError::Message(format!("{}: {e}", dir.join(name).display()));
    let mut svg = String::new();
    {
        let area = SVGBackend::with_string(&mut svg, SIZE).into_drawing_area();
        draw(&area, chart).map_err(chart_error)?;
        area.present().map_err(|e| chart_error(e.to_string()))?;
    }
    let svg_path = dir.join(format!("{name}.svg"));
    crate::files::outputs::write_atomically(&svg_path, |out| std::io::Write::write_all(out, svg.as_bytes()))
        .map_err(|e| CompareError::io(&svg_path, e))?;
    let mut pixels = vec![0u8; (SIZE.0 * SIZE.1 * 3) as usize];
    {
        let area = BitMapBackend::with_buffer(&mut pixels, SIZE).into_drawing_area();
        draw(&area, chart).map_err(chart_error)?;
        area.present().map_err(|e| chart_error(e.to_string()))?;
    }
    let png_path = dir.join(format!("{name}.png"));
    crate::files::image_file::write_rgb8_png(&png_path, SIZE.0, SIZE.1, &pixels)
        .map_err(|e| CompareError::io(&png_path, e))
}

/// Positive bounds of `values`, widened a little so that no point sits on the frame.
fn log_range(values: impl Iterator<Item = f64>) -> std::ops::Range<f64> {
    let (lo, hi) = values
        .filter(|v| *v > 0.0 && v.is_finite())
        .fold((f64::INFINITY, 0.0f64), |(lo, hi), v| (lo.min(v), hi.max(v)));
    if !lo.is_finite() {
        return 1e-3..1.0;
    }
    let (lo, hi) = if hi > lo { (lo, hi) } else { (lo / 2.0, lo * 2.0) };
    lo / 1.3..hi * 1.3
}

fn line_chart<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    title: &str,
    x_label: &str,
    series: &[Series],
) -> Result<(), String> {
    area.fill(&WHITE).map_err(|e| e.to_string())?;
    let x_range = log_range(series.iter().flat_map(|s| s.points.iter().map(|p| p.0)));
    let y_range = log_range(series.iter().flat_map(|s| s.points.iter().flat_map(|p| [p.2, p.3])));
    let mut chart = ChartBuilder::on(area)
        .caption(title, ("sans-serif", 24))
        .margin(16)
        .x_label_area_size(48)
        .y_label_area_size(80)
        // Base 2 on x: the ladders halve their budgets, so every rung gets a label.
        .build_cartesian_2d(x_range.log_scale().base(2.0), y_range.log_scale())
        .map_err(|e| e.to_string())?;
    chart
        .configure_mesh()
        .x_desc(x_label)
        .y_desc("relMSE (ε = 0.01)")
        .label_style(("sans-serif", 15))
        .axis_desc_style(("sans-serif", 17))
        .light_line_style(BLACK.mix(0.05))
        .x_labels(6)
        .x_label_formatter(&|v| if *v >= 10.0 { format!("{v:.0}") } else { format!("{v:.2}") })
        .y_label_formatter(&|v| format!("{v:.0e}"))
        .draw()
        .map_err(|e| e.to_string())?;
    for (index, s) in series.iter().enumerate() {
        let color = Palette99::pick(index).mix(0.9);
        chart
            .draw_series(LineSeries::new(s.points.iter().map(|p| (p.0, p.1)), color.stroke_width(2)))
            .map_err(|e| e.to_string())?
            .label(s.label.as_str())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(3)));
        chart
            .draw_series(
                s.points.iter().map(|p| ErrorBar::new_vertical(p.0, p.2, p.1, p.3, color.filled(), 8)),
            )
            .map_err(|e| e.to_string())?;
        chart
            .draw_series(s.points.iter().map(|p| Circle::new((p.0, p.1), 4, color.filled())))
            .map_err(|e| e.to_string())?;
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .label_font(("sans-serif", 16))
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()
        .map_err(|e| e.to_string())
}

fn bar_chart<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    title: &str,
    bars: &[(String, f64)],
) -> Result<(), String> {
    area.fill(&WHITE).map_err(|e| e.to_string())?;
    let y_range = log_range(bars.iter().map(|b| b.1));
    let floor = y_range.start;
    let mut chart = ChartBuilder::on(area)
        .caption(title, ("sans-serif", 24))
        .margin(16)
        .x_label_area_size(48)
        .y_label_area_size(80)
        .build_cartesian_2d((0..bars.len().saturating_sub(1)).into_segmented(), y_range.log_scale())
        .map_err(|e| e.to_string())?;
    chart
        .configure_mesh()
        .disable_x_mesh()
        .x_desc("configuration")
        .y_desc("1 / (relMSE × seconds)")
        .label_style(("sans-serif", 15))
        .axis_desc_style(("sans-serif", 17))
        .x_label_formatter(&|segment| match segment {
            SegmentValue::CenterOf(i) => bars.get(*i).map(|b| b.0.clone()).unwrap_or_default(),
            _ => String::new(),
        })
        .y_label_formatter(&|v| format!("{v:.0e}"))
        .draw()
        .map_err(|e| e.to_string())?;
    chart
        .draw_series(bars.iter().enumerate().map(|(i, bar)| {
            let color = Palette99::pick(i).mix(0.9).filled();
            let mut rectangle = Rectangle::new(
                [(SegmentValue::Exact(i), floor), (SegmentValue::Exact(i + 1), bar.1.max(floor))],
                color,
            );
            rectangle.set_margin(0, 0, 14, 14);
            rectangle
        }))
        .map_err(|e| e.to_string())?;
    Ok(())
}
