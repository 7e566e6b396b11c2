//! Pictures as SVG (plotters' SVG backend: no system libraries, no fonts; the text is left to
//! the viewer; feature `cli`): [`render_svg`] draws a figure, rows of [`Panel`]s (from
//! [`figure`](crate::figure), which knows nothing of drawing; the standard panels of a run are
//! [`panels`](super::panels)).
//!
//! Long runs are thinned before drawing so that the SVG stays small: time series keep each
//! bucket's minimum and maximum (no spike disappears), deviations keep each bucket's maximum,
//! parametric curves keep every k-th point.

use crate::errors::CliError;
use crate::figure::{Curve, LineStyle, Panel, Scale, Thinning, MARKERS};
use plotters::coord::Shift;
use plotters::prelude::*;

/// Points per curve after thinning.
const MAX_POINTS: usize = 2000;

/// Smallest value drawn on a logarithmic axis; exact zeros are drawn there.
const LOG_FLOOR: f64 = 1e-18;

/// The 10 colours of the Tableau palette (distinct in print and for most colour blindness),
/// then black and a dark olive, so that up to 12 curves get distinct colours.
const COLOURS: [RGBColor; 12] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
    RGBColor(0, 0, 0),
    RGBColor(102, 102, 0),
];

/// A tick label: no `-0.0`, no round-off digits.
fn tick(v: f64) -> String {
    crate::numbers::short(if v.abs() < 1e-12 { 0.0 } else { v })
}

/// Width of a figure in pixels.
pub const WIDTH: u32 = 1200;
/// Height of one row of panels.
pub const ROW_HEIGHT: u32 = 430;

/// Draw a figure (rows of panels under a title) as an SVG document, [`WIDTH`] wide with rows
/// [`ROW_HEIGHT`] high.
pub fn render_svg(title: &str, rows: &[Vec<Panel>]) -> Result<String, CliError> {
    render_svg_sized(title, rows, WIDTH, ROW_HEIGHT)
}

/// [`render_svg`] at another size (a Poincaré section is drawn nearly square).
pub fn render_svg_sized(
    title: &str,
    rows: &[Vec<Panel>],
    width: u32,
    row_height: u32,
) -> Result<String, CliError> {
    let height = 40 + row_height * rows.len() as u32;
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (width, height)).into_drawing_area();
        draw_figure(&root, title, rows)
            .map_err(|e| CliError::numerical(format!("cannot draw the plot: {e}")))?;
        root.present()
            .map_err(|e| CliError::numerical(format!("cannot draw the plot: {e}")))?;
    }
    Ok(svg)
}

type DrawResult = Result<(), Box<dyn std::error::Error>>;

fn draw_figure<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    rows: &[Vec<Panel>],
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE)?;
    let body = root.titled(title, ("sans-serif", 24))?;
    let row_areas = body.split_evenly((rows.len().max(1), 1));
    for (row, area) in rows.iter().zip(row_areas) {
        for (panel, cell) in row.iter().zip(split_row(&area, row)) {
            draw_panel(&cell, panel)?;
        }
    }
    Ok(())
}

/// Split a row: an equal-aspect panel gets a cell about as wide as the row is high (a
/// square plotting area once the axis labels are drawn), the others share the remaining width.
fn split_row<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    row: &[Panel],
) -> Vec<DrawingArea<DB, Shift>> {
    let (w, h) = area.dim_in_pixel();
    let n = row.len().max(1) as u32;
    let squares = row.iter().filter(|p| p.equal_aspect).count() as u32;
    let others = n - squares;
    let (square, rest) = if squares == 0 || others == 0 {
        (w / n, w / n)
    } else {
        let square = (h + 20).min(w / n);
        (square, (w - square * squares) / others)
    };
    let mut cells = Vec::with_capacity(row.len());
    let mut remaining = area.clone();
    for (k, panel) in row.iter().enumerate() {
        if k + 1 == row.len() {
            cells.push(remaining.clone());
            break;
        }
        let width = if panel.equal_aspect { square } else { rest };
        let (left, right) = remaining.split_horizontally(width as i32);
        cells.push(left);
        remaining = right;
    }
    cells
}

