//! The gamma laws of §5.2 and their fits: the k-gamma of Aste,
//! P(u) = k^k / Γ(k) u^(k-1) e^(-k u), and the two-parameter gamma of the report (eq. 5.7),
//! f(u) = u^(a-1) e^(-u/b) / (b^a Γ(a)); maximum likelihood on the samples and least squares on
//! the histogram, each with its standard error. The special functions (ln Γ, ψ, ψ', the
//! regularised incomplete gamma) are written here: a few lines each, to 1e-13 or better.

/// ln Γ(x) for x > 0 (Lanczos, g = 7, n = 9; relative error < 1e-14).
pub fn ln_gamma(x: f64) -> f64 {
    const G: [f64; 9] = [
        0.999_999_999_999_809_9,
        676.520_368_121_885_1,
        -1_259.139_216_722_402_8,
        771.323_428_777_653_1,
        -176.615_029_162_140_6,
        12.507_343_278_686_905,
        -0.138_571_095_265_720_12,
        9.984_369_578_019_572e-6,
        1.505_632_735_149_311_6e-7,
    ];
    if x < 0.5 {
        // reflection
        let pi = std::f64::consts::PI;
        return (pi / (pi * x).sin()).ln() - ln_gamma(1.0 - x);
    }
    let x = x - 1.0;
    let mut a = G[0];
    let t = x + 7.5;
    for (i, g) in G.iter().enumerate().skip(1) {
        a += g / (x + i as f64);
    }
    0.5 * (2.0 * std::f64::consts::PI).ln() + (x + 0.5) * t.ln() - t + a.ln()
}

/// The digamma function ψ(x) = d ln Γ / dx, x > 0 (recurrence to x ≥ 10, then the asymptotic
/// series).
pub fn digamma(mut x: f64) -> f64 {
    let mut r = 0.0;
    while x < 10.0 {
        r -= 1.0 / x;
        x += 1.0;
    }
    let f = 1.0 / (x * x);
    r + x.ln()
        - 0.5 / x
        - f * (1.0 / 12.0
            - f * (1.0 / 120.0 - f * (1.0 / 252.0 - f * (1.0 / 240.0 - f * (1.0 / 132.0)))))
}

/// The trigamma function ψ'(x), x > 0.
pub fn trigamma(mut x: f64) -> f64 {
    let mut r = 0.0;
    while x < 10.0 {
        r += 1.0 / (x * x);
        x += 1.0;
    }
    let f = 1.0 / (x * x);
    r + 1.0 / x
        + f / 2.0
        + f / x * (1.0 / 6.0 - f * (1.0 / 30.0 - f * (1.0 / 42.0 - f * (1.0 / 30.0))))
}

/// The regularised lower incomplete gamma P(a, x) (series below a + 1, continued fraction
/// above).
pub fn gamma_p(a: f64, x: f64) -> f64 {
    if x <= 0.0 {
        return 0.0;
    }
    let lnpre = a * x.ln() - x - ln_gamma(a);
    if x < a + 1.0 {
        let mut sum = 1.0 / a;
        let mut term = sum;
        let mut n = a;
        for _ in 0..10_000 {
            n += 1.0;
            term *= x / n;
            sum += term;
            if term.abs() < sum.abs() * 1e-16 {
                break;
            }
        }
        (sum.ln() + lnpre).exp()
    } else {
        // Lentz's continued fraction for Q
        let tiny = 1e-300;
        let mut b = x + 1.0 - a;
        let mut c = 1.0 / tiny;
        let mut d = 1.0 / b;
        let mut h = d;
        for i in 1..10_000 {
            let an = -(i as f64) * (i as f64 - a);
            b += 2.0;
            d = an * d + b;
            if d.abs() < tiny {
                d = tiny;
            }
            c = b + an / c;
            if c.abs() < tiny {
                c = tiny;
            }
            d = 1.0 / d;
            let del = d * c;
            h *= del;
            if (del - 1.0).abs() < 1e-16 {
                break;
            }
        }
        1.0 - (lnpre.exp() * h)
    }
}

