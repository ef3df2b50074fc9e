//! Content negotiation: which representation an analysis answers with.
//!
//! JSON is the default. `Accept: text/csv` asks for the series or sweep as CSV,
//! `Accept: image/svg+xml` for an SVG plot of it; q-values are honoured and JSON wins ties and
//! wildcards (`*/*`), so that a browser's `<img>` (which prefers images) gets SVG and everything
//! else gets JSON. `Accept: application/vnd.apache.arrow.stream` asks for the series or sweep
//! as an Arrow IPC stream (one column per quantity, its unit in the field's metadata, the
//! answer's scalars in the schema's). `Accept: application/vnd.vibration.figure+json` asks for
//! what the SVG draws, as data (the playground's interactive plots). A
//! `format=json|csv|svg|arrow|figure` query parameter overrides `Accept`.

/// A representation of an answer.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Format {
    /// `application/json` (the default).
    #[default]
    Json,
    /// `text/csv`: the series or sweep, one header row with units.
    Csv,
    /// `image/svg+xml`: a plot of the series or sweep.
    Svg,
    /// `application/vnd.apache.arrow.stream`: the series or sweep as an Arrow IPC stream.
    Arrow,
    /// `application/vnd.vibration.figure+json`: the plot as data (its panels, lines and marks).
    Figure,
}

/// The media type of SVG answers.
pub const IMAGE_SVG: &str = "image/svg+xml";

/// The media type of Arrow IPC stream answers.
pub const ARROW_STREAM: &str = "application/vnd.apache.arrow.stream";

/// The media type of a figure as data ([`crate::api::response::plot::FigureData`]).
pub const FIGURE_JSON: &str = "application/vnd.vibration.figure+json";

impl Format {
    /// The values of the `format` query parameter.
    pub const NAMES: [&'static str; 5] = ["json", "csv", "svg", "arrow", "figure"];

    /// The `format` query parameter's description in the spec.
    pub const PARAMETER_DOC: &'static str = "The representation of the answer, instead of \
        `Accept`: `json` (the default), `csv` (the series or sweep as CSV), `svg` (a plot of it), \
        `arrow` (the series or sweep as an Arrow IPC stream) or `figure` (the plot as data, for \
        a page that draws it).";

    /// The format named by a `format` query parameter value.
    pub fn from_name(name: &str) -> Option<Format> {
        match name.trim().to_ascii_lowercase().as_str() {
            "json" => Some(Format::Json),
            "csv" => Some(Format::Csv),
            "svg" => Some(Format::Svg),
            "arrow" => Some(Format::Arrow),
            "figure" => Some(Format::Figure),
            _ => None,
        }
    }

    /// The media type this format is asked for with.
    pub fn media_type(self) -> &'static str {
        match self {
            Format::Json => "application/json",
            Format::Csv => "text/csv",
            Format::Svg => IMAGE_SVG,
            Format::Arrow => ARROW_STREAM,
            Format::Figure => FIGURE_JSON,
        }
    }

    /// The format an `Accept` header prefers.
    pub fn from_accept(accept: &str) -> Format {
        let (json, csv, svg, arrow, figure) = weights(accept);
        if figure > json && figure >= csv && figure >= svg && figure >= arrow {
            Format::Figure
        } else if arrow > json && arrow >= csv && arrow >= svg {
            Format::Arrow
        } else if csv > json && csv >= svg {
            Format::Csv
        } else if svg > json && svg > csv {
            Format::Svg
        } else {
            Format::Json
        }
    }

    /// The format to answer in, from a `format` named in the query (if any) and the `Accept`
    /// header (if any), and whether it is insisted on: named, or asked for by an `Accept` that
    /// takes no JSON. A JSON-only answer to an insisted-on CSV or SVG is a 406, not JSON.
    pub fn negotiate(named: Option<Format>, accept: Option<&str>) -> (Format, bool) {
        let accept = accept.unwrap_or("*/*");
        // What nearly every client sends (curl `*/*`, libraries none or JSON), without parsing.
        if named.is_none() && matches!(accept, "*/*" | "application/json") {
            return (Format::Json, false);
        }
        match named {
            Some(format) => (format, true),
            None => (Format::from_accept(accept), !Format::admits_json(accept)),
        }
    }