/// The x and y ranges of a panel's (finite) points, padded; for log axes the positive range.
fn ranges(panel: &Panel) -> ((f64, f64), (f64, f64)) {
    let mut xs = (f64::INFINITY, f64::NEG_INFINITY);
    let mut ys = (f64::INFINITY, f64::NEG_INFINITY);
    for c in &panel.curves {
        for &(x, y) in &c.points {
            if !(x.is_finite() && y.is_finite()) {
                continue;
            }
            if panel.y_scale == Scale::Log && y <= 0.0 {
                xs = (xs.0.min(x), xs.1.max(x));
                continue;
            }
            xs = (xs.0.min(x), xs.1.max(x));
            ys = (ys.0.min(y), ys.1.max(y));
        }
    }
    if !xs.0.is_finite() {
        xs = (0.0, 1.0);
    }
    if xs.0 == xs.1 {
        xs = (xs.0 - 0.5, xs.1 + 0.5);
    }
    match panel.y_scale {
        Scale::Log => {
            let (lo, hi) = if ys.0.is_finite() {
                (ys.0.max(LOG_FLOOR), ys.1.max(LOG_FLOOR))
            } else {
                (LOG_FLOOR, LOG_FLOOR)
            };
            // Whole decades (plotters labels only the decades inside the range), with room
            // below the data for exact zeros, and at least three decades in all.
            // Two decades of headroom keep the legend (upper left) off the data.
            let lo = 10f64.powf((lo / 10.0).log10().floor());
            let hi = 10f64.powf(hi.log10().ceil() + 2.0).max(lo * 1e3);
            (xs, (lo, hi))
        }
        Scale::Linear => {
            if !ys.0.is_finite() {
                ys = (-1.0, 1.0);
            }
            if ys.0 == ys.1 {
                let pad = ys.0.abs().max(1.0) * 0.1;
                ys = (ys.0 - pad, ys.1 + pad);
            }
            if panel.equal_aspect {
                // A square window around the data with the same span on both axes, with room
                // in a corner for a legend if there is one.
                let room = if panel
                    .curves
                    .iter()
                    .any(|c| c.style != LineStyle::Guide && !c.label.is_empty())
                {
                    1.45
                } else {
                    1.1
                };
                let span = (xs.1 - xs.0).max(ys.1 - ys.0) * room;
                let (cx, cy) = (0.5 * (xs.0 + xs.1), 0.5 * (ys.0 + ys.1));
                return (
                    (cx - span / 2.0, cx + span / 2.0),
                    (cy - span / 2.0, cy + span / 2.0),
                );
            }
            let span = ys.1 - ys.0;
            (xs, (ys.0 - 0.05 * span, ys.1 + 0.05 * span))
        }
    }
}