/// Density of the k-gamma at u (0 for u ≤ 0).
pub fn k_gamma_pdf(k: f64, u: f64) -> f64 {
    if u <= 0.0 {
        return 0.0;
    }
    (k * k.ln() - ln_gamma(k) + (k - 1.0) * u.ln() - k * u).exp()
}

/// Density of the two-parameter gamma (eq. 5.7) at u.
pub fn gamma_pdf(a: f64, b: f64, u: f64) -> f64 {
    if u <= 0.0 {
        return 0.0;
    }
    ((a - 1.0) * u.ln() - u / b - a * b.ln() - ln_gamma(a)).exp()
}

/// A fitted parameter and its standard error.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Estimate {
    pub value: f64,
    pub error: f64,
}

/// Maximum-likelihood fit of the k-gamma to samples u > 0 (non-positive samples must be left
/// out by the caller). The score equation ln k + 1 − ψ(k) + ⟨ln u⟩ − ⟨u⟩ = 0 is solved by
/// Newton's method; the standard error is 1/√(n (ψ'(k) − 1/k)) (Fisher information).
pub fn fit_k_mle(u: &[f64]) -> Option<Estimate> {
    let n = u.len();
    if n < 2 {
        return None;
    }
    let mean = u.iter().sum::<f64>() / n as f64;
    let mean_ln = u.iter().map(|x| x.ln()).sum::<f64>() / n as f64;
    let s = mean_ln - mean;
    // g(k) = ln k + 1 − ψ(k) + s is decreasing from +∞ to 1 + s; 1 + s < 0 by Jensen unless all
    // samples are equal to 1.
    if !s.is_finite() || s + 1.0 >= 0.0 {
        return None;
    }
    let g = |k: f64| k.ln() + 1.0 - digamma(k) + s;
    let dg = |k: f64| 1.0 / k - trigamma(k);
    // start from the usual approximation for ln k − ψ(k) ≈ 1/(2k)
    let mut k = (0.5 / -(s + 1.0)).max(1e-3);
    for _ in 0..100 {
        let step = g(k) / dg(k);
        let mut next = k - step;
        if next <= 0.0 {
            next = k / 2.0;
        }
        let done = (next - k).abs() <= 1e-14 * k;
        k = next;
        if done {
            break;
        }
    }
    if !k.is_finite() || g(k).abs() > 1e-8 {
        return None;
    }
    let info = n as f64 * (trigamma(k) - 1.0 / k);
    Some(Estimate {
        value: k,
        error: 1.0 / info.sqrt(),
    })
}

/// Maximum-likelihood fit of the two-parameter gamma (eq. 5.7): shape a from
/// ln a − ψ(a) = ln⟨u⟩ − ⟨ln u⟩, scale b = ⟨u⟩ / a; errors from the inverse Fisher information.
/// When u is normalised by the sample mean (⟨u⟩ = 1) this is the k-gamma: a = k, b = 1/k.
pub fn fit_gamma_mle(u: &[f64]) -> Option<(Estimate, Estimate)> {
    let n = u.len() as f64;
    if u.len() < 2 {
        return None;
    }
    let mean = u.iter().sum::<f64>() / n;
    let mean_ln = u.iter().map(|x| x.ln()).sum::<f64>() / n;
    let r = mean.ln() - mean_ln;
    if !r.is_finite() || r <= 0.0 {
        return None;
    }
    let mut a = ((3.0 - r + ((r - 3.0).powi(2) + 24.0 * r).sqrt()) / (12.0 * r)).max(1e-3);
    for _ in 0..100 {
        let f = a.ln() - digamma(a) - r;
        let df = 1.0 / a - trigamma(a);
        let mut next = a - f / df;
        if next <= 0.0 {
            next = a / 2.0;
        }
        let done = (next - a).abs() <= 1e-14 * a;
        a = next;
        if done {
            break;
        }
    }
    let b = mean / a;
    // Fisher information per sample: [[ψ'(a), 1/b], [1/b, a/b²]]
    let det = trigamma(a) * a / (b * b) - 1.0 / (b * b);
    let va = (a / (b * b)) / det / n;
    let vb = trigamma(a) / det / n;
    Some((
        Estimate {
            value: a,
            error: va.sqrt(),
        },
        Estimate {
            value: b,
            error: vb.sqrt(),
        },
    ))
}

