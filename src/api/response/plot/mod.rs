//! SVG plots of series and sweeps (`Accept: image/svg+xml` or `format=svg`).
//!
//! A [`Figure`] is one or more stacked panels sharing the x axis (time, or frequency on a log
//! axis when the sweep is log-spaced), drawn with plotters' SVG backend: a title, axis labels
//! with units, a legend, and marks (the resonance as a vertical line, a limit as a horizontal
//! one). Missing values (`null` in JSON, such as an unbounded amplitude at resonance without
//! damping) break the line instead of being drawn. Long series are reduced to the minimum and
//! maximum of each of [`BUCKETS`] buckets, which keeps every peak visible and bounds the size of
//! the SVG (a few hundred kB at most) whatever the number of points.

use crate::api::observe;
use crate::api::response::error::ApiError;
use crate::api::response::numbers::short;
use axum::http::{HeaderValue, header};
use axum::response::{IntoResponse, Response};

mod data;
mod svg;

pub use crate::api::response::format::IMAGE_SVG;
pub use data::{FIGURE_BUCKETS, FigureData, LineData, Mark, PanelData};
pub use svg::render;

/// A series longer than twice this is reduced to the extremes of this many buckets.
pub const BUCKETS: usize = 1500;

/// A plot: a title and panels stacked over one x axis.
pub struct Figure<'a> {
    /// The title, drawn at the top.
    pub title: String,
    /// The x axis label, with its unit.
    pub x_label: &'static str,
    /// A logarithmic x axis (log-spaced sweeps).
    pub x_log: bool,
    /// The panels, top to bottom.
    pub panels: Vec<Panel<'a>>,
}

/// One chart of a figure.
pub struct Panel<'a> {
    /// The y axis label, with its unit (the request's, where it gave one).
    pub y_label: std::borrow::Cow<'static, str>,
    /// A logarithmic y axis (amplitudes over a log sweep); non-positive values are not drawn.
    pub y_log: bool,
    /// The lines.
    pub lines: Vec<Line<'a>>,
    /// Vertical marks (such as the resonance), at x, with a label.
    pub verticals: Vec<(f64, String)>,
    /// Horizontal marks (such as a limit), at y, with a label.
    pub horizontals: Vec<(f64, String)>,
}

impl<'a> Panel<'a> {
    /// A panel with one line.
    pub fn single(y_label: &'static str, y_log: bool, line: Line<'a>) -> Panel<'a> {
        Panel {
            y_label: y_label.into(),
            y_log,
            lines: vec![line],
            verticals: Vec::new(),
            horizontals: Vec::new(),
        }
    }
}

/// A line: its legend name and its points.
pub struct Line<'a> {
    /// The name in the legend.
    pub name: &'static str,
    /// The x values.
    pub x: &'a [f64],
    /// The y values.
    pub y: Values<'a>,
}

