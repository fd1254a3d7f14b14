//! A function tabulated once on a uniform grid and interpolated linearly: the physics tables of
//! docs/model.md §2–4 are built at initialisation so the step loop does only lookups.

use crate::maths;

/// One function on a uniform grid: the one-column case of `UniformTableN`.
#[derive(Clone, Debug)]
pub struct UniformTable(UniformTableN<1>);

impl UniformTable {
    /// `n >= 2` samples of `f` from `x0` to `x1` inclusive, at `nodes(x0, x1, n)`.
    pub fn from_fn(x0: f64, x1: f64, n: usize, f: impl FnMut(f64) -> f64) -> Self {
        assert!(n >= 2 && x1 > x0);
        Self::on_nodes(x0, x1, nodes(x0, x1, n).map(f).collect())
    }

    /// The table of `values` at `nodes(x0, x1, values.len())`, spaced as `from_fn` spaces them
    /// (`from_values` can differ in the last bit of 1/dx).
    pub fn on_nodes(x0: f64, x1: f64, values: Vec<f64>) -> Self {
        assert!(values.len() >= 2 && x1 > x0);
        let dx = spacing(x0, x1, values.len());
        UniformTable(UniformTableN::with_spacing(x0, 1.0 / dx, values.into_iter().map(|v| [v]).collect()))
    }

    pub fn from_values(x0: f64, x1: f64, values: Vec<f64>) -> Self {
        UniformTable(UniformTableN::from_values(x0, x1, values.into_iter().map(|v| [v]).collect()))
    }

    /// Linear interpolation, clamped to the end values outside the range.
    #[inline]
    pub fn eval(&self, x: f64) -> f64 {
        self.0.eval(x)[0]
    }

    pub fn values(&self) -> &[f64] {
        self.0.values.as_flattened()
    }

    pub fn x(&self, i: usize) -> f64 {
        self.0.x0 + i as f64 / self.0.inv_dx
    }
}

/// The `n >= 2` nodes of a uniform grid from `x0` to `x1` inclusive, as the tables sample them.
pub fn nodes(x0: f64, x1: f64, n: usize) -> impl Iterator<Item = f64> {
    let dx = spacing(x0, x1, n);
    (0..n).map(move |i| x0 + dx * i as f64)
}

/// The spacing of `n` nodes from `x0` to `x1` inclusive.
fn spacing(x0: f64, x1: f64, n: usize) -> f64 {
    (x1 - x0) / (n - 1) as f64
}

/// Gauss–Legendre nodes and weights on [-1, 1] (Newton on P_n), for the stiffness integrals.
pub fn gauss_legendre(n: usize) -> Vec<(f64, f64)> {
    use std::f64::consts::PI;
    (0..n)
        .map(|i| {
            let mut x = maths::cos(PI * (i as f64 + 0.75) / (n as f64 + 0.5));
            let mut dp = 0.0;
            for _ in 0..100 {
                let (mut p0, mut p1) = (1.0, x);
                for k in 2..=n {
                    let p2 = ((2 * k - 1) as f64 * x * p1 - (k - 1) as f64 * p0) / k as f64;
                    p0 = p1;
                    p1 = p2;
                }
                dp = n as f64 * (x * p1 - p0) / (x * x - 1.0);
                let dx = p1 / dp;
                x -= dx;
                if dx.abs() < 1e-16 {
                    break;
                }
            }
            (x, 2.0 / ((1.0 - x * x) * dp * dp))
        })
        .collect()
}

/// Integral of f over [a, b] by composite Gauss–Legendre (`panels` panels of the given rule).
pub fn integrate(rule: &[(f64, f64)], panels: usize, a: f64, b: f64, mut f: impl FnMut(f64) -> f64) -> f64 {
    let h = (b - a) / panels as f64;
    let mut sum = 0.0;
    for p in 0..panels {
        let mid = a + h * (p as f64 + 0.5);
        for &(x, w) in rule {
            sum += w * f(mid + 0.5 * h * x);
        }
    }
    0.5 * h * sum
}

/// N functions tabulated on one uniform grid, stored interleaved: one index computation and one
/// cache line per lookup of all N (the corner tables of docs/model.md §5.1).
#[derive(Clone, Debug)]
pub struct UniformTableN<const N: usize> {
    x0: f64,
    inv_dx: f64,
    values: Vec<[f64; N]>,
    /// The last node's index as a number, for the lookup's range test.
    last: f64,
}

impl<const N: usize> UniformTableN<N> {
    pub fn from_values(x0: f64, x1: f64, values: Vec<[f64; N]>) -> Self {
        assert!(values.len() >= 2 && x1 > x0);
        Self::with_spacing(x0, (values.len() - 1) as f64 / (x1 - x0), values)
    }

    fn with_spacing(x0: f64, inv_dx: f64, values: Vec<[f64; N]>) -> Self {
        // `eval`'s unchecked conversion relies on both: the last index exact as an f64, and so
        // below i64::MAX (a table of zero-sized rows could otherwise be longer).
        const { assert!(N > 0, "a table has at least one column") };
        assert!(values.len() <= 1 << 53, "a table of at most 2^53 nodes");
        UniformTableN { x0, inv_dx, last: (values.len() - 1) as f64, values }
    }

    /// Linear interpolation of all N, clamped to the end values outside the range.
    #[inline]
    pub fn eval(&self, x: f64) -> [f64; N] {
        let t = (x - self.x0) * self.inv_dx;
        if t <= 0.0 {
            return self.values[0];
        }
        // The cell is trunc(t): at or past the last node (t >= last, as last is a whole number)
        // the end value. A NaN t passes both tests and takes cell 0, as `t as usize` would.
        if t >= self.last {
            return self.values[self.values.len() - 1];
        }
        let i = if t < self.last {
            // SAFETY: 0 < t < last here, so t is finite and trunc(t) < last <= 2^53 fits an i64
            // (`with_spacing` asserts the bound); the one conversion instruction then gives what
            // `t as usize` would, without its saturation checks (the table lookups are the step
            // loop's hottest code).
            unsafe { t.to_int_unchecked::<i64>() }
        } else {
            // Only a NaN t gets here.
            0
        };
        // i64 to f64 is one instruction, usize to f64 several; the same whole number either way.
        let f = t - i as f64;
        let i = i as usize;
        // One bounds check for both nodes.
        let [a, b] = &self.values[i..i + 2] else { unreachable!("a two-node slice") };
        std::array::from_fn(|k| a[k] + (b[k] - a[k]) * f)
    }
}
