//! A [`Figure`] as data (`format=figure`): what the SVG draws, for a page that draws it.

use super::{Figure, Line};

/// A line of a figure as data has at most about twice this many points: the extremes of this
/// many buckets, as in the SVG but finer, for a page that zooms into it.
pub const FIGURE_BUCKETS: usize = 4000;

/// A figure as data (`format=figure`, [`crate::api::response::format::FIGURE_JSON`]): what the
/// SVG draws — its panels over one x axis, their lines and marks — for a page that draws it
/// itself (the playground's interactive plots). A line longer than twice [`FIGURE_BUCKETS`] is
/// reduced to each bucket's extremes, in the order they occur, so that every peak stays; a
/// missing value (a `null` in the answer) is a `null` that breaks the line.
#[derive(serde::Serialize, utoipa::ToSchema)]
#[schema(as = Figure)]
pub struct FigureData<'a> {
    /// The title.
    #[schema(example = "Forced response (ζ = 0.05, fn = 1.592 Hz)")]
    pub title: &'a str,
    /// The x axis's name, with its unit.
    #[schema(example = "frequency [Hz]")]
    pub x_label: &'static str,
    /// Whether the x axis is logarithmic (a log-spaced sweep).
    #[schema(example = true)]
    pub x_log: bool,
    /// The panels, top to bottom, sharing the x axis.
    pub panels: Vec<PanelData<'a>>,
}

/// One chart of a [`FigureData`].
#[derive(serde::Serialize, utoipa::ToSchema)]
#[schema(as = FigurePanel)]
pub struct PanelData<'a> {
    /// The y axis's name, with its unit.
    #[schema(example = "amplitude [m]")]
    pub y_label: &'a str,
    /// Whether the y axis is logarithmic (values ≤ 0 are then not drawn).
    #[schema(example = true)]
    pub y_log: bool,
    /// The lines.
    pub lines: Vec<LineData>,
    /// Vertical marks: a frequency such as the resonance, with its label.
    pub verticals: Vec<Mark<'a>>,
    /// Horizontal marks: a value such as a limit, with its label.
    pub horizontals: Vec<Mark<'a>>,
}

/// A line of a [`PanelData`]: its points, in the x axis's and the panel's units.
#[derive(serde::Serialize, utoipa::ToSchema)]
#[schema(as = FigureLine)]
pub struct LineData {
    /// The name in the legend.
    #[schema(example = "amplitude")]
    pub name: &'static str,
    /// Measured points, drawn as markers, not joined.
    #[schema(example = false)]
    pub markers: bool,
    /// The x values, in the x axis's unit, ascending for a sweep or a series.
    #[schema(example = json!([0.1, 1.0, 10.0]))]
    pub x: Vec<f64>,
    /// The y values, in the panel's unit; `null` where the line is broken (a value the answer
    /// does not have).
    #[schema(example = json!([0.0101, 0.0684, null]))]
    pub y: Vec<Option<f64>>,
}

/// A mark on an axis.
#[derive(serde::Serialize, utoipa::ToSchema)]
#[schema(as = FigureMark)]
pub struct Mark<'a> {
    /// Where, in the axis's unit.
    #[schema(example = 1.592)]
    pub at: f64,
    /// What it is.
    #[schema(example = "resonance 1.592 Hz")]
    pub label: &'a str,
}

impl Figure<'_> {
    /// The figure as data ([`FigureData`]).
    pub fn data(&self) -> FigureData<'_> {
        FigureData {
            title: &self.title,
            x_label: self.x_label,
            x_log: self.x_log,
            panels: self
                .panels
                .iter()
                .map(|p| PanelData {
                    y_label: &p.y_label,
                    y_log: p.y_log,
                    lines: p.lines.iter().map(reduced).collect(),
                    verticals: marks(&p.verticals),
                    horizontals: marks(&p.horizontals),
                })
                .collect(),
        }
    }
}

fn marks(m: &[(f64, String)]) -> Vec<Mark<'_>> {
    m.iter()
        .map(|(at, label)| Mark { at: *at, label })
        .collect()
}

/// A line as data: each of [`FIGURE_BUCKETS`] buckets reduced to its extremes and, where it
/// has a missing value, a `null` at the first one, the three in the order of x.
fn reduced(line: &Line) -> LineData {
    let n = line.x.len().min(line.y.len());
    let bucket = if n > 2 * FIGURE_BUCKETS {
        n.div_ceil(FIGURE_BUCKETS)
    } else {
        1
    };
    let most = n.min(3 * FIGURE_BUCKETS);
    let (mut x, mut y) = (Vec::with_capacity(most), Vec::with_capacity(most));
    let mut start = 0;
    while start < n {
        let end = (start + bucket).min(n);
        let mut lo: Option<usize> = None;
        let mut hi: Option<usize> = None;
        let mut gap: Option<usize> = None;
        for i in start..end {
            match line.y.get(i) {
                Some(v) if v.is_finite() => {
                    if lo.is_none_or(|l| line.y.get(l).is_some_and(|w| v < w)) {
                        lo = Some(i);
                    }
                    if hi.is_none_or(|h| line.y.get(h).is_some_and(|w| v > w)) {
                        hi = Some(i);
                    }
                }
                _ => gap = gap.or(Some(i)),
            }
        }
        let mut picked = [lo, hi, gap];
        picked.sort_unstable();
        let mut last = None;
        for i in picked.into_iter().flatten() {
            if last == Some(i) {
                continue;
            }
            last = Some(i);
            x.push(line.x[i]);
            y.push(if Some(i) == gap { None } else { line.y.get(i) });
        }
        start = end;
    }
    LineData {
        name: line.name,
        markers: line.y.markers(),
        x,
        y,
    }
}