/// The y values of a line.
pub enum Values<'a> {
    /// All present.
    Numbers(&'a [f64]),
    /// Some missing (`null`), where the line is broken.
    Optional(&'a [Option<f64>]),
    /// Measured points: drawn as markers, not joined (a record under the model fitted to it).
    Points(&'a [f64]),
    /// Values shown in another unit: each divided by `by` (one of that unit in SI), drawn as
    /// markers when `points` (a record in the unit the request gave it in).
    Divided {
        values: &'a [f64],
        by: f64,
        points: bool,
    },
}

impl Values<'_> {
    fn get(&self, i: usize) -> Option<f64> {
        match self {
            Values::Numbers(v) | Values::Points(v) => v.get(i).copied(),
            Values::Optional(v) => v.get(i).copied().flatten(),
            Values::Divided { values, by, .. } => values.get(i).map(|v| v / by),
        }
    }

    fn len(&self) -> usize {
        match self {
            Values::Numbers(v) | Values::Points(v) => v.len(),
            Values::Optional(v) => v.len(),
            Values::Divided { values, .. } => values.len(),
        }
    }

    /// Drawn as markers.
    fn markers(&self) -> bool {
        matches!(
            self,
            Values::Points(_) | Values::Divided { points: true, .. }
        )
    }
}

/// The response curves of a sweep: a magnitude and the phase lag against frequency, the
/// resonance marked on both, a limit drawn on the magnitude.
pub struct Curves<'a> {
    /// The title.
    pub title: String,
    /// The frequencies, Hz.
    pub frequency_hz: &'a [f64],
    /// Whether the sweep is log-spaced: then both axes are logarithmic.
    pub x_log: bool,
    /// The magnitude's axis label (with unit), legend name and values.
    pub magnitude: (&'static str, &'static str, Values<'a>),
    /// The phase lag, degrees.
    pub phase_deg: &'a [f64],
    /// The frequency of the peak, Hz, if any.
    pub resonance_hz: Option<f64>,
    /// A limit on the magnitude, and its label.
    pub limit: Option<(f64, String)>,
}

impl<'a> Curves<'a> {
    /// The figure: magnitude over phase, log axes for a log-spaced sweep.
    pub fn figure(self) -> Figure<'a> {
        let log = self.x_log;
        let resonance: Vec<(f64, String)> = self
            .resonance_hz
            .map(|f| (f, format!("resonance {} Hz", short(f))))
            .into_iter()
            .collect();
        let (y_label, name, values) = self.magnitude;
        Figure {
            title: self.title,
            x_label: "frequency [Hz]",
            x_log: log,
            panels: vec![
                Panel {
                    y_label: y_label.into(),
                    y_log: log,
                    lines: vec![Line {
                        name,
                        x: self.frequency_hz,
                        y: values,
                    }],
                    verticals: resonance.clone(),
                    horizontals: self.limit.into_iter().collect(),
                },
                Panel {
                    y_label: "phase lag [deg]".into(),
                    y_log: false,
                    lines: vec![Line {
                        name: "phase lag",
                        x: self.frequency_hz,
                        y: Values::Numbers(self.phase_deg),
                    }],
                    verticals: resonance,
                    horizontals: Vec::new(),
                },
            ],
        }
    }
}

/// A time history: one panel per quantity (axis label with unit, legend name, values).
pub fn time_history<'a>(
    title: String,
    time: &'a [f64],
    quantities: Vec<(&'static str, &'static str, &'a [f64])>,
) -> Figure<'a> {
    Figure {
        title,
        x_label: "time [s]",
        x_log: false,
        panels: quantities
            .into_iter()
            .map(|(y_label, name, values)| {
                Panel::single(
                    y_label,
                    false,
                    Line {
                        name,
                        x: time,
                        y: Values::Numbers(values),
                    },
                )
            })
            .collect(),
    }
}

/// "ζ = 0.05, fn = 1.592 Hz": the subtitle of a system's plots.
pub fn system_caption(damping_ratio: Option<f64>, natural_frequency_hz: Option<f64>) -> String {
    let mut parts = Vec::new();
    if let Some(z) = damping_ratio {
        parts.push(format!("ζ = {}", short(z)));
    }
    if let Some(f) = natural_frequency_hz {
        parts.push(format!("fn = {} Hz", short(f)));
    }
    parts.join(", ")
}

/// A figure's answer as data (`format=figure`).
pub fn figure_response(figure: &Figure) -> Result<Response, ApiError> {
    let mut response = crate::api::response::body::json_response(&figure.data())?;
    response.headers_mut().insert(
        header::CONTENT_TYPE,
        HeaderValue::from_static(crate::api::response::format::FIGURE_JSON),
    );
    Ok(response)
}

/// An SVG answer.
pub fn svg_response(figure: &Figure) -> Result<Response, ApiError> {
    let body = render(figure).map_err(|e| {
        tracing::error!(request_id = %observe::request_id(), error = %e, "drawing a plot failed");
        ApiError::internal()
    })?;
    Ok((
        [(header::CONTENT_TYPE, HeaderValue::from_static(IMAGE_SVG))],
        body,
    )
        .into_response())
}

#[cfg(test)]
mod tests {
    use super::svg::*;
    use super::*;

