//! Two-dimensional grids for any periodically forced system: a map over two parameters,
//! each cell labelled as a sweep point is ([`crate::analysis::param_sweep::run_point`]),
//! and the basins of attraction over two state components at one parameter point, each
//! cell labelled by the attractor its run reaches ([`crate::analysis::attractors::identify`]).
//!
//! Cells are independent runs on the core's worker pool, in row-major order (the second
//! axis outer): cell `iy · nx + ix` has the first axis's value `ix` and the second's `iy`.
//! The results do not depend on the thread count.
//!
//! ```
//! use wheelrail_core::analysis::attractors::BasinLabel;
//! use wheelrail_core::analysis::param_map::{StateAxis, basins};
//! use wheelrail_core::analysis::param_sweep::SweepOptions;
//! use wheelrail_core::reference::Duffing;
//! // The unforced double well x'' + 0.2x' − x + x³ = 0: x0 = ±0.5 at rest go to x = ±1.
//! let sys = Duffing { delta: 0.2, alpha: -1.0, beta: 1.0, gamma: 0.0, omega: 1.0 };
//! let opts = SweepOptions { transient: 60, record: 8, ..SweepOptions::default() };
//! let x = StateAxis { component: 0, values: vec![-0.5, 0.5] };
//! let v = StateAxis { component: 1, values: vec![0.0] };
//! let b = basins(&sys, &x, &v, [0.0, 0.0], &opts, &Default::default()).unwrap();
//! assert_eq!(b.basins.attractors.len(), 2);
//! assert_eq!(b.basins.labels[1], BasinLabel::Attractor { id: 2 });
//! ```

use crate::analysis::attractors::{BasinRun, Basins, MatchOptions, identify};
use crate::analysis::param_sweep::{
    MAX_POINTS, PointData, SweepError, SweepOptions, check_state, check_values, run_point,
};
use crate::analysis::pool::worker_pool;
use crate::error::{IntegrationError, ParamError, check_finite};
use crate::system::Forced;
use crate::tangent::TangentDim;
use rayon::prelude::*;

/// One axis of a parameter map: the parameter and its values.
#[derive(Debug, Clone, PartialEq)]
pub struct ParamAxis<P> {
    /// The parameter.
    pub param: P,
    /// Its values.
    pub values: Vec<f64>,
}

/// One axis of a basin grid: a state component and its values.
#[derive(Debug, Clone, PartialEq)]
pub struct StateAxis {
    /// The index of the state component.
    pub component: usize,
    /// Its values.
    pub values: Vec<f64>,
}

/// A parameter map: per cell (row-major, the second axis outer) the point's data or the
/// error that stopped it.
#[derive(Debug, Clone, PartialEq)]
pub struct ParamMap<const N: usize> {
    /// The first axis's values.
    pub x: Vec<f64>,
    /// The second axis's values.
    pub y: Vec<f64>,
    /// The cells.
    pub cells: Vec<Result<PointData<N>, IntegrationError>>,
}

/// A basin grid: per cell (row-major, the second axis outer) its start state and run, and
/// the attractors found on the grid with every cell's label.
#[derive(Debug, Clone, PartialEq)]
pub struct BasinGrid<const N: usize> {
    /// The first axis's values.
    pub x: Vec<f64>,
    /// The second axis's values.
    pub y: Vec<f64>,
    /// The start state of each cell.
    pub starts: Vec<[f64; N]>,
    /// Each cell's run (with its final state), or the error that stopped it.
    pub cells: Vec<Result<PointData<N>, IntegrationError>>,
    /// The attractors and each cell's label.
    pub basins: Basins,
}

fn grid_size(nx: usize, ny: usize) -> Result<usize, ParamError> {
    let total = nx.saturating_mul(ny);
    if total > MAX_POINTS {
        return Err(ParamError::new(
            "grid points",
            total as f64,
            format!("must be at most {MAX_POINTS}"),
        ));
    }
    Ok(total)
}

/// The parameter map of `sys` over `x` and `y` (two different parameters), every cell run
/// from `start` as an independent sweep point (`opts.mode` is not used).
pub fn param_map<S: Forced<N> + TangentDim<N, M>, const N: usize, const M: usize>(
    sys: &S,
    x: &ParamAxis<S::Param>,
    y: &ParamAxis<S::Param>,
    start: [f64; N],
    opts: &SweepOptions,
) -> Result<ParamMap<N>, SweepError> {
    param_map_cancellable(sys, x, y, start, opts, &|| false)
}

