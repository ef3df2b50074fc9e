//! A [`Figure`] drawn as SVG by plotters: panels stacked over one x axis, log axes labelled by
//! decades, marks, a legend in the emptiest corner, gaps that break lines.

use super::{BUCKETS, Figure, Line, Panel};
use crate::api::response::numbers::tick_label;
use plotters::coord::ranged1d::{AsRangedCoord, ValueFormatter};
use plotters::prelude::*;

const WIDTH: u32 = 860;
const PANEL_HEIGHT: u32 = 300;
const TITLE_HEIGHT: u32 = 40;

/// The colours of successive lines (matplotlib's first four, readable in print).
const PALETTE: [RGBColor; 4] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
];
/// Vertical marks (frequencies such as the resonance) and horizontal ones (limits).
const VERTICAL: [RGBColor; 2] = [RGBColor(110, 110, 110), RGBColor(23, 160, 180)];
const HORIZONTAL: RGBColor = RGBColor(214, 39, 40);

pub(super) type DrawResult<T> = Result<T, Box<dyn std::error::Error>>;

/// Draws a figure as SVG text.
pub fn render(figure: &Figure) -> DrawResult<String> {
    let panels = figure.panels.len().max(1);
    let height = TITLE_HEIGHT + PANEL_HEIGHT * panels as u32;
    let mut svg = String::with_capacity(64 * 1024);
    {
        let root = SVGBackend::with_string(&mut svg, (WIDTH, height)).into_drawing_area();
        root.fill(&WHITE)?;
        let root = root.titled(&figure.title, ("sans-serif", 20))?;
        let areas = root.split_evenly((panels, 1));
        let x_range = range(
            figure
                .panels
                .iter()
                .flat_map(|p| p.lines.iter().flat_map(|l| l.x.iter().copied())),
            figure.x_log,
        );
        for (area, panel) in areas.iter().zip(&figure.panels) {
            let segments: Vec<Vec<Vec<(f64, f64)>>> = panel
                .lines
                .iter()
                .map(|l| segments(l, figure.x_log, panel.y_log))
                .collect();
            let y_range = range(
                segments
                    .iter()
                    .flatten()
                    .flatten()
                    .map(|p| p.1)
                    .chain(panel.horizontals.iter().map(|h| h.0)),
                panel.y_log,
            );
            let (x0, x1) = x_range;
            let (y0, y1) = y_range;
            let spans = (x1 - x0, y1 - y0);
            let legend = emptiest_corner(&segments, x_range, figure.x_log, y_range, panel.y_log);
            let at = (spans, legend);
            // Log axes carry their own ticks (`log_ticks`): plotters labels every multiple of a
            // decade where the range is short (500, 600, … 900 over one another) and none
            // before the first decade (20–100 Hz unlabelled).
            let (xt, yt) = (log_ticks(x0, x1, 10), log_ticks(y0, y1, 6));
            let xs = || {
                (x0..x1)
                    .log_scale()
                    .with_key_points(xt.0.clone())
                    .with_light_points(xt.1.clone())
            };
            let ys = || {
                (y0..y1)
                    .log_scale()
                    .with_key_points(yt.0.clone())
                    .with_light_points(yt.1.clone())
            };
            match (figure.x_log, panel.y_log) {
                (false, false) => draw(area, figure, panel, &segments, x0..x1, y0..y1, at)?,
                (true, false) => draw(area, figure, panel, &segments, xs(), y0..y1, at)?,
                (false, true) => draw(area, figure, panel, &segments, x0..x1, ys(), at)?,
                (true, true) => draw(area, figure, panel, &segments, xs(), ys(), at)?,
            }
        }
        root.present()?;
    }
    Ok(svg)
}

