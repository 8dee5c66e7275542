//! The report folder: `results.json` with every number, the charts and pictures, and
//! `index.html`, a self-contained page that shows which configuration wins where.

use std::fmt::Write as _;
use std::path::Path;

use serde::Serialize;

use super::reference::ReferenceInfo;
use super::{charts, images, Budget, BudgetResult, CompareError, Comparison, ConfigurationResult};
use crate::files::outputs::write_atomically;

#[derive(Serialize)]
struct Results<'a> {
    scene: &'a str,
    width: u32,
    height: u32,
    reference: &'a ReferenceInfo,
    relative_epsilon: f64,
    configurations: &'a [ConfigurationResult],
}

/// Writes the whole report into `dir` (which exists); returns the files written.
pub fn write_report(
    comparison: &Comparison,
    dir: &Path,
    slugs: &[String],
) -> Result<Vec<String>, CompareError> {
    let results = Results {
        scene: &comparison.scene,
        width: comparison.width,
        height: comparison.height,
        reference: &comparison.reference.info,
        relative_epsilon: crate::measure::RELATIVE_EPSILON,
        configurations: &comparison.results,
    };
    let json = serde_json::to_string_pretty(&results).map_err(|e| CompareError::Message(e.to_string()))?;
    write_text(&dir.join("results.json"), &json)?;
    let charts = charts::write_charts(comparison, dir)?;
    images::write_images(comparison, dir, slugs)?;
    let html = index_html(comparison, slugs, &charts);
    write_text(&dir.join("index.html"), &html)?;
    let mut files = vec![
        "index.html".to_string(),
        "results.json".into(),
        "reference.png".into(),
        "contact_sheet.png".into(),
    ];
    files.extend(charts.iter().flat_map(|c| [format!("{c}.svg"), format!("{c}.png")]));
    for slug in slugs {
        let (image, error) = images::picture_names(slug);
        files.extend([image, error]);
    }
    Ok(files)
}

fn write_text(path: &Path, text: &str) -> Result<(), CompareError> {
    write_atomically(path, |out| std::io::Write::write_all(out, text.as_bytes()))
        .map_err(|e| CompareError::io(path, e))
}

fn budget_label(budget: &Budget) -> String {
    match budget {
        Budget::Seconds(s) => format!("{s:.2} s"),
        Budget::Spp(spp) => format!("{spp} spp"),
    }
}

fn escape(text: &str) -> String {
    text.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

fn cell(budget: &BudgetResult, best: bool) -> String {
    let (open, close) = if best { ("<b>", "</b>") } else { ("", "") };
    format!(
        "<td>{open}{:.3e}{close}<br><small>[{:.2e} – {:.2e}]<br>{:.2} s, {:.0} spp<br>eff. {:.3e}</small></td>",
        budget.relmse.mean, budget.relmse.min, budget.relmse.max, budget.seconds.mean, budget.spp.mean, budget.efficiency.mean
    )
}

fn index_html(comparison: &Comparison, slugs: &[String], charts: &[String]) -> String {
    let mut html = String::new();
    let scene = escape(&comparison.scene);
    let _ = write!(
        html,
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>veach compare: {scene}</title>\n<style>\
         body{{font-family:sans-serif;margin:2em;max-width:1400px}} table{{border-collapse:collapse}} \
         td,th{{border:1px solid #bbb;padding:4px 8px;text-align:right;vertical-align:top}} th{{background:#eee}} \
         img{{max-width:100%}} figure{{display:inline-block;margin:0 1em 1em 0;vertical-align:top}}</style></head><body>\n\
         <h1>{scene}</h1>\n<p>{} × {} pixels. Reference: {} ({}). Errors are relMSE with ε = {} over all pixels and channels; \
         the bracket is the smallest and largest of the runs; efficiency is 1 / (relMSE × seconds); the best configuration of each budget is in bold.</p>\n",
        comparison.width,
        comparison.height,
        escape(&comparison.reference.info.source),
        escape(&reference_settings(&comparison.reference.info)),
        crate::measure::RELATIVE_EPSILON
    );
    html.push_str("<h2>Error and efficiency</h2>\n");
    for chart in charts {
        let _ = writeln!(html, "<figure><img src=\"{chart}.svg\" alt=\"{chart}\" width=\"900\"></figure>");
    }
    html.push_str("<h2>Figures</h2>\n<table><tr><th>configuration</th>");
    if let Some(first) = comparison.results.first() {
        for budget in &first.budgets {
            let _ = write!(html, "<th>{}</th>", budget_label(&budget.budget));
        }
    }
    html.push_str("<th>slope of relMSE against spp</th></tr>\n");
    let budget_count = comparison.results.first().map_or(0, |r| r.budgets.len());
    let best: Vec<Option<usize>> = (0..budget_count)
        .map(|b| {
            (0..comparison.results.len()).min_by(|&x, &y| {
                comparison.results[x].budgets[b]
                    .relmse
                    .mean
                    .total_cmp(&comparison.results[y].budgets[b].relmse.mean)
            })
        })
        .collect();
    for (index, result) in comparison.results.iter().enumerate() {
        let _ = write!(html, "<tr><th>{}</th>", escape(&result.label));
        for (b, budget) in result.budgets.iter().enumerate() {
            html.push_str(&cell(budget, best[b] == Some(index)));
        }
        let slope = result.error_slope.map_or("–".to_string(), |s| format!("{s:.2}"));
        let _ = writeln!(html, "<td>{slope}</td></tr>");
    }
    html.push_str("</table>\n<h2>Images at the largest budget</h2>\n<p>Each image beside its relative error |x − r| / (r + ε) \
                   (black: none, white: 100 % or more).</p>\n");
    let _ = writeln!(html, "<figure><img src=\"reference.png\" alt=\"reference\"><figcaption>reference</figcaption></figure><br>");
    for (result, slug) in comparison.results.iter().zip(slugs) {
        let (image, error) = images::picture_names(slug);
        let label = escape(&result.label);
        let _ = writeln!(
            html,
            "<figure><img src=\"{image}\" alt=\"{label}\"><figcaption>{label}</figcaption></figure>\
             <figure><img src=\"{error}\" alt=\"{label} error\"><figcaption>{label}: relative error</figcaption></figure><br>"
        );
    }
    html.push_str("<p><a href=\"contact_sheet.png\">All images on one sheet</a> · <a href=\"results.json\">every number</a></p>\n</body></html>\n");
    html
}

fn reference_settings(info: &ReferenceInfo) -> String {
    match (&info.configuration, info.spp) {
        (Some(configuration), Some(spp)) => format!("{configuration}, {spp} spp"),
        _ => "given".into(),
    }
}
