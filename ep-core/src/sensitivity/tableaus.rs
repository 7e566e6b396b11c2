//! The Butcher tableaus of every [`Method`], as the step derivatives read them: the stage
//! matrix `A`, the weights `b` and the nodes `c`. Each is taken from the integrator's own
//! constants, so the derivative is that of the map the integrator computes.

use crate::Error;
use crate::Method;
use crate::integrators::gauss_tableau::GaussTableau;
use crate::integrators::{dop853_tableau, dopri5};

/// A Runge–Kutta tableau, explicit (`A` strictly lower triangular) or collocation (full `A`).
pub(crate) struct Tableau {
    /// `a[i][j]`, row `i` of length `s`.
    pub(crate) a: Vec<Vec<f64>>,
    /// The weights of the propagated solution.
    pub(crate) b: Vec<f64>,
    /// The nodes.
    pub(crate) c: Vec<f64>,
    /// Whether the stages are implicit (Gauss–Legendre collocation).
    pub(crate) implicit: bool,
}

fn explicit(a: Vec<Vec<f64>>, b: Vec<f64>, c: Vec<f64>) -> Tableau {
    Tableau {
        a,
        b,
        c,
        implicit: false,
    }
}

fn collocation<const S: usize>(tableau: &GaussTableau<S>) -> Tableau {
    Tableau {
        a: tableau.a().iter().map(|row| row.to_vec()).collect(),
        b: tableau.b().to_vec(),
        c: tableau.c().to_vec(),
        implicit: true,
    }
}

/// Classical RK4 (as `integrators::rk4` computes it).
fn rk4() -> Tableau {
    let (z, half, sixth, third) = (0.0, 0.5, 1.0 / 6.0, 1.0 / 3.0);
    explicit(
        vec![
            vec![z; 4],
            vec![half, z, z, z],
            vec![z, half, z, z],
            vec![z, z, 1.0, z],
        ],
        vec![sixth, third, third, sixth],
        vec![z, half, half, 1.0],
    )
}

/// Dormand–Prince 5(4): the six stages of the propagated 5th-order solution (the seventh,
/// FSAL, stage is the next step's first).
fn dopri5() -> Tableau {
    use dopri5::*;
    let z = 0.0;
    explicit(
        vec![
            vec![z; 6],
            vec![A21, z, z, z, z, z],
            vec![A31, A32, z, z, z, z],
            vec![A41, A42, A43, z, z, z],
            vec![A51, A52, A53, A54, z, z],
            vec![A61, A62, A63, A64, A65, z],
        ],
        vec![B1, z, B3, B4, B5, B6],
        vec![z, C2, C3, C4, C5, 1.0],
    )
}

/// DOP853: the twelve stages of the 8th-order solution.
fn dop853() -> Tableau {
    use dop853_tableau::{A, B, C};
    explicit(
        A.iter().map(|row| row.to_vec()).collect(),
        B.to_vec(),
        C.to_vec(),
    )
}

/// The tableau of `method`, or [`Error::InvalidSetting`] for the methods that are not
/// Runge–Kutta methods in the state's coordinates (the coadjoint-orbit methods step by
/// exponentials of the algebra's action, whose derivative is not implemented).
pub(crate) fn of(method: Method) -> Result<Tableau, Error> {
    Ok(match method {
        Method::Rk4 => rk4(),
        Method::Dopri5 => dopri5(),
        Method::Dop853 => dop853(),
        Method::ImplicitMidpoint => collocation(&GaussTableau::cached_midpoint()),
        Method::Gauss4 => collocation(&GaussTableau::cached_gauss4()),
        Method::Gauss6 => collocation(&GaussTableau::cached_gauss6()),
        Method::Rkmk4
        | Method::LiePoissonVariational
        | Method::Rkmk45
        | Method::Rkmk853
        | Method::Cfree4
        | Method::CrouchGrossman3
        | Method::LiePoissonVariational4 => {
            return Err(Error::invalid(
                "method",
                method.name(),
                "sensitivities follow the derivative of a Runge-Kutta map in the state's coordinates; \
                 this method steps by exponentials of the algebra's action, whose derivative is not \
                 implemented: use gauss6 (or any other method) for sensitivities",
            ));
        }
    })
}