/// [`param_map`], asking `cancel` before each cell (as [`super::param_sweep::sweep_cancellable`]).
pub fn param_map_cancellable<S: Forced<N> + TangentDim<N, M>, const N: usize, const M: usize>(
    sys: &S,
    x: &ParamAxis<S::Param>,
    y: &ParamAxis<S::Param>,
    start: [f64; N],
    opts: &SweepOptions,
    cancel: &(dyn Fn() -> bool + Sync),
) -> Result<ParamMap<N>, SweepError> {
    opts.validate()?;
    if x.param == y.param {
        return Err(ParamError::text(
            "y parameter",
            &y.param.to_string(),
            "must differ from the x parameter",
        )
        .into());
    }
    check_values(sys, x.param, &x.values)?;
    check_values(sys, y.param, &y.values)?;
    check_state("start", &start)?;
    let (nx, ny) = (x.values.len(), y.values.len());
    let total = grid_size(nx, ny)?;
    let (pool, _) = worker_pool(opts.threads)?;
    let cells: Option<Vec<_>> = pool.install(|| {
        (0..total)
            .into_par_iter()
            .map(|k| {
                (!cancel()).then(|| {
                    let (vx, vy) = (x.values[k % nx], y.values[k / nx]);
                    let cell = sys
                        .with_param(x.param, vx)
                        .and_then(|s| s.with_param(y.param, vy))?;
                    run_point(&cell, start, opts)
                })
            })
            .collect()
    });
    Ok(ParamMap {
        x: x.values.clone(),
        y: y.values.clone(),
        cells: cells.ok_or(SweepError::Cancelled)?,
    })
}

/// The basins of `sys` over state components `x` and `y` (two different ones) of `base`
/// (the other components fixed), each cell run as a sweep point (at the section's phase,
/// `opts.phase`) and labelled by the attractor it reaches, by the matching rule of
/// [`crate::analysis::attractors`] with `matching` (on the record's label by the one rule).
pub fn basins<S: Forced<N> + TangentDim<N, M>, const N: usize, const M: usize>(
    sys: &S,
    x: &StateAxis,
    y: &StateAxis,
    base: [f64; N],
    opts: &SweepOptions,
    matching: &MatchOptions,
) -> Result<BasinGrid<N>, SweepError> {
    basins_cancellable(sys, x, y, base, opts, matching, &|| false)
}

/// [`basins`], asking `cancel` before each cell (as [`super::param_sweep::sweep_cancellable`]).
pub fn basins_cancellable<S: Forced<N> + TangentDim<N, M>, const N: usize, const M: usize>(
    sys: &S,
    x: &StateAxis,
    y: &StateAxis,
    base: [f64; N],
    opts: &SweepOptions,
    matching: &MatchOptions,
    cancel: &(dyn Fn() -> bool + Sync),
) -> Result<BasinGrid<N>, SweepError> {
    opts.validate()?;
    for (name, axis) in [("x component", x), ("y component", y)] {
        if axis.component >= N {
            return Err(ParamError::new(
                name,
                axis.component as f64,
                format!("must be a state index below {N}"),
            )
            .into());
        }
        if axis.values.is_empty() {
            return Err(ParamError::new(name, axis.component as f64, "has no values").into());
        }
        for (i, v) in axis.values.iter().enumerate() {
            check_finite(&format!("{name} values[{i}]"), *v)?;
        }
    }
    if x.component == y.component {
        return Err(ParamError::new(
            "y component",
            y.component as f64,
            "must differ from the x component",
        )
        .into());
    }
    crate::error::check_positive("match tol", matching.tol)?;
    check_state("base", &base)?;
    let (nx, ny) = (x.values.len(), y.values.len());
    let total = grid_size(nx, ny)?;
    let starts: Vec<[f64; N]> = (0..total)
        .map(|k| {
            let mut s = base;
            s[x.component] = x.values[k % nx];
            s[y.component] = y.values[k / nx];
            s
        })
        .collect();
    let (pool, _) = worker_pool(opts.threads)?;
    let cells: Option<Vec<Result<PointData<N>, IntegrationError>>> = pool.install(|| {
        starts
            .par_iter()
            .map(|s| (!cancel()).then(|| run_point(sys, *s, opts)))
            .collect()
    });
    let cells = cells.ok_or(SweepError::Cancelled)?;
    let runs: Vec<Result<BasinRun, IntegrationError>> = cells
        .iter()
        .map(|c| {
            c.as_ref().map_err(Clone::clone).map(|d| {
                let strobe: Vec<[f64; N]> = d.section.iter().map(|p| p.state).collect();
                BasinRun::of_record(
                    &strobe,
                    d.periodicity,
                    d.class,
                    d.lyapunov,
                    d.lyapunov_error.clone(),
                    d.transient_used,
                    d.stats.accepted_steps,
                )
            })
        })
        .collect();
    let start_vecs: Vec<Vec<f64>> = starts.iter().map(|s| s.to_vec()).collect();
    let basins = identify(&runs, &start_vecs, matching);
    Ok(BasinGrid {
        x: x.values.clone(),
        y: y.values.clone(),
        starts,
        cells,
        basins,
    })
}
