//! Self-contained HTML reports: one file with inline CSS, JS and SVG, no
//! network access, that opens from `file://`.
//!
//! Every function here is a pure function of typed results (traces, their
//! summaries, the robot's [`ModelCard`], rendered SVG text) returning a
//! `String`; the CLI writes it with [`crate::trace::csv::write_atomic`].
//!
//! * [`run_page`]: the animation of the robot drawn from the traces (decimated
//!   to [`anim::FRAME_RATE_HZ`] frames per second of robot time), plots under
//!   it with a cursor that follows the animation, the summary table and the
//!   resolved parameters;
//! * [`figures_page`]: a generic page of captioned SVG figures and tables
//!   (sweeps, continuation, the validation index).

pub mod anim;
mod page;
mod svg;
pub mod validation;

use std::fmt::Write;

use crate::model::ModelCard;
use crate::trace::{Summary, Trace};

pub use page::{figures_index, figures_page, run_page};

/// One engine's run on the page: a label (e.g. `ode`, `rapier`, `ODE rigid`),
/// its trace and its summary. The first run is drawn solid, the others as
/// ghosts over it.
#[derive(Debug, Clone, Copy)]
pub struct RunView<'a> {
    /// Shown in legends and the summary table.
    pub label: &'a str,
    /// The samples the animation and plots are drawn from.
    pub trace: &'a Trace,
    /// The numbers of the summary table.
    pub summary: &'a Summary,
}

/// A table of strings with a caption (cells are escaped when rendered).
#[derive(Debug, Clone, Default)]
pub struct Table {
    /// Shown above the table.
    pub caption: String,
    /// Column headings.
    pub header: Vec<String>,
    /// Rows of cells; a cell `[text](href)` becomes a link.
    pub rows: Vec<Vec<String>>,
}

/// Everything a run page shows besides the runs themselves.
#[derive(Debug, Clone, Copy)]
pub struct RunPage<'a> {
    /// Page heading and `<title>`.
    pub title: &'a str,
    /// The engines' runs, first one solid, the rest as ghosts.
    pub runs: &'a [RunView<'a>],
    /// The robot (geometry for the drawing, parameters for the table).
    pub robot: &'a ModelCard,
    /// Extra figures under the plots as (caption, `<svg>` text), e.g. the
    /// validation overlays; an XML prolog and namespace are dropped.
    pub figures: &'a [(&'a str, &'a str)],
    /// Extra tables (e.g. the validation metrics).
    pub tables: &'a [Table],
    /// A link back (e.g. to the suite's `index.html`), as (text, href).
    pub back: Option<(&'a str, &'a str)>,
}

/// Escape text for HTML content and attribute values.
pub fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            _ => out.push(c),
        }
    }
    out
}

/// A number with `sig` significant digits in the shortest of fixed or
/// exponent form, `null` for non-finite values (JSON and JS read both).
pub fn num(v: f64, sig: usize) -> String {
    if !v.is_finite() {
        return "null".into();
    }
    if v == 0.0 {
        return "0".into();
    }
    let e = format!("{:.*e}", sig.saturating_sub(1), v);
    let mag = v.abs().log10().floor() as i32;
    let fixed = if (-3..=6).contains(&mag) {
        let decimals = (sig as i32 - 1 - mag).max(0) as usize;
        let s = format!("{v:.decimals$}");
        let s = if s.contains('.') { s.trim_end_matches('0').trim_end_matches('.') } else { &s };
        s.to_string()
    } else {
        e.clone()
    };
    if fixed.len() <= e.len() { fixed } else { e }
}

/// A cell as HTML: `[text](href)` is a link, anything else escaped text.
fn cell(s: &str) -> String {
    if let Some(rest) = s.strip_prefix('[')
        && let Some((text, href)) = rest.split_once("](")
        && let Some(href) = href.strip_suffix(')')
    {
        return format!("<a href=\"{}\">{}</a>", escape(href), escape(text));
    }
    escape(s)
}

/// A [`Table`] as HTML.
fn table_html(t: &Table) -> String {
    let mut s = String::from("<table>");
    if !t.caption.is_empty() {
        let _ = write!(s, "<caption>{}</caption>", escape(&t.caption));
    }
    s.push_str("<thead><tr>");
    for h in &t.header {
        let _ = write!(s, "<th>{}</th>", escape(h));
    }
    s.push_str("</tr></thead><tbody>");
    for r in &t.rows {
        s.push_str("<tr>");
        for c in r {
            let _ = write!(s, "<td>{}</td>", cell(c));
        }
        s.push_str("</tr>");
    }
    s.push_str("</tbody></table>\n");
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_keep_their_significant_digits_and_are_short() {
        assert_eq!(num(0.0, 5), "0");
        assert_eq!(num(1.23456789, 5), "1.2346");
        assert_eq!(num(-0.00012345678, 4), "-1.235e-4");
        assert_eq!(num(12345.678, 6), "12345.7");
        assert_eq!(num(f64::NAN, 4), "null");
        let v: f64 = num(7.54321e-5, 6).parse().unwrap_or(f64::NAN);
        assert!((v - 7.54321e-5).abs() < 1e-11);
    }

    #[test]
    fn cells_escape_text_and_make_links() {
        assert_eq!(cell("a<b"), "a&lt;b");
        assert_eq!(cell("[case](case/report.html)"), "<a href=\"case/report.html\">case</a>");
    }
}
