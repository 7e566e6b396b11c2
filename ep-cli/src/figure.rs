//! What a picture shows, without how it is drawn: a [`Panel`] is a plain description (curves,
//! axis labels, scale, thinning), so systems can add their own panels (a top's nutation curve,
//! a spin-precession phase) and the [`RunResult`](crate::interface::RunResult) can carry them
//! without depending on the SVG renderer (`output::plot`, feature `cli`).

/// The y axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Scale {
    /// Linear.
    Linear,
    /// Logarithmic (for deviations spanning many decades).
    Log,
}

/// How a long curve is thinned for drawing.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Thinning {
    /// Minimum and maximum of each bucket, in time order (time series).
    Envelope,
    /// Maximum of each bucket (deviations: the worst case stays visible).
    Max,
    /// Every k-th point (parametric curves).
    Stride,
}

/// Line style.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LineStyle {
    /// A data curve.
    Solid,
    /// A reference curve (e.g. a circle of latitude), drawn thin and grey, not in the legend.
    Guide,
    /// Reference values (e.g. a closed form beside the computed curve), drawn as hollow
    /// circles at about [`MARKERS`] points so that the curve under them stays visible; in the
    /// legend. Drawn as a line on a log axis.
    Markers,
    /// A scatter of small filled dots, one per point and none thinned away (a Poincaré
    /// section); not in the legend.
    Dots,
}

/// Circles drawn along a [`LineStyle::Markers`] curve.
pub const MARKERS: usize = 36;

/// One curve of a panel.
#[derive(Debug, Clone, PartialEq)]
pub struct Curve {
    /// Legend text.
    pub label: String,
    /// `(x, y)` points; non-finite ones are skipped.
    pub points: Vec<(f64, f64)>,
    /// Solid or guide.
    pub style: LineStyle,
}

/// One chart: curves, labels, scale.
#[derive(Debug, Clone, PartialEq)]
pub struct Panel {
    /// Caption above the chart.
    pub title: String,
    /// The x axis' quantity with its symbol or unit.
    pub x_label: String,
    /// The y axis' quantity.
    pub y_label: String,
    /// The curves.
    pub curves: Vec<Curve>,
    /// The y axis scale.
    pub y_scale: Scale,
    /// Same scale on both axes (curves in a plane).
    pub equal_aspect: bool,
    /// How long curves are thinned.
    pub thinning: Thinning,
}