    /// Whether an `Accept` header takes JSON at all (`application/json`, `application/*` or
    /// `*/*` with q > 0): if not, a JSON answer is refused with 406 rather than sent.
    pub fn admits_json(accept: &str) -> bool {
        weights(accept).0 > 0.0
    }
}

/// The q-values of JSON, CSV, SVG, Arrow and the figure in an `Accept` header (0 when absent).
fn weights(accept: &str) -> (f32, f32, f32, f32, f32) {
    let (mut csv, mut json, mut svg, mut arrow, mut figure) = (None, None, None, None, None);
    let raise = |slot: &mut Option<f32>, q: f32| *slot = Some(slot.map_or(q, |s| s.max(q)));
    for range in accept.split(',') {
        let mut parts = range.split(';');
        let media = parts.next().unwrap_or("").trim();
        let q = parts
            .filter_map(|p| p.trim().strip_prefix("q="))
            .find_map(|q| q.parse::<f32>().ok())
            .unwrap_or(1.0);
        let is = |names: &[&str]| names.iter().any(|n| media.eq_ignore_ascii_case(n));
        if is(&["text/csv", "text/*"]) {
            raise(&mut csv, q);
        } else if is(&["image/svg+xml", "image/*"]) {
            raise(&mut svg, q);
        } else if is(&[ARROW_STREAM]) {
            raise(&mut arrow, q);
        } else if is(&[FIGURE_JSON]) {
            raise(&mut figure, q);
        } else if is(&["application/json", "application/*", "*/*"]) {
            raise(&mut json, q);
        }
    }
    (
        json.unwrap_or(0.0),
        csv.unwrap_or(0.0),
        svg.unwrap_or(0.0),
        arrow.unwrap_or(0.0),
        figure.unwrap_or(0.0),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn accept_headers_choose_csv_or_svg_only_when_preferred() {
        assert_eq!(Format::from_accept("text/csv"), Format::Csv);
        assert_eq!(
            Format::from_accept("text/csv, application/json;q=0.5"),
            Format::Csv
        );
        assert_eq!(
            Format::from_accept("application/json, text/csv"),
            Format::Json
        );
        assert_eq!(Format::from_accept("*/*"), Format::Json);
        assert_eq!(Format::from_accept("text/csv;q=0"), Format::Json);
        assert_eq!(
            Format::from_accept("text/html, text/csv;q=0.9, */*;q=0.1"),
            Format::Csv
        );
        assert_eq!(Format::from_accept("image/svg+xml"), Format::Svg);
        // What Chromium sends for an <img>.
        assert_eq!(
            Format::from_accept("image/avif,image/webp,image/apng,image/svg+xml,image/*,*/*;q=0.8"),
            Format::Svg
        );
        assert_eq!(Format::from_accept("image/png"), Format::Json);
        assert_eq!(Format::from_name(" SVG "), Some(Format::Svg));
        assert!(Format::admits_json("text/csv;q=0.5, */*;q=0.1"));
        assert!(!Format::admits_json("text/csv"));
        assert!(!Format::admits_json("application/json;q=0, image/svg+xml"));
        assert_eq!(Format::negotiate(None, None), (Format::Json, false));
        assert_eq!(
            Format::negotiate(None, Some("text/csv")),
            (Format::Csv, true)
        );
        assert_eq!(
            Format::negotiate(None, Some("text/csv, */*;q=0.1")),
            (Format::Csv, false)
        );
        assert_eq!(
            Format::negotiate(Some(Format::Svg), Some("application/json")),
            (Format::Svg, true)
        );
        assert_eq!(Format::from_name("png"), None);
        assert_eq!(Format::from_accept(ARROW_STREAM), Format::Arrow);
        assert_eq!(Format::from_name("arrow"), Some(Format::Arrow));
        assert_eq!(
            Format::from_accept("application/json, application/vnd.apache.arrow.stream;q=0.5"),
            Format::Json
        );
        assert_eq!(Format::from_accept(FIGURE_JSON), Format::Figure);
        assert_eq!(Format::from_name("figure"), Some(Format::Figure));
        assert_eq!(
            Format::from_accept("application/json, application/vnd.vibration.figure+json;q=0.5"),
            Format::Json
        );
        assert!(!Format::admits_json(FIGURE_JSON));
    }
}