fn draw_panel<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, panel: &Panel) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let ((x0, x1), (y0, y1)) = ranges(panel);
    let legend = |c: &Curve| c.style != LineStyle::Guide && !c.label.is_empty();
    // Time series, and panels with more entries than fit in a corner, keep their legend to
    // the right of the plot, where it hides no data.
    let entries = panel.curves.iter().filter(|c| legend(c)).count();
    let outside =
        entries > 0 && (panel.thinning == Thinning::Envelope || entries > MAX_CORNER_LEGEND);
    let side = side_legend_width(panel);
    let mut builder = ChartBuilder::on(area);
    builder
        .caption(&panel.title, ("sans-serif", 17))
        .margin(12)
        .margin_right(if outside { side } else { 22 })
        .x_label_area_size(42)
        .y_label_area_size(78);
    match panel.y_scale {
        Scale::Log => {
            // Drawn as log10(y) on a linear axis with a label at every decade: plotters' own
            // log axis leaves most decades unlabelled on ranges of a few decades.
            let (l0, mut l1) = (y0.log10().floor(), y1.log10().ceil());
            // Headroom above the data for the corner legend (upper left), so that it hides
            // no curve: as many decades as the legend's share of the plot's height needs.
            if !outside && entries > 0 {
                let (_, height) = area.dim_in_pixel();
                let plot_height = (f64::from(height) - 100.0).max(50.0);
                let share = (18.0 * entries as f64 + 16.0) / plot_height;
                if share < 0.8 {
                    l1 = l0 + ((l1 - l0) / (1.0 - share)).ceil();
                }
            }
            let decades = (l1 - l0).round() as usize;
            let mut chart = builder.build_cartesian_2d(x0..x1, l0..l1)?;
            chart
                .configure_mesh()
                .x_desc(&panel.x_label)
                .y_desc(&panel.y_label)
                .x_label_formatter(&|v| tick(*v))
                .y_labels(decades + 1)
                .y_label_formatter(&|v| {
                    if (v - v.round()).abs() < 1e-9 {
                        format!("1e{}", v.round() as i64)
                    } else {
                        String::new()
                    }
                })
                .label_style(("sans-serif", 13))
                .axis_desc_style(("sans-serif", 15))
                .draw()?;
            for (k, c) in panel.curves.iter().enumerate() {
                let colour = COLOURS[k % COLOURS.len()];
                for (n, seg) in thin_segments(&c.points, panel.thinning)
                    .into_iter()
                    .enumerate()
                {
                    let pts: Vec<(f64, f64)> = seg
                        .into_iter()
                        .map(|(x, y)| (x, y.max(y0).log10()))
                        .collect();
                    let series = chart.draw_series(LineSeries::new(pts, colour.stroke_width(2)))?;
                    if n == 0 && legend(c) {
                        series.label(c.label.clone()).legend(move |(x, y)| {
                            PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(3))
                        });
                    }
                }
            }
            if outside {
                let entries: Vec<(String, RGBColor)> = panel
                    .curves
                    .iter()
                    .enumerate()
                    .filter(|(_, c)| legend(c))
                    .map(|(k, c)| (c.label.clone(), COLOURS[k % COLOURS.len()]))
                    .collect();
                return draw_side_legend(area, &entries, side);
            }
            chart
                .configure_series_labels()
                .position(SeriesLabelPosition::UpperLeft)
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK.mix(0.4))
                .label_font(("sans-serif", 13))
                .draw()?;
        }
        Scale::Linear => {
            let mut chart = builder.build_cartesian_2d(x0..x1, y0..y1)?;
            chart
                .configure_mesh()
                .x_desc(&panel.x_label)
                .y_desc(&panel.y_label)
                .x_label_formatter(&|v| tick(*v))
                .y_label_formatter(&|v| tick(*v))
                .label_style(("sans-serif", 13))
                .axis_desc_style(("sans-serif", 15))
                .draw()?;
            let mut k = 0;
            for c in &panel.curves {
                let style = match c.style {
                    LineStyle::Guide => BLACK.mix(0.35).stroke_width(1),
                    LineStyle::Solid | LineStyle::Markers | LineStyle::Dots => {
                        k += 1;
                        COLOURS[(k - 1) % COLOURS.len()].stroke_width(2)
                    }
                };
                if c.style == LineStyle::Dots {
                    let finite = c
                        .points
                        .iter()
                        .filter(|p| p.0.is_finite() && p.1.is_finite());
                    chart.draw_series(finite.map(|&p| Circle::new(p, 1, style.color.filled())))?;
                    continue;
                }
                if c.style == LineStyle::Markers {
                    let pts = thin(&segments(&c.points).concat(), Thinning::Stride, MARKERS);
                    let series =
                        chart.draw_series(pts.into_iter().map(|p| Circle::new(p, 4, style)))?;
                    if legend(c) {
                        series
                            .label(c.label.clone())
                            .legend(move |(x, y)| Circle::new((x + 10, y), 4, style));
                    }
                    continue;
                }
                for (n, seg) in thin_segments(&c.points, panel.thinning)
                    .into_iter()
                    .enumerate()
                {
                    let series = chart.draw_series(LineSeries::new(seg, style))?;
                    if n == 0 && legend(c) {
                        series.label(c.label.clone()).legend(move |(x, y)| {
                            PathElement::new(vec![(x, y), (x + 20, y)], style.stroke_width(3))
                        });
                    }
                }
            }
            if outside {
                // Colours follow the non-guide curves' order, as in the drawing above.
                let entries: Vec<(String, RGBColor)> = panel
                    .curves
                    .iter()
                    .filter(|c| c.style != LineStyle::Guide)
                    .enumerate()
                    .filter(|(_, c)| legend(c))
                    .map(|(k, c)| (c.label.clone(), COLOURS[k % COLOURS.len()]))
                    .collect();
                draw_side_legend(area, &entries, side)?;
            } else if panel.curves.iter().any(legend) {
                chart
                    .configure_series_labels()
                    .position(free_left_corner(panel, (x0, x1), (y0, y1)))
                    .background_style(WHITE.mix(0.9))
                    .border_style(BLACK.mix(0.4))
                    .label_font(("sans-serif", 13))
                    .draw()?;
            }
        }
    }
    Ok(())
}

/// Legends with more entries than this go beside the plot instead of into a corner.
const MAX_CORNER_LEGEND: usize = 6;