    fn figure<'a>(x: &'a [f64], y: Values<'a>, x_log: bool) -> Figure<'a> {
        Figure {
            title: "A <test> & plot".into(),
            x_label: "frequency [Hz]",
            x_log,
            panels: vec![Panel {
                y_label: "amplitude [m]".into(),
                y_log: x_log,
                lines: vec![Line {
                    name: "amplitude",
                    x,
                    y,
                }],
                verticals: vec![(1.0, "resonance 1 Hz".into())],
                horizontals: vec![(0.5, "limit 0.5 m".into())],
            }],
        }
    }

    #[test]
    fn a_plot_has_its_title_labels_line_and_marks_escaped() {
        let x: Vec<f64> = (0..50).map(|i| 0.1 * 1.1f64.powi(i)).collect();
        let y: Vec<Option<f64>> = x
            .iter()
            .map(|&f| if f == 1.0 { None } else { Some(1.0 / f) })
            .collect();
        let svg = render(&figure(&x, Values::Optional(&y), true)).unwrap();
        assert!(svg.starts_with("<svg"), "{}", &svg[..80]);
        assert!(svg.contains("A &lt;test&gt; &amp; plot"));
        for text in [
            "frequency [Hz]",
            "amplitude [m]",
            "resonance 1 Hz",
            "limit 0.5 m",
        ] {
            assert!(svg.contains(text), "{text} missing");
        }
        assert!(svg.contains("<polyline"));
    }

    #[test]
    fn gaps_break_lines_and_long_series_keep_their_extremes() {
        let x: Vec<f64> = (0..10).map(f64::from).collect();
        let y = [
            Some(1.0),
            Some(2.0),
            None,
            Some(3.0),
            Some(f64::INFINITY),
            Some(4.0),
            Some(5.0),
            None,
            None,
            Some(6.0),
        ];
        let line = Line {
            name: "y",
            x: &x,
            y: Values::Optional(&y),
        };
        let runs = segments(&line, false, false);
        assert_eq!(
            runs,
            vec![
                vec![(0.0, 1.0), (1.0, 2.0)],
                vec![(3.0, 3.0)],
                vec![(5.0, 4.0), (6.0, 5.0)],
                vec![(9.0, 6.0)]
            ]
        );
        // A million samples of a sine with one spike: at most two points a bucket, spike kept.
        let n = 1_000_000;
        let x: Vec<f64> = (0..n).map(|i| i as f64).collect();
        let mut y: Vec<f64> = x.iter().map(|t| (t * 1e-4).sin()).collect();
        y[123_457] = 10.0;
        let line = Line {
            name: "y",
            x: &x,
            y: Values::Numbers(&y),
        };
        let runs = segments(&line, false, false);
        assert_eq!(runs.len(), 1);
        assert!(runs[0].len() <= 2 * BUCKETS, "{}", runs[0].len());
        assert!(runs[0].contains(&(123_457.0, 10.0)));
        assert!(runs[0].windows(2).all(|w| w[0].0 < w[1].0));
    }

    #[test]
    fn a_figure_as_data_keeps_gaps_peaks_and_marks() {
        let x: Vec<f64> = (0..10).map(f64::from).collect();
        let y = [
            Some(1.0),
            None,
            Some(3.0),
            Some(2.0),
            None,
            None,
            Some(5.0),
            Some(6.0),
            Some(7.0),
            Some(8.0),
        ];
        let fig = figure(&x, Values::Optional(&y), false);
        let data = fig.data();
        let line = &data.panels[0].lines[0];
        // Short: every point as it is, a null where a value is missing.
        assert_eq!(line.x, x);
        assert_eq!(line.y, y);
        assert!(!line.markers);
        assert_eq!(data.panels[0].verticals[0].label, "resonance 1 Hz");
        assert_eq!(data.panels[0].horizontals[0].at, 0.5);
        // A million samples with a spike and a gap: bounded, ascending, the spike and a null kept.
        let n = 1_000_000;
        let x: Vec<f64> = (0..n).map(|i| i as f64).collect();
        let mut y: Vec<Option<f64>> = x.iter().map(|t| Some((t * 1e-4).sin())).collect();
        y[123_457] = Some(10.0);
        y[600_001] = None;
        let fig = figure(&x, Values::Optional(&y), false);
        let data = fig.data();
        let line = &data.panels[0].lines[0];
        assert!(line.x.len() <= 3 * FIGURE_BUCKETS, "{}", line.x.len());
        assert_eq!(line.x.len(), line.y.len());
        assert!(line.x.windows(2).all(|w| w[0] < w[1]));
        let at = |v: f64| line.x.iter().position(|&x| x == v);
        assert_eq!(at(123_457.0).map(|i| line.y[i]), Some(Some(10.0)));
        assert_eq!(at(600_001.0).map(|i| line.y[i]), Some(None));
        // Measured points are markers.
        let fig = figure(&x[..5], Values::Points(&x[..5]), false);
        let data = fig.data();
        assert!(data.panels[0].lines[0].markers);
    }