/// Mean density of the k-gamma over the bin [lo, hi]: what a histogram bin estimates (the
/// density at the bin's centre is lower at the peak by about k² w²/24 of itself, a bias of a
/// few percent on k for w = 0.05).
pub fn k_gamma_bin(k: f64, lo: f64, hi: f64) -> f64 {
    (gamma_p(k, k * hi) - gamma_p(k, k * lo)) / (hi - lo)
}

/// Mean density of the two-parameter gamma (eq. 5.7) over the bin [lo, hi].
pub fn gamma_bin(a: f64, b: f64, lo: f64, hi: f64) -> f64 {
    (gamma_p(a, hi / b) - gamma_p(a, lo / b)) / (hi - lo)
}

/// Least-squares fit of the k-gamma to a histogram (bin `edges`, m + 1 of them, densities `y`,
/// m of them), the law averaged over each bin: minimises Σ (y − P̄(k))² over k by
/// golden-section search on ln k, then the standard error from the curvature:
/// σ² = RSS/(m − 1) / Σ (∂P̄/∂k)².
pub fn fit_k_lsq(edges: &[f64], y: &[f64]) -> Option<Estimate> {
    let x: Vec<(f64, f64)> = edges.windows(2).map(|w| (w[0], w[1])).collect();
    if x.len() != y.len() || x.len() < 2 {
        return None;
    }
    let rss = |k: f64| -> f64 {
        x.iter()
            .zip(y)
            .map(|(&(lo, hi), &h)| (h - k_gamma_bin(k, lo, hi)).powi(2))
            .sum()
    };
    let (mut lo, mut hi) = (0.05_f64.ln(), 300.0_f64.ln());
    // coarse scan for the bracket, then golden section
    let m = 200;
    let mut best = (f64::INFINITY, 0.0);
    for i in 0..=m {
        let t = lo + (hi - lo) * i as f64 / m as f64;
        let r = rss(t.exp());
        if r < best.0 {
            best = (r, t);
        }
    }
    let h = (hi - lo) / m as f64;
    lo = best.1 - h;
    hi = best.1 + h;
    let phi = (5.0_f64.sqrt() - 1.0) / 2.0;
    for _ in 0..200 {
        let c = hi - phi * (hi - lo);
        let d = lo + phi * (hi - lo);
        if rss(c.exp()) < rss(d.exp()) {
            hi = d;
        } else {
            lo = c;
        }
        if hi - lo < 1e-13 {
            break;
        }
    }
    let k = (0.5 * (lo + hi)).exp();
    let dof = x.len().saturating_sub(1).max(1) as f64;
    let eps = 1e-6 * k;
    let jj: f64 = x
        .iter()
        .map(|&(lo, hi)| {
            ((k_gamma_bin(k + eps, lo, hi) - k_gamma_bin(k - eps, lo, hi)) / (2.0 * eps)).powi(2)
        })
        .sum();
    let err = (rss(k) / dof / jj).sqrt();
    k.is_finite().then_some(Estimate {
        value: k,
        error: err,
    })
}