pub(super) fn draw<X, Y>(
    area: &DrawingArea<SVGBackend, plotters::coord::Shift>,
    figure: &Figure,
    panel: &Panel,
    segments: &[Vec<Vec<(f64, f64)>>],
    x: X,
    y: Y,
    ((x_span, y_span), legend): ((f64, f64), SeriesLabelPosition),
) -> DrawResult<()>
where
    X: AsRangedCoord<Value = f64>,
    Y: AsRangedCoord<Value = f64>,
    X::CoordDescType: ValueFormatter<f64>,
    Y::CoordDescType: ValueFormatter<f64>,
{
    // Tick labels at 15 px and axis names at 16 px of the 860-px figure: readable (10–11 CSS
    // px) where it is shown at 600 px wide, as in the README's frame.
    let mut chart = ChartBuilder::on(area)
        .margin(12)
        .x_label_area_size(50)
        .y_label_area_size(92)
        .build_cartesian_2d(x, y)?;
    chart
        .configure_mesh()
        .label_style(("sans-serif", 15))
        .axis_desc_style(("sans-serif", 16))
        .x_desc(figure.x_label)
        .y_desc(panel.y_label.as_ref())
        .x_label_formatter(&|v| tick_label(snap(*v, x_span)))
        .y_label_formatter(&|v| tick_label(snap(*v, y_span)))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()?;
    let (xr, yr) = (chart.x_range(), chart.y_range());
    for (i, (line, segs)) in panel.lines.iter().zip(segments).enumerate() {
        let color = PALETTE[i % PALETTE.len()];
        let style = color.stroke_width(2);
        if line.y.markers() {
            let points = segs.iter().flatten().copied();
            chart
                .draw_series(points.map(|p| Circle::new(p, 3, color.mix(0.6).filled())))?
                .label(line.name)
                .legend(move |(x, y)| Circle::new((x + 10, y), 3, color.filled()));
            continue;
        }
        let mut anno = None;
        for seg in segs {
            anno = Some(chart.draw_series(LineSeries::new(seg.iter().copied(), style))?);
        }
        if let Some(anno) = anno {
            anno.label(line.name).legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
            });
        }
    }
    for (i, (at, label)) in panel.verticals.iter().enumerate() {
        let mark = VERTICAL[i % VERTICAL.len()];
        if *at >= xr.start && *at <= xr.end {
            chart
                .draw_series(LineSeries::new(
                    [(*at, yr.start), (*at, yr.end)],
                    mark.stroke_width(1),
                ))?
                .label(label.as_str())
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], mark));
        }
    }
    for (at, label) in &panel.horizontals {
        chart
            .draw_series(LineSeries::new(
                [(xr.start, *at), (xr.end, *at)],
                HORIZONTAL.stroke_width(1),
            ))?
            .label(label.as_str())
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], HORIZONTAL));
    }
    chart
        .configure_series_labels()
        .label_font(("sans-serif", 14))
        .background_style(WHITE.mix(0.85))
        .border_style(RGBColor(200, 200, 200))
        .position(legend)
        .draw()?;
    Ok(())
}

/// The ticks of a log axis from `lo` to `hi` (> 0), with room for about `room` labels: the
/// labelled ones (whole decades, every k-th when there are many; 1, 2 and 5 × 10ᵏ over less than
/// three decades; round values within one short decade) and the grid's light ones (every
/// multiple of a decade, or the decades). Bounded: at most 200 decades reach here ([`range`]).
pub(super) fn log_ticks(lo: f64, hi: f64, room: usize) -> (Vec<f64>, Vec<f64>) {
    let most = room.max(2);
    if !(lo > 0.0 && hi > lo && hi.is_finite()) {
        return (Vec::new(), Vec::new());
    }
    let (a, b) = (
        (lo.log10() - 1e-9).ceil() as i32,
        (hi.log10() + 1e-9).floor() as i32,
    );
    // m × 10ᵉ as its decimal reads (3 × 0.1 is 0.30000000000000004; "3e-1" is 0.3).
    let times = |m: u8, e: i32| format!("{m}e{e}").parse::<f64>().unwrap_or(f64::NAN);
    let decade = |e: i32| times(1, e);
    let inside = |v: &f64| *v >= lo * (1.0 - 1e-12) && *v <= hi * (1.0 + 1e-12);
    let multiples = || -> Vec<f64> {
        (a - 1..=b)
            .flat_map(|e| (1..10).map(move |m| times(m, e)))
            .filter(inside)
            .collect()
    };
    let count = b - a + 1;
    if count >= 3 {
        let step = (count as usize).div_ceil(most);
        let bold = (a..=b).step_by(step).map(decade).collect();
        let light = if count <= 6 {
            multiples()
        } else {
            (a..=b).map(decade).collect()
        };
        return (bold, light);
    }
    let bold: Vec<f64> = (a - 1..=b)
        .flat_map(|e| [1, 2, 5].map(|m| times(m, e)))
        .filter(inside)
        .collect();
    if bold.len() >= 2 {
        return (bold, multiples());
    }
    // Within a decade or so: round values, as on a linear axis (490–900: 500, 600, … 900).
    let raw = (hi - lo) / most as f64;
    let p = decade(raw.log10().floor() as i32);
    let step = [1.0, 2.0, 2.5, 5.0, 10.0]
        .map(|m| m * p)
        .into_iter()
        .find(|s| (hi - lo) / s <= most as f64)
        .unwrap_or(10.0 * p);
    let first = (lo / step).ceil();
    let bold: Vec<f64> = (0..=most + 1)
        .map(|k| (first + k as f64) * step)
        .take_while(|v| *v <= hi)
        .collect();
    (bold, multiples())
}

/// A tick at rounding noise from zero (1.4e-17 on an axis 0.2 wide) is zero.
pub(super) fn snap(v: f64, span: f64) -> f64 {
    if v.abs() < span.abs() * 1e-9 { 0.0 } else { v }
}