    #[test]
    fn ranges() {
        assert_eq!(range([2.0, 2.0].into_iter(), false), (1.8, 2.2));
        let (lo, hi) = range([-f64::MAX, f64::MAX].into_iter(), false);
        assert!((hi - lo).is_finite());
        // At most 200 decades (and a 3 % pad), the top kept.
        let (lo, hi) = range([1e-300, 1e300].into_iter(), true);
        assert!(
            lo > 1e93 && lo < 1e100 && hi > 1e300 && hi.is_finite(),
            "{lo} {hi}"
        );
        let (lo, hi) = range([1e-3, 1e3].into_iter(), true);
        assert!((lo.log10() + 3.18).abs() < 1e-9 && (hi.log10() - 3.18).abs() < 1e-9);
        assert_eq!(range(std::iter::empty(), true), (0.1, 10.0));
        let (lo, hi) = range([0.0, 10.0].into_iter(), false);
        assert!((lo + 0.5).abs() < 1e-12 && (hi - 10.5).abs() < 1e-12);
    }

    #[test]
    fn extreme_values_draw_without_failing() {
        let extremes = [
            0.0,
            1e-308,
            -1e-308,
            5e-324,
            1e-300,
            1.0,
            1.0 + f64::EPSILON,
            1e300,
            -1e300,
            f64::MAX,
            -f64::MAX,
            f64::NAN,
            f64::INFINITY,
        ];
        for (i, &a) in extremes.iter().enumerate() {
            for &b in &extremes[i..] {
                let x = [a.abs().max(1e-300), 2.0 * a.abs().max(1e-300), 1e300];
                let y = [Some(a), Some(b), None];
                for log in [false, true] {
                    let svg = render(&figure(&x, Values::Optional(&y), log))
                        .unwrap_or_else(|e| panic!("{a}, {b}, log {log}: {e}"));
                    assert!(
                        svg.ends_with("</svg>\n") || svg.ends_with("</svg>"),
                        "{a} {b}"
                    );
                }
            }
        }
    }

    #[test]
    fn log_axes_label_decades_or_round_values() {
        // Four decades: the decades; the grid at every multiple.
        let (bold, light) = log_ticks(0.08, 12.0, 10);
        assert_eq!(bold, vec![0.1, 1.0, 10.0]);
        assert!(light.contains(&0.3) && light.contains(&0.09) && !light.contains(&12.0));
        // 20–2000 Hz: 1, 2, 5 × 10ᵏ from the first value (random vibration had 100 and 1000 only).
        let (bold, _) = log_ticks(18.0, 2200.0, 10);
        assert_eq!(bold, vec![20.0, 50.0, 100.0, 200.0, 500.0, 1000.0, 2000.0]);
        // 450–950: round values, not 500, 600, … drawn over one another by plotters' hundreds.
        let (bold, _) = log_ticks(450.0, 950.0, 6);
        assert_eq!(bold, vec![500.0, 600.0, 700.0, 800.0, 900.0]);
        // Many decades: every k-th, never more than the room.
        let (bold, _) = log_ticks(1e-300, 1e-100, 10);
        assert!(bold.len() <= 11 && bold.len() >= 5, "{bold:?}");
        assert!(log_ticks(0.0, 1.0, 5).0.is_empty());
    }
}
