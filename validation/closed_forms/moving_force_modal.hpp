#pragma once
// A semi-analytical reference for a constant force moving on a simply supported
// Euler–Bernoulli beam with a prescribed station s(t), e.g. a force that brakes, stops on the
// span and then stands. It shares nothing with the integrators: modal superposition with each
// mode's Duhamel integral evaluated by adaptive Gauss–Kronrod quadrature (no time stepping),
// so it can judge them where Frýba's constant-speed series (fryba.hpp) no longer applies.
//
// Mode n: φ_n(x) = sin(nπx/L), ω_n = (nπ/L)² √(EI/m), modal mass M = m L/2, damping ratio ζ.
// Modal load p_n(τ) = −P φ_n(s(τ)) while 0 ≤ s(τ) ≤ L, else 0 (z up, the force acts down).
// q_n(t) = ∫₀ᵗ p_n(τ) h_n(t − τ) dτ, h_n(t) = e^{−ζω_n t} sin(ω_dn t)/(M ω_dn), and
// w(x, t) = Σ_{n≤N} q_n(t) φ_n(x).
//
// Truncation: the static part of mode n is 2PL³ φ_n(s) φ_n(x)/(π⁴ EI n⁴), so the modes beyond
// N leave a static tail ~ Σ_{n>N} 1/n⁴ ≈ 1/(3N³) of 2PL³/(π⁴EI); at mid-span (odd n only)
// that is ≈ 16/(π⁴ N³) ≈ 0.16/N³ of P L³/(48 EI): 1.3e-6 for N = 50 (7e-4 for N = 5). The dynamic part of the
// high modes falls off faster still (their free vibration is ~ (v/(ω_n L/nπ)) × static).

#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <vector>

namespace monovbi::closed_forms::moving_force_modal {

constexpr double pi = std::numbers::pi;

struct Beam {
  double L, EI, m;              // m, N·m², kg/m
  double damping_ratio = 0.0;   // ζ, the same in every mode (0 ≤ ζ < 1)
  int modes = 50;               // N: modes n = 1 … N
};

/// The station of a force starting at the left support at t = 0 with speed v0 and a uniform
/// acceleration a: s = v0 t + a t²/2; with a < 0 it stops at t = −v0/a, at s = v0²/(2|a|),
/// and then stands (the station never decreases).
inline double uniform_station(double v0, double a, double t) {
  if (a < 0 && t > -v0 / a) t = -v0 / a;
  return v0 * t + 0.5 * a * t * t;
}

/// The static mid-span deflection P L³/(48 EI) (magnitude) under a force P at mid-span.
inline double static_midspan(const Beam& b, double P) { return P * b.L * b.L * b.L / (48 * b.EI); }

namespace detail {

// Gauss–Kronrod 7–15 on [−1, 1] (QUADPACK's qk15): Kronrod nodes ±xk[i] with weights wk[i];
// the Gauss nodes are xk[1], xk[3], xk[5] and 0, with weights wg.
inline constexpr double xk[8] = {0.991455371120812639206854697526329, 0.949107912342758524526189684047851,
                                 0.864864423359769072789712788640926, 0.741531185599394439863864773280788,
                                 0.586087235467691130294144845693013, 0.405845151377397166906606412076961,
                                 0.207784955007898467600689403773245, 0.0};
inline constexpr double wk[8] = {0.022935322010529224963732008058970, 0.063092092629978553290700663189204,
                                 0.104790010322250183839876322541518, 0.140653259715525918745189590510238,
                                 0.169004726639267902826583426598550, 0.190350578064785409913256402421014,
                                 0.204432940075298892414161999234649, 0.209482141084727828012999174891714};
inline constexpr double wg[4] = {0.129484966168869693270611432679082, 0.279705391489276667901467771423780,
                                 0.381830050505118944950369775488975, 0.417959183673469387755102040816327};

// The forced part of one mode over [t0, t1]: the displacement ∫ p h(t1−τ) dτ and the velocity
// ∫ p ḣ(t1−τ) dτ, integrated together on one subdivision.
struct Forced {
  double q = 0.0, v = 0.0;
};

struct Mode {
  double k;       // nπ/L
  double omega;   // ω_n
  double zw;      // ζ ω_n
  double wd;      // ω_dn
  double M;       // modal mass m L/2
};

struct Integrator {
  const Mode& mode;
  double P, L, t1;
  const std::function<double(double)>& station;
  double rel;  // relative tolerance (the absolute ones are passed down the bisection)
  static constexpr int max_depth = 30;  // 2⁻³⁰ of an output interval: far below any kink's need

  // p_n(τ) h(t1 − τ) and p_n(τ) ḣ(t1 − τ).
  Forced integrand(double tau) const {
    const double s = station(tau);
    if (!(s >= 0.0 && s <= L)) return {};
    const double p = -P * std::sin(mode.k * s), u = t1 - tau;
    const double e = std::exp(-mode.zw * u) / (mode.M * mode.wd), sn = std::sin(mode.wd * u),
                 cs = std::cos(mode.wd * u);
    return {p * e * sn, p * e * (mode.wd * cs - mode.zw * sn)};
  }