/// The corner of the chart the lines cross least, for the legend.
pub(super) fn emptiest_corner(
    lines: &[Vec<Vec<(f64, f64)>>],
    (x0, x1): (f64, f64),
    x_log: bool,
    (y0, y1): (f64, f64),
    y_log: bool,
) -> SeriesLabelPosition {
    let unit = |v: f64, lo: f64, hi: f64, log: bool| {
        if log {
            (v / lo).ln() / (hi / lo).ln()
        } else {
            (v - lo) / (hi - lo)
        }
    };
    // Upper right, upper left, lower right, lower left: points inside 30 % × 35 % boxes.
    let mut counts = [0usize; 4];
    for &(x, y) in lines.iter().flatten().flatten() {
        let (u, v) = (unit(x, x0, x1, x_log), unit(y, y0, y1, y_log));
        let (right, left, top, bottom) = (u > 0.7, u < 0.3, v > 0.65, v < 0.35);
        counts[0] += usize::from(right && top);
        counts[1] += usize::from(left && top);
        counts[2] += usize::from(right && bottom);
        counts[3] += usize::from(left && bottom);
    }
    let best = (0..4).min_by_key(|&i| counts[i]).unwrap_or(0);
    match best {
        1 => SeriesLabelPosition::UpperLeft,
        2 => SeriesLabelPosition::LowerRight,
        3 => SeriesLabelPosition::LowerLeft,
        _ => SeriesLabelPosition::UpperRight,
    }
}

/// The drawable runs of a line: broken at missing or non-finite values (and non-positive ones
/// on a log axis), each run reduced to bucket extremes when long.
pub(super) fn segments(line: &Line, x_log: bool, y_log: bool) -> Vec<Vec<(f64, f64)>> {
    let n = line.x.len().min(line.y.len());
    let drawable = |x: f64, y: f64| {
        x.is_finite() && y.is_finite() && (!x_log || x > 0.0) && (!y_log || y > 0.0)
    };
    let bucket = if n > 2 * BUCKETS {
        n.div_ceil(BUCKETS)
    } else {
        1
    };
    let mut runs = Vec::new();
    let mut run: Vec<(f64, f64)> = Vec::new();
    let mut start = 0;
    while start < n {
        let end = (start + bucket).min(n);
        // The extremes of the bucket, in the order they occur; a gap ends the run.
        let mut lo: Option<(f64, f64)> = None;
        let mut hi: Option<(f64, f64)> = None;
        let mut gap = false;
        for i in start..end {
            match line.y.get(i) {
                Some(y) if drawable(line.x[i], y) => {
                    let p = (line.x[i], y);
                    if lo.is_none_or(|l| y < l.1) {
                        lo = Some(p);
                    }
                    if hi.is_none_or(|h| y > h.1) {
                        hi = Some(p);
                    }
                }
                _ => gap = true,
            }
        }
        match (lo, hi) {
            (Some(l), Some(h)) if l.0 <= h.0 => run.extend(dedup(l, h)),
            (Some(l), Some(h)) => run.extend(dedup(h, l)),
            _ => {}
        }
        if gap && !run.is_empty() {
            runs.push(std::mem::take(&mut run));
        }
        start = end;
    }
    if !run.is_empty() {
        runs.push(run);
    }
    runs
}

pub(super) fn dedup(a: (f64, f64), b: (f64, f64)) -> Vec<(f64, f64)> {
    if a == b { vec![a] } else { vec![a, b] }
}

/// The range of an axis: the data's, padded by 5 % (a decade fraction on a log axis), never
/// empty.
pub(super) fn range(values: impl Iterator<Item = f64>, log: bool) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.filter(|v| v.is_finite() && (!log || *v > 0.0)) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if lo > hi {
        return if log { (0.1, 10.0) } else { (-1.0, 1.0) };
    }
    if log {
        // In decades, so that 1e-300..1e300 pads without overflow; at most 200 decades shown
        // (plotters' ticks need hi/lo finite), keeping the top.
        let (a, b) = (lo.log10(), hi.log10());
        let a = a.max(b - 200.0);
        let pad = if b - a < 1e-9 { 0.3 } else { 0.03 * (b - a) };
        return (
            10f64.powf(a - pad).max(f64::MIN_POSITIVE),
            10f64.powf(b + pad).min(f64::MAX),
        );
    }
    // Beyond ±MAX/4 the span itself would overflow (and plotters' ticks with it): clipped.
    let (lo, hi) = (lo.max(-f64::MAX / 4.0), hi.min(f64::MAX / 4.0));
    let span = hi - lo;
    if span <= f64::EPSILON * hi.abs().max(lo.abs()).max(f64::MIN_POSITIVE) {
        let half = if lo == 0.0 { 1.0 } else { lo.abs() * 0.1 };
        return (lo - half, hi + half);
    }
    let pad = 0.05 * span;
    (lo - pad, hi + pad)
}