/// The right margin a side legend needs: the longest label at about 7.5 px a character
/// (13 px sans-serif) after the 26 px sample line, at least the 90 px the time series
/// always had.
fn side_legend_width(panel: &Panel) -> u32 {
    let longest = panel
        .curves
        .iter()
        .filter(|c| c.style != LineStyle::Guide)
        .map(|c| c.label.chars().count())
        .max()
        .unwrap_or(0);
    (34 + (longest as f64 * 7.5).ceil() as u32).max(90)
}

/// A legend drawn by hand in the right margin of `area` (plotters clips its own legend to
/// the plot): one row per entry, a sample line in its colour and the label.
fn draw_side_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[(String, RGBColor)],
    width: u32,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let (w, _) = area.dim_in_pixel();
    for (row, (label, colour)) in entries.iter().enumerate() {
        let (x, y) = (w as i32 - width as i32 + 6, 62 + 18 * row as i32);
        area.draw(&PathElement::new(
            vec![(x, y), (x + 20, y)],
            colour.stroke_width(3),
        ))?;
        area.draw(&Text::new(
            label.clone(),
            (x + 26, y - 7),
            ("sans-serif", 13),
        ))?;
    }
    Ok(())
}

/// The left corner of the plot that the curves leave freer (for the legend): the lower one
/// when more points fall in the upper-left box (left 40 %, top 30 %) than in the lower-left one.
fn free_left_corner(
    panel: &Panel,
    (x0, x1): (f64, f64),
    (y0, y1): (f64, f64),
) -> SeriesLabelPosition {
    let (mut upper, mut lower) = (0usize, 0usize);
    for &(x, y) in panel.curves.iter().flat_map(|c| c.points.iter()) {
        if x <= x0 + 0.4 * (x1 - x0) {
            if y >= y0 + 0.7 * (y1 - y0) {
                upper += 1;
            } else if y <= y0 + 0.3 * (y1 - y0) {
                lower += 1;
            }
        }
    }
    if upper > lower {
        SeriesLabelPosition::LowerLeft
    } else {
        SeriesLabelPosition::UpperLeft
    }
}

/// Buckets of a deviation curve: round-off deviations jump between 0 and a few ulps at every
/// step, and the maximum over a bucket shows their envelope instead of a solid band.
const DEVIATION_BUCKETS: usize = 300;

/// The pieces of a curve between non-finite points (a NaN point is a break, e.g. where a
/// nutation curve crosses the horizon).
pub fn segments(points: &[(f64, f64)]) -> Vec<Vec<(f64, f64)>> {
    let mut out = Vec::new();
    let mut current = Vec::new();
    for &(x, y) in points {
        if x.is_finite() && y.is_finite() {
            current.push((x, y));
        } else if !current.is_empty() {
            out.push(std::mem::take(&mut current));
        }
    }
    if !current.is_empty() {
        out.push(current);
    }
    out
}

/// The curve's segments, thinned as asked to about `MAX_POINTS` points in all.
pub fn thin_segments(points: &[(f64, f64)], how: Thinning) -> Vec<Vec<(f64, f64)>> {
    let segs = segments(points);
    let total: usize = segs.iter().map(Vec::len).sum();
    let budget = match how {
        Thinning::Max => DEVIATION_BUCKETS,
        _ => MAX_POINTS,
    };
    segs.iter()
        .map(|seg| {
            let share = (budget * seg.len()).div_ceil(total.max(1)).max(2);
            thin(seg, how, share)
        })
        .collect()
}