  // One G7–K15 pair on [a, b]: the Kronrod estimate and |Kronrod − Gauss| per component.
  void rule(double a, double b, Forced& kronrod, Forced& error) const {
    const double c = 0.5 * (a + b), h = 0.5 * (b - a);
    Forced k{}, g{};
    for (int i = 0; i < 8; ++i) {
      const Forced f1 = integrand(c - h * xk[i]);
      const Forced f2 = i == 7 ? Forced{} : integrand(c + h * xk[i]);
      k.q += wk[i] * (f1.q + f2.q);
      k.v += wk[i] * (f1.v + f2.v);
      if (i % 2 == 1) {
        g.q += wg[i / 2] * (f1.q + f2.q);
        g.v += wg[i / 2] * (f1.v + f2.v);
      }
    }
    kronrod = {k.q * h, k.v * h};
    error = {std::abs(k.q - g.q) * h, std::abs(k.v - g.v) * h};
  }

  // Bisect until the Gauss–Kronrod difference is within max(absolute, rel·|value|); each half
  // gets half the absolute budget so the pieces' errors sum to at most the interval's.
  Forced adaptive(double a, double b, double aq, double av, int depth) const {
    Forced k, e;
    rule(a, b, k, e);
    const bool ok = e.q <= std::max(aq, rel * std::abs(k.q)) && e.v <= std::max(av, rel * std::abs(k.v));
    if (ok || depth >= max_depth) return k;
    const double c = 0.5 * (a + b);
    const Forced l = adaptive(a, c, 0.5 * aq, 0.5 * av, depth + 1),
                 r = adaptive(c, b, 0.5 * aq, 0.5 * av, depth + 1);
    return {l.q + r.q, l.v + r.v};
  }
};

}  // namespace detail

/// The deflection w(x, t) (m, z up: negative under the downward force P > 0) at the given
/// times. station(t) is the force's distance from the left support (non-decreasing; outside
/// [0, L] the force is off the beam, so s < 0 delays its entry); times ascend from t ≥ 0,
/// with the beam at rest at t = 0.
///
/// Incremental: each mode's (q, q̇) at t_{k−1} is carried to t_k by the exact free response
/// plus the Duhamel integral over [t_{k−1}, t_k] only, which is exact and keeps the cost
/// linear in the number of output times. Per interval and mode, the quadrature's estimated
/// error is held within tolerance × P L³/(48 EI) for q, and ω_n times that for q̇ (a velocity
/// error δ becomes a displacement error δ/ω_n), or tolerance relative to the interval's value.
inline std::vector<double> deflection(const Beam& b, double P, const std::function<double(double)>& station,
                                      const std::vector<double>& times, double x, double tolerance = 1e-10) {
  if (!(b.damping_ratio >= 0.0 && b.damping_ratio < 1.0)) throw std::invalid_argument("damping ratio in [0, 1)");
  const double M = 0.5 * b.m * b.L, scale = static_midspan(b, P), zeta = b.damping_ratio;
  std::vector<double> w(times.size(), 0.0);
  for (int n = 1; n <= b.modes; ++n) {
    const double k = n * pi / b.L, shape = std::sin(k * x);
    // A mode with a node at x adds nothing there (at mid-span, every even mode): skip its work.
    if (std::abs(shape) < 1e-12) continue;
    const double omega = k * k * std::sqrt(b.EI / b.m);
    const detail::Mode mode{k, omega, zeta * omega, omega * std::sqrt(1 - zeta * zeta), M};
    double q = 0.0, v = 0.0, t0 = 0.0;
    for (std::size_t i = 0; i < times.size(); ++i) {
      const double t1 = times[i], dt = t1 - t0;
      if (dt < 0) throw std::invalid_argument("times must ascend from t >= 0");
      if (dt > 0) {
        // The free response from (q, q̇) over dt (exact, damped).
        const double e = std::exp(-mode.zw * dt), c = std::cos(mode.wd * dt), s = std::sin(mode.wd * dt);
        const double qf = e * (q * c + (v + mode.zw * q) / mode.wd * s);
        const double vf = e * (v * c - (omega * omega * q + mode.zw * v) / mode.wd * s);
        const detail::Integrator integ{mode, P, b.L, t1, station, tolerance};
        const detail::Forced f = integ.adaptive(t0, t1, tolerance * scale, tolerance * scale * omega, 0);
        q = qf + f.q;
        v = vf + f.v;
      }
      w[i] += q * shape;
      t0 = t1;
    }
  }
  return w;
}

/// The mid-span deflection w(L/2, t): the quantity the scenarios' `span1.mid.uz` reports.
inline std::vector<double> midspan_deflection(const Beam& b, double P, const std::function<double(double)>& station,
                                              const std::vector<double>& times, double tolerance = 1e-10) {
  return deflection(b, P, station, times, 0.5 * b.L, tolerance);
}

}  // namespace monovbi::closed_forms::moving_force_modal
