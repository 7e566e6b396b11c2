//! Stage sums of the explicit Runge–Kutta methods (Dopri5, DOP853), written out over the
//! tableau's nonzero entries as one pass over the components: no zero coefficients multiplied,
//! no nalgebra temporaries for the partial sums.
//!
//! The sums are evaluated left to right in the order the stages are listed, and `h` multiplies
//! the finished sum, so `stage_input!(x, h; a1, k1; a2, k2)` rounds exactly like the vector
//! expression `x + (k1 * a1 + k2 * a2) * h`.

/// `sum_j w_j k_j[i]` over the listed stages (a nonempty list), left to right.
macro_rules! weighted {
    ($i:ident; $w0:expr, $k0:ident $(; $w:expr, $k:ident)*) => {
        $w0 * $k0[$i] $(+ $w * $k[$i])*
    };
}

/// Write the stage input `x + h sum_j a_j k_j` into the buffer `y`, one pass over the
/// components.
macro_rules! stage_input {
    ($y:expr; $x:ident, $h:ident; $($w:expr, $k:ident);+) => {{
        // Slices of one length, so the loop indexes without bounds checks at a run-time
        // dimension as at a fixed one.
        let y = (&mut *$y).as_mut_slice();
        let n = y.len();
        let $x = &$x.as_slice()[..n];
        $(let $k = &$k.as_slice()[..n];)+
        for i in 0..n {
            y[i] = $x[i] + $h * ($crate::integrators::stages::weighted!(i; $($w, $k);+));
        }
    }};
}

pub(crate) use stage_input;
pub(crate) use weighted;
