//! Analytic conduction series for the tests: 1D eigenfunction expansions of a bar between a
//! Dirichlet wall and a Dirichlet or insulated wall (uniform or linear start), their 2D product,
//! and the two-layer composite slab (transcendental eigenvalues, coefficients by quadrature).

use std::f64::consts::PI;

/// T(s, t) = steady(s) + sum_n c_n sin(k_n s) exp(-alpha k_n^2 t), s from the Dirichlet wall at
/// s = 0 (value `wall`), on [0, length].
pub struct Bar {
    wall: f64,
    slope: f64,
    k: Vec<f64>,
    c: Vec<f64>,
    alpha: f64,
}

const TERMS: usize = 4000;

impl Bar {
    /// Dirichlet `wall` at s = 0 and `far` at s = length, start `start + gradient s`.
    pub fn dirichlet(length: f64, alpha: f64, wall: f64, far: f64, start: f64, gradient: f64) -> Bar {
        let slope = (far - wall) / length;
        let (a, b) = (start - wall, gradient - slope);
        let (k, c) = (1..=TERMS)
            .map(|n| {
                let nf = n as f64;
                let sign = if n % 2 == 0 { 1.0 } else { -1.0 };
                let c = 2.0 * a * (1.0 - sign) / (nf * PI) - 2.0 * b * length * sign / (nf * PI);
                (nf * PI / length, c)
            })
            .unzip();
        Bar {
            wall,
            slope,
            k,
            c,
            alpha,
        }
    }

    /// Dirichlet `wall` at s = 0, insulated at s = length, start `start + gradient s`.
    pub fn insulated(length: f64, alpha: f64, wall: f64, start: f64, gradient: f64) -> Bar {
        let (a, b) = (start - wall, gradient);
        let (k, c) = (1..=TERMS)
            .map(|n| {
                let k = (2 * n - 1) as f64 * PI / (2.0 * length);
                let sign = if n % 2 == 0 { -1.0 } else { 1.0 };
                (k, 2.0 / length * (a / k + b * sign / (k * k)))
            })
            .unzip();
        Bar {
            wall,
            slope: 0.0,
            k,
            c,
            alpha,
        }
    }

    pub fn at(&self, s: f64, t: f64) -> f64 {
        let modes: f64 = self
            .k
            .iter()
            .zip(&self.c)
            .map(|(&k, &c)| c * (k * s).sin() * (-self.alpha * k * k * t).exp())
            .sum();
        self.wall + self.slope * s + modes
    }
}

/// The composite slab: material 1 on [0, a], material 2 on [a, length], Dirichlet `bottom` at
/// 0 and `top` at `length`, uniform start.
pub struct TwoLayers {
    a: f64,
    length: f64,
    k: [f64; 2],
    capacity: [f64; 2],
    bottom: f64,
    top: f64,
    flux: f64,
    /// (omega, amplitude of layer 2, coefficient) of each mode; lambda = omega^2.
    modes: Vec<(f64, f64, f64)>,
}

impl TwoLayers {
    /// Modes with exp(-lambda t_min) above 1e-16.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        a: f64,
        length: f64,
        k: [f64; 2],
        capacity: [f64; 2],
        bottom: f64,
        top: f64,
        start: f64,
        t_min: f64,
    ) -> TwoLayers {
        let b = length - a;
        let flux = (top - bottom) / (a / k[0] + b / k[1]);
        let root = [(k[0] / capacity[0]).sqrt(), (k[1] / capacity[1]).sqrt()];
        let f = |w: f64| {
            let (m1, m2) = (w / root[0], w / root[1]);
            k[0] * m1 * (m1 * a).cos() * (m2 * b).sin() + k[1] * m2 * (m1 * a).sin() * (m2 * b).cos()
        };
        let omega_max = (37.0 / t_min).sqrt();
        let step = PI / (40.0 * (a / root[0] + b / root[1]));
        let mut slab = TwoLayers {
            a,
            length,
            k,
            capacity,
            bottom,
            top,
            flux,
            modes: Vec::new(),
        };
        let mut lo = step * 1e-3;
        while lo < omega_max {
            let hi = lo + step;
            if f(lo) * f(hi) < 0.0 {
                let (mut l, mut h) = (lo, hi);
                for _ in 0..80 {
                    let m = 0.5 * (l + h);
                    if f(l) * f(m) <= 0.0 {
                        h = m;
                    } else {
                        l = m;
                    }
                }
                let w = 0.5 * (l + h);
                let (m1, m2) = (w / root[0], w / root[1]);
                // continuity of T (or, where sin(m2 b) vanishes, of the flux) fixes layer 2
                let amplitude = if (m2 * b).sin().abs() > 0.1 {
                    (m1 * a).sin() / (m2 * b).sin()
                } else {
                    -k[0] * m1 * (m1 * a).cos() / (k[1] * m2 * (m2 * b).cos())
                };
                slab.modes.push((w, amplitude, 0.0));
            }
            lo = hi;
        }
        // coefficients: the capacity-weighted projection of start - steady (Simpson's rule)
        let samples = 40_000;
        for mode in 0..slab.modes.len() {
            let (mut num, mut den) = (0.0, 0.0);
            for i in 0..=samples {
                let y = length * i as f64 / samples as f64;
                let weight = if i == 0 || i == samples {
                    1.0
                } else if i % 2 == 1 {
                    4.0
                } else {
                    2.0
                };
                let c = slab.capacity[usize::from(y > a)];
                let x = slab.shape(mode, y);
                num += weight * c * (start - slab.steady(y)) * x;
                den += weight * c * x * x;
            }
            slab.modes[mode].2 = num / den;
        }
        slab
    }

    fn steady(&self, y: f64) -> f64 {
        if y <= self.a {
            self.bottom + self.flux * y / self.k[0]
        } else {
            self.top - self.flux * (self.length - y) / self.k[1]
        }
    }

    fn shape(&self, mode: usize, y: f64) -> f64 {
        let (w, amplitude, _) = self.modes[mode];
        let layer = usize::from(y > self.a);
        let m = w / (self.k[layer] / self.capacity[layer]).sqrt();
        match layer {
            0 => (m * y).sin(),
            _ => amplitude * (m * (self.length - y)).sin(),
        }
    }

    pub fn at(&self, y: f64, t: f64) -> f64 {
        self.steady(y)
            + (0..self.modes.len())
                .map(|n| self.modes[n].2 * self.shape(n, y) * (-self.modes[n].0.powi(2) * t).exp())
                .sum::<f64>()
    }
}