/// At most about `max_points` points of a finite curve, thinned as asked; the first and last
/// points are kept.
pub fn thin(points: &[(f64, f64)], how: Thinning, max_points: usize) -> Vec<(f64, f64)> {
    if points.len() <= max_points {
        return points.to_vec();
    }
    let last = points[points.len() - 1];
    let mut out = Vec::with_capacity(max_points + 2);
    match how {
        Thinning::Stride => {
            let k = points.len().div_ceil(max_points);
            out.extend(points.iter().step_by(k).copied());
        }
        Thinning::Envelope | Thinning::Max => {
            let buckets = if how == Thinning::Envelope {
                (max_points / 2).max(1)
            } else {
                max_points
            };
            let size = points.len().div_ceil(buckets);
            for chunk in points.chunks(size) {
                let by_y = |a: &&(f64, f64), b: &&(f64, f64)| a.1.total_cmp(&b.1);
                let (Some(lo), Some(hi)) = (chunk.iter().min_by(by_y), chunk.iter().max_by(by_y))
                else {
                    continue;
                };
                if how == Thinning::Max {
                    out.push(*hi);
                } else if lo.0 <= hi.0 {
                    out.extend([*lo, *hi]);
                } else {
                    out.extend([*hi, *lo]);
                }
            }
        }
    }
    if out.last() != Some(&last) {
        out.push(last);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn panel(curves: Vec<Curve>, y_scale: Scale) -> Panel {
        Panel {
            title: "t".into(),
            x_label: "x".into(),
            y_label: "y".into(),
            curves,
            y_scale,
            equal_aspect: false,
            thinning: Thinning::Envelope,
        }
    }

    #[test]
    fn thinning_keeps_extremes_and_the_last_point() {
        let pts: Vec<(f64, f64)> = (0..100_000)
            .map(|k| (k as f64, if k == 31_337 { 9.0 } else { 0.0 }))
            .collect();
        for how in [Thinning::Envelope, Thinning::Max] {
            let t = thin(&pts, how, MAX_POINTS);
            assert!(t.len() <= MAX_POINTS + 1);
            assert!(t.contains(&(31_337.0, 9.0)), "{how:?} lost the spike");
            assert_eq!(t.last(), Some(&(99_999.0, 0.0)));
            assert!(t.windows(2).all(|w| w[0].0 <= w[1].0), "time order kept");
        }
        let t = thin(&pts, Thinning::Stride, MAX_POINTS);
        assert!(t.len() <= MAX_POINTS + 1 && t[0] == (0.0, 0.0));
    }

    #[test]
    fn non_finite_points_break_curves() {
        let pts = [
            (0.0, 1.0),
            (1.0, 2.0),
            (f64::NAN, f64::NAN),
            (2.0, 3.0),
            (3.0, f64::INFINITY),
        ];
        assert_eq!(
            segments(&pts),
            vec![vec![(0.0, 1.0), (1.0, 2.0)], vec![(2.0, 3.0)]]
        );
        assert!(thin_segments(&[(f64::NAN, 0.0)], Thinning::Stride).is_empty());
    }

    #[test]
    fn log_ranges_cover_the_data_and_survive_zeros() {
        let c = Curve {
            label: "e".into(),
            points: vec![(0.0, 0.0), (1.0, 1e-15), (2.0, 1e-12)],
            style: LineStyle::Solid,
        };
        let ((x0, x1), (y0, y1)) = ranges(&panel(vec![c], Scale::Log));
        assert_eq!((x0, x1), (0.0, 2.0));
        assert!(y0 <= 1e-15 && y1 >= 1e-12 && y0 > 0.0);
        let zero = Curve {
            label: "z".into(),
            points: vec![(0.0, 0.0), (1.0, 0.0)],
            style: LineStyle::Solid,
        };
        let (_, (y0, y1)) = ranges(&panel(vec![zero], Scale::Log));
        assert!(y0 > 0.0 && y1 > y0);
    }

    #[test]
    fn markers_are_circles_with_a_legend() {
        let points: Vec<(f64, f64)> = (0..1000).map(|k| (k as f64, -0.2 * k as f64)).collect();
        let line = Curve {
            label: "theta".into(),
            points: points.clone(),
            style: LineStyle::Solid,
        };
        let marks = Curve {
            label: "closed form".into(),
            points,
            style: LineStyle::Markers,
        };
        let mut p = panel(vec![line, marks], Scale::Linear);
        p.thinning = Thinning::Stride;
        let svg = render_svg("m", &[vec![p]]).unwrap();
        let circles = svg.matches("<circle").count();
        // About MARKERS along the curve, one more in the legend.
        assert!((MARKERS / 2..=MARKERS + 2).contains(&circles), "{circles}");
        assert!(svg.contains(">\nclosed form\n</text>"));
    }

    #[test]
    fn svg_has_labels_and_curves() {
        let c = Curve {
            label: "p1".into(),
            points: vec![(0.0, 1.0), (1.0, 2.0)],
            style: LineStyle::Solid,
        };
        let svg = render_svg("demo", &[vec![panel(vec![c], Scale::Linear)]]).unwrap();
        assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
        // plotters puts each text on its own line inside <text>.
        assert!(
            svg.contains(">\np1\n</text>") && svg.contains(">\ndemo\n</text>"),
            "{svg}"
        );
        assert!(svg.contains("<polyline"));
    }
}