/// Least-squares fit of the two-parameter gamma (eq. 5.7) to a histogram (bin `edges`,
/// densities `y`), the law averaged over each bin, by Levenberg-Marquardt on (ln a, ln b) from
/// the start (a0, b0); standard errors from σ² (JᵀJ)⁻¹ in (a, b).
pub fn fit_gamma_lsq(edges: &[f64], y: &[f64], a0: f64, b0: f64) -> Option<(Estimate, Estimate)> {
    let x: Vec<(f64, f64)> = edges.windows(2).map(|w| (w[0], w[1])).collect();
    if x.len() != y.len() || x.len() < 3 {
        return None;
    }
    let resid = |p: [f64; 2]| -> Vec<f64> {
        let (a, b) = (p[0].exp(), p[1].exp());
        x.iter()
            .zip(y)
            .map(|(&(lo, hi), &h)| h - gamma_bin(a, b, lo, hi))
            .collect()
    };
    let rss = |r: &[f64]| r.iter().map(|v| v * v).sum::<f64>();
    // Jacobian of the model (not the residual) in the variables q
    let jac = |q: [f64; 2], f: &dyn Fn([f64; 2]) -> [f64; 2]| -> Vec<[f64; 2]> {
        let p = f(q);
        x.iter()
            .map(|&(lo, hi)| {
                let mut row = [0.0; 2];
                for (j, r) in row.iter_mut().enumerate() {
                    let h = 1e-6 * q[j].abs().max(1e-3);
                    let mut qp = q;
                    qp[j] += h;
                    let mut qm = q;
                    qm[j] -= h;
                    let (pp, pm) = (f(qp), f(qm));
                    *r = (gamma_bin(pp[0], pp[1], lo, hi) - gamma_bin(pm[0], pm[1], lo, hi))
                        / (2.0 * h);
                }
                let _ = p;
                row
            })
            .collect()
    };
    let logs = |q: [f64; 2]| [q[0].exp(), q[1].exp()];
    let mut q = [a0.ln(), b0.ln()];
    let mut r = resid(q);
    let mut s = rss(&r);
    let mut lambda = 1e-3;
    for _ in 0..500 {
        let j = jac(q, &logs);
        let mut jtj = [[0.0; 2]; 2];
        let mut jtr = [0.0; 2];
        for (row, &ri) in j.iter().zip(&r) {
            for a in 0..2 {
                jtr[a] += row[a] * ri;
                for b in 0..2 {
                    jtj[a][b] += row[a] * row[b];
                }
            }
        }
        let mut improved = false;
        for _ in 0..30 {
            let m = [
                [jtj[0][0] * (1.0 + lambda), jtj[0][1]],
                [jtj[1][0], jtj[1][1] * (1.0 + lambda)],
            ];
            let det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
            if det == 0.0 || !det.is_finite() {
                lambda *= 10.0;
                continue;
            }
            let d = [
                (m[1][1] * jtr[0] - m[0][1] * jtr[1]) / det,
                (m[0][0] * jtr[1] - m[1][0] * jtr[0]) / det,
            ];
            let qn = [q[0] + d[0], q[1] + d[1]];
            let rn = resid(qn);
            let sn = rss(&rn);
            if sn.is_finite() && sn < s {
                let rel = (s - sn) / s.max(1e-300);
                q = qn;
                r = rn;
                s = sn;
                lambda = (lambda / 10.0).max(1e-12);
                improved = rel > 1e-15;
                break;
            }
            lambda *= 10.0;
        }
        if !improved {
            break;
        }
    }
    // covariance in (a, b)
    let ident = |p: [f64; 2]| p;
    let p = logs(q);
    let j = jac(p, &ident);
    let mut jtj = [[0.0; 2]; 2];
    for row in &j {
        for a in 0..2 {
            for b in 0..2 {
                jtj[a][b] += row[a] * row[b];
            }
        }
    }
    let det = jtj[0][0] * jtj[1][1] - jtj[0][1] * jtj[1][0];
    let dof = x.len().saturating_sub(2).max(1) as f64;
    let s2 = s / dof;
    let va = s2 * jtj[1][1] / det;
    let vb = s2 * jtj[0][0] / det;
    (p[0].is_finite() && p[1].is_finite() && det > 0.0).then_some((
        Estimate {
            value: p[0],
            error: va.abs().sqrt(),
        },
        Estimate {
            value: p[1],
            error: vb.abs().sqrt(),
        },
    ))
}

/// Kolmogorov-Smirnov distance between the samples (sorted ascending) and the k-gamma law.
pub fn ks_k_gamma(sorted: &[f64], k: f64) -> f64 {
    let n = sorted.len() as f64;
    let mut d: f64 = 0.0;
    for (i, &u) in sorted.iter().enumerate() {
        let f = gamma_p(k, k * u.max(0.0));
        d = d
            .max((f - i as f64 / n).abs())
            .max(((i + 1) as f64 / n - f).abs());
    }
    d
}
