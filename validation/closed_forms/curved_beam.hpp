#pragma once
// Closed-form reference solutions for a horizontally curved, simply supported (fork-supported)
// circular beam: out-of-plane (vertical bending + St Venant torsion) free vibration, in-plane
// (radial + tangential) free vibration, and the static mid-span point load.
//
// ─────────────────────────────────────────────────────────────────────────────────────────────
// Geometry and conventions (used by every function below)
// ─────────────────────────────────────────────────────────────────────────────────────────────
// A circular arc of radius R in the horizontal plane; s ∈ [0, L] is the arc length, L the span
// measured along the arc, k = 1/R the curvature and Φ = L/R the subtended angle. R may be
// +infinity (k = 0: the straight beam). At each point: t the tangent (increasing s), n the
// horizontal normal pointing TOWARD the centre of curvature, z vertical, up.
//
//   w(s)  vertical deflection, positive UP (the static results report δ = −w, positive down);
//   φ(s)  twist about t, positive when the section rotates so that its OUTER edge (the side
//         away from the centre) goes DOWN and its top moves outward — the sense in which a
//         curved girder rotates under gravity. The definition is physical, so it does not
//         depend on whether the curve turns left or right. In monovbi's axes (x along the
//         track, y toward the outside of the curve, z up; right-handed) this is φ = −θx.
//   u(s)  radial (in-plane) displacement, positive toward the centre; v(s) tangential, along t.
//
// Section: doubly symmetric, shear centre at the centroid, principal axes n and z; no warping
// stiffness (St Venant torsion only, EC_w = 0), no shear deformation, no rotary inertia of
// bending. The closed forms use the same idealisation as the monovbi frame element: the
// polar mass moment ρI_p (kg·m²/m) is the only rotational inertia kept.
//
// ─────────────────────────────────────────────────────────────────────────────────────────────
// Out-of-plane equations (derived here; the classical ones of Culver 1967, Tan & Shore 1968,
// Shore & Chaudhuri 1972, after the curved-bar kinematics of Love 1927 and Vlasov 1961 with
// the warping term dropped)
// ─────────────────────────────────────────────────────────────────────────────────────────────
// (D1) Kinematics. Take (t, n, z) right-handed (centre to the left; the mirror case gives the
//      same equations in w, φ). Euler–Bernoulli: the section's rotation vector is
//      θ = φ t + θ_n n with θ_n = −w' (the rotation about n that tilts t by w'). Its rate in
//      the moving frame, with t' = k n and n' = −k t, is
//        dθ/ds = (φ' − k θ_n) t + (θ_n' + k φ) n,
//      so the rate of twist and the change of vertical-bending curvature are
//        τ = φ' + w'/R,        χ = w'' − φ/R.
//      The two coupling terms carry OPPOSITE relative signs: a rigid rotation of the arc about
//      a horizontal axis through its centre, w = aR sin(s/R + c), φ = −a sin(s/R + c), must
//      give τ = χ = 0, and it does only with this pairing. Reversing the sign convention of
//      w or of φ flips BOTH coupling terms together (e.g. w down: χ ∝ w'' + φ/R with
//      τ = φ' − w'/R); a pair with equal signs, (w'' − φ/R) with (φ' − w'/R), is wrong.
// (D2) Constitutive: sagging moment M = EI χ, torque T = GJ τ.
//      Strain energy U = ½∫[EI (w'' − φ/R)² + GJ (φ' + w'/R)²] ds.
// (D3) Equilibrium of a slice. Section resultants: vertical shear force V z, moment
//      T t + M_n n with M_n = −M. From dF/ds + q = 0 and dM/ds + t × F + μ = 0 (with
//      t' = k n, n' = −k t, t × z = −n): V' + q_z = 0, T' − M_n/R + μ_t = 0, M_n' + T/R = V,
//      i.e.  M'' − T'/R = q_z  and  T' + M/R + μ_t = 0.  With D2 and the inertia loads
//      q_z = p_z − m ẅ, μ_t = m_t − ρI_p φ̈ (p_z up, m_t in the sense of φ):
//        m ẅ     + EI (w'''' − φ''/R) − (GJ/R)(φ'' + w''/R) = p_z,              (D3a)
//        ρI_p φ̈ − GJ (φ'' + w''/R)    − (EI/R)(w'' − φ/R)   = m_t.              (D3b)
//      These are also the Euler–Lagrange equations of U (D2) with T = ½∫(m ẇ² + ρI_p φ̇²),
//      so the operator is symmetric: both coupling terms are −(EI + GJ)/R × (second
//      derivative of the other unknown), plus the curvature terms −(GJ/R²) w'' and +(EI/R²) φ.
// (D4) Fork supports at s = 0, L: w = 0, φ = 0, M = EI(w'' − φ/R) = 0 (so w'' = 0); warping
//      free (irrelevant without warping stiffness). w = W sin λs, φ = Φ_n sin λs with
//      λ = nπ/L satisfy all of them exactly, and D3 reduces, per n, to
//        K [W, Φ_n]ᵀ = ω² diag(m, ρI_p) [W, Φ_n]ᵀ,
//        K = | EI λ⁴ + GJ λ²/R²     (EI + GJ) λ²/R |
//            | (EI + GJ) λ²/R       GJ λ² + EI/R²  |,
//        det K = EI·GJ·λ²·(λ² − 1/R²)².                                          (D4)
//      det K = 0 at λ = 1/R, i.e. Φ = nπ: the semicircle (n = 1) has the rigid rotation about
//      the line through its supports as a zero-frequency mode.
//      A finite-element model reproduces these supports only if, at each end, it fixes the
//      vertical displacement and the twist about the ARC TANGENT at that end (not about the
//      span chord or a global axis: fixing the chord-axis rotation at an end whose tangent is
//      turned by Φ/2 also restrains the bending rotation), leaving both bending rotations free.
//      The out-of-plane problem does not depend on the in-plane supports (a plane arc with a
//      doubly symmetric section: the two problems decouple).
//
// ─────────────────────────────────────────────────────────────────────────────────────────────
// Sources. Culver, C.G. (1967) "Natural frequencies of horizontally curved beams", J. Struct.
// Div. ASCE 93(ST2); Tan, C.P. & Shore, S. (1968) "Dynamic response of a horizontally curved
// highway bridge", J. Struct. Div. ASCE 94(ST3); Shore, S. & Chaudhuri, S. (1972) "Free
// vibration of horizontally curved beams", J. Struct. Div. ASCE 98(ST3); Love, A.E.H. (1927)
// "A Treatise on the Mathematical Theory of Elasticity", 4th ed., ch. XVIII (rings: Hoppe
// 1871, Michell 1890); Vlasov, V.Z. (1961) "Thin-walled elastic beams"; Chidamparam, P. &
// Leissa, A.W. (1993) "Vibrations of planar curved beams, rings, and arches", Appl. Mech. Rev.
// 46(9) (survey, incl. the in-plane extensional/inextensional theories). The papers were not
// available to this file's author, so equation numbers refer to the derivation here (D1–D9),
// not to the papers; the results are checked instead against the ring formulas of Love/Michell/
// Hoppe (limits that any curved-bar theory must reproduce) and, outside this file, against a
// chord frame-element model (tests/test_curved_beam_closed_forms.cpp).

#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>
#include <vector>

namespace monovbi::closed_forms::curved_beam {

inline constexpr double pi = std::numbers::pi;

/// Curvature 1/R; R = +inf gives 0 (straight beam).
inline double curvature(double R) { return 1.0 / R; }

/// Symmetric 2×2 matrix [[a11, a12], [a12, a22]].
struct Sym2 {
  double a11 = 0.0, a12 = 0.0, a22 = 0.0;
};

/// Out-of-plane modal stiffness per unit length for harmonic n (D4): w = W sin(nπs/L),
/// φ = Φ sin(nπs/L), unknowns (W [m], Φ [rad]), λ = nπ/L, k = 1/R:
///   K11 = EI λ⁴ + GJ λ² k²,  K12 = (EI + GJ) λ² k,  K22 = GJ λ² + EI k².
/// Source: derivation D1–D4 above (Culver 1967; Tan & Shore 1968). Assumptions: fork supports
/// (w = φ = M = 0), shear centre = centroid, St Venant torsion, no warping, no shear.
inline Sym2 out_of_plane_stiffness(int n, double L, double R, double EI, double GJ) {
  const double lam = n * pi / L, l2 = lam * lam, k = curvature(R);
  return {EI * l2 * l2 + GJ * l2 * k * k, (EI + GJ) * l2 * k, GJ * l2 + EI * k * k};
}

/// det of out_of_plane_stiffness, in the factorised form EI·GJ·λ²·(λ² − k²)² (D4), which is
/// free of the cancellation in K11·K22 − K12² near Φ = nπ.
inline double out_of_plane_stiffness_det(int n, double L, double R, double EI, double GJ) {
  const double lam = n * pi / L, k = curvature(R), d = lam * lam - k * k;
  return EI * GJ * lam * lam * d * d;
}

/// Eigenvalues (ω², ascending) of K x = ω² diag(m1, m2) x for a symmetric positive
/// semi-definite 2×2 K, given det K separately (exact, cancellation-free). The lower root is
/// det/(m1 m2)/upper, so it stays accurate when it is tiny.
inline std::pair<double, double> eigenvalues_2x2(const Sym2& K, double det, double m1,
                                                 double m2) {
  const double a = K.a11 / m1, c = K.a22 / m2, b2 = K.a12 * K.a12 / (m1 * m2);
  const double mean = 0.5 * (a + c), half = 0.5 * (a - c);
  const double upper = mean + std::sqrt(half * half + b2);
  const double lower = upper > 0.0 ? det / (m1 * m2) / upper : 0.0;
  return {std::max(lower, 0.0), upper};
}

/// Out-of-plane natural frequencies (Hz) of harmonic n of a fork-supported circular arc, the
/// two roots of det(K − ω² diag(m, ρI_p)) = 0 with K from out_of_plane_stiffness (D4):
///   m ρI_p ω⁴ − (m K22 + ρI_p K11) ω² + EI GJ λ² (λ² − 1/R²)² = 0.
/// Returns {bending-dominated, torsion-dominated} when curvature is small — in general just
/// the two roots in ascending order (for a straight beam at high n the torsion root can be the
/// lower one). R → ∞: λ²√(EI/m)/(2π) and (λ/2π)√(GJ/ρI_p) (in ascending order).
/// Source: Culver (1967), Tan & Shore (1968) with torsional inertia (Shore & Chaudhuri 1972);
/// derivation D1–D4 here. Assumptions as out_of_plane_stiffness; torsional inertia ρI_p φ̈
/// included, rotary inertia of bending neglected.
/// L: span along the arc [m]; R: radius [m] (may be +inf); EI [N·m²] vertical bending;
/// GJ [N·m²]; m [kg/m]; rhoIp [kg·m²/m].
inline std::pair<double, double> frequencies_out_of_plane(int n, double L, double R, double EI,
                                                          double GJ, double m, double rhoIp) {
  const auto [lo, hi] = eigenvalues_2x2(out_of_plane_stiffness(n, L, R, EI, GJ),
                                        out_of_plane_stiffness_det(n, L, R, EI, GJ), m, rhoIp);
  return {std::sqrt(lo) / (2 * pi), std::sqrt(hi) / (2 * pi)};
}

/// The bending-dominated frequency (Hz) WITHOUT torsional inertia (ρI_p = 0): static
/// condensation of φ, ω² = det K/(m K22), i.e. Culver's (1967) closed form
///   ω_n = (nπ/L)² √(EI/m) · (1 − (Φ/nπ)²) / √(1 + (EI/GJ)(Φ/nπ)²),   Φ = L/R.
/// An upper bound of the lower root of frequencies_out_of_plane (adding inertia lowers it).
inline double frequency_out_of_plane_culver(int n, double L, double R, double EI, double GJ,
                                            double m) {
  const Sym2 K = out_of_plane_stiffness(n, L, R, EI, GJ);
  return std::sqrt(out_of_plane_stiffness_det(n, L, R, EI, GJ) / (m * K.a22)) / (2 * pi);
}

/// The `count` lowest out-of-plane frequencies (Hz) of the arc, both branches of harmonics
/// n = 1, 2, … merged and sorted (e.g. for the PC track beam at L = 20 m the third one is the
/// first torsion-dominated mode, not the third bending mode).
inline std::vector<double> lowest_out_of_plane_frequencies(int count, double L, double R,
                                                           double EI, double GJ, double m,
                                                           double rhoIp) {
  std::vector<double> all;
  const double Phi = L * curvature(R);
  const int n_max = count + 10 + static_cast<int>(std::ceil(Phi / pi));
  for (int n = 1; n <= n_max; ++n) {
    const auto [lo, hi] = frequencies_out_of_plane(n, L, R, EI, GJ, m, rhoIp);
    all.push_back(lo);
    all.push_back(hi);
  }
  std::sort(all.begin(), all.end());
  all.resize(static_cast<std::size_t>(count));
  return all;
}

// ─────────────────────────────────────────────────────────────────────────────────────────────
// In-plane (radial u toward the centre, tangential v), extensible, Euler–Bernoulli
// ─────────────────────────────────────────────────────────────────────────────────────────────
// (D5) Kinematics (Love 1927; the "classical" extensional arch theory of the survey of
//      Chidamparam & Leissa 1993): d = v t + u n, d' = (v' − u/R) t + (u' + v/R) n, so the
//      axial strain is ε = v' − u/R, the in-plane rotation θ = u' + v/R and the change of
//      curvature κ = u'' + v'/R. N = EA ε, M_z = EI_lat κ, U = ½∫(EA ε² + EI_lat κ²) ds.
//      Rigid-body checks: translation and rotation about the centre (v = const, u = 0) give
//      ε = κ = 0.
// (D6) Euler–Lagrange equations (translational inertia m in both directions):
//        m ü + EI_lat (u'''' + v'''/R) − (EA/R)(v' − u/R)   = p_u,
//        m v̈ − EA (v'' − u'/R)         − (EI_lat/R)(u''' + v''/R) = p_v.
// (D7) u = U sin λs, v = V cos λs (λ = nπ/L) satisfy D6 exactly and give, per n,
//        K [U, V]ᵀ = ω² m [U, V]ᵀ,
//        K = | EI λ⁴ + EA/R²           λ (EA + EI λ²)/R |
//            | λ (EA + EI λ²)/R        λ² (EA + EI/R²)  |,
//        det K = EA·EI·λ²·(λ² − 1/R²)².
//      These shapes satisfy, at BOTH ends, u = 0 (radial support), M_z ∝ u'' + v'/R = 0
//      (free in-plane rotation) and N = EA(v' − u/R) = 0 (tangentially FREE: v ∝ cos ≠ 0).
//      That is the only support set for which the sine/cosine series is exact. It admits the
//      rigid rotation about the centre of curvature (v = const, u = 0, ω = 0; n = 0) as a
//      mechanism. The monovbi supports (tangential displacement fixed at the first end only:
//      hinge + roller) are NOT of this kind: fixing v(0) couples every harmonic to the rigid
//      rotation (constant v) and the modes are no longer single harmonics. No simple exact
//      series exists for them; the exact solution is the root of a 6×6 transcendental
//      determinant (the 6th-order system D6), not provided here. What does hold for those
//      supports is the straight limit R → ∞ (in_plane_straight_limit_hinge_roller). Even at
//      R → ∞ the second branch of D7 (axial, free–free: nπ/L·√(EA/m)) differs from the
//      hinge–roller axial modes ((2j−1)π/(2L)·√(EA/m)); only the first (lateral bending)
//      branch, λ²√(EI_lat/m), coincides. The hinge–roller frequencies interlace those of D7
//      (with the rigid mode 0 counted): ω_j(D7) ≤ ω_j(hinge–roller) ≤ ω_{j+1}(D7). For scale
//      (PC track beam, L = 20 m, 80-element chord model): first lateral mode 3.439 Hz at
//      R = 50 m (D7: 3.494, straight: 3.580), 3.564 Hz at R = 150 m, 3.579 Hz at R = 600 m.

/// In-plane modal stiffness per unit length for harmonic n (D7), unknowns (U, V):
///   K11 = EI λ⁴ + EA k², K12 = λ k (EA + EI λ²), K22 = λ² (EA + EI k²).
inline Sym2 in_plane_stiffness(int n, double L, double R, double EI_lateral, double EA) {
  const double lam = n * pi / L, k = curvature(R);
  return {EI_lateral * lam * lam * lam * lam + EA * k * k, lam * k * (EA + EI_lateral * lam * lam),
          lam * lam * (EA + EI_lateral * k * k)};
}

/// In-plane frequencies (Hz, ascending) of harmonic n for the TANGENTIALLY FREE arc (u = 0,
/// M_z = 0, N = 0 at both ends; D7), extensible theory: roots of det(K − ω² m I) = 0,
///   m² ω⁴ − m (K11 + K22) ω² + EA EI λ² (λ² − 1/R²)² = 0.
/// R → ∞: λ²√(EI_lat/m) (lateral bending) and λ√(EA/m) (free–free axial).
/// NOT the monovbi hinge–roller supports (see D7); for those use the straight limit only.
/// Source: derivation D5–D7 here (Love 1927 ch. XVIII for the ring, extensional theory as in
/// Chidamparam & Leissa 1993).
inline std::pair<double, double> frequencies_in_plane_tangentially_free(
    int n, double L, double R, double EI_lateral, double EA, double m) {
  const double lam = n * pi / L, k = curvature(R), d = lam * lam - k * k;
  const auto [lo, hi] = eigenvalues_2x2(in_plane_stiffness(n, L, R, EI_lateral, EA),
                                        EA * EI_lateral * lam * lam * d * d, m, m);
  return {std::sqrt(lo) / (2 * pi), std::sqrt(hi) / (2 * pi)};
}

/// The inextensional limit (EA → ∞) of the lower root above (Hz):
///   ω² = (EI_lat/m) λ² (λ² − 1/R²)² / (λ² + 1/R²),
/// which for a closed ring (λ = j/R) is Hoppe's (1871) ω² = EI j²(j² − 1)²/(m R⁴ (j² + 1)).
/// Same (tangentially free) supports as frequencies_in_plane_tangentially_free.
inline double frequency_in_plane_inextensional(int n, double L, double R, double EI_lateral,
                                               double m) {
  const double lam = n * pi / L, k = curvature(R), d = lam * lam - k * k;
  return std::sqrt(EI_lateral / m * lam * lam * d * d / (lam * lam + k * k)) / (2 * pi);
}

/// What the monovbi in-plane supports (radial fixed at both ends, tangential at the first
/// only) give exactly in the straight limit R → ∞ (Hz): lateral bending mode n,
/// (nπ/L)²√(EI_lat/m)/(2π), and axial (fixed–free) mode n, ((2n−1)π/(2L))√(EA/m)/(2π).
/// For finite R no closed form is given (see D7).
inline std::pair<double, double> in_plane_straight_limit_hinge_roller(int n, double L,
                                                                      double EI_lateral,
                                                                      double EA, double m) {
  const double lam = n * pi / L, axial = (2 * n - 1) * pi / (2 * L);
  return {lam * lam * std::sqrt(EI_lateral / m) / (2 * pi), axial * std::sqrt(EA / m) / (2 * pi)};
}

// ─────────────────────────────────────────────────────────────────────────────────────────────
// Static vertical point load P (downward) at s = a on the fork-supported arc
// ─────────────────────────────────────────────────────────────────────────────────────────────
// (D8) Series. p_z = −P δ(s − a) = −(2P/L) Σ sin(λa) sin(λs); static D4: K [W, Φ]ᵀ = [q_n, 0]ᵀ
//      with q_n = −(2P/L) sin(λa), so W = q_n K22/det K, Φ_n = −q_n K12/det K:
//        δ(x) = −w(x) = (2P/L) Σ_n sin(λa) sin(λx) [1/(EI (λ² − k²)²) + k²/(GJ λ² (λ² − k²)²)],
//        φ(x)         = (2P/L) Σ_n sin(λa) sin(λx) (EI + GJ) k / (EI GJ (λ² − k²)²).
//      Terms decay like n⁻⁴ (both), symmetric in (a, x) (Maxwell–Betti).
// (D9) Exact closed form, load at mid-span, response at mid-span (α = Φ/2). Away from the
//      load D3 gives T' = −M/R and M'' = −M/R²; with M(0) = 0 and, by symmetry, T(L/2) = 0
//      and V = ∓P/2 on the two halves, on 0 ≤ s ≤ L/2:
//        M = (P R/2) sin(s/R)/cos α,   T = (P R/2)(cos(s/R)/cos α − 1)
//      (end torque reaction (P R/2)(sec α − 1)). With χ = M/EI and τ = T/GJ, D1 gives
//      φ'' + φ/R² = τ' − χ/R = −(M/R)(1/EI + 1/GJ) (resonant forcing), φ(0) = 0, φ'(L/2) = 0,
//      w = R∫τ ds − Rφ, w(0) = 0, which integrate to
//        δ_mid = P R³ / (8 cos²(Φ/2)) · [ (Φ − sin Φ)/EI + (2Φ + Φ cos Φ − 3 sin Φ)/GJ ],
//        φ_mid = P R² / (8 cos²(Φ/2)) · (1/EI + 1/GJ) · (Φ − sin Φ).
//      R → ∞: δ → P L³/(48 EI) (+ P L⁵/(480 R² GJ) + …), φ → P L³ (1/EI + 1/GJ)/(48 R).
//      Φ − sin Φ and 2Φ + Φ cos Φ − 3 sin Φ (= Φ⁵/60 − …) are evaluated by their Taylor series
//      scaled by Φ³ and Φ⁵, so the formulas stay accurate as R → ∞ (and at R = ∞ exactly).
//      Valid for Φ < π (at Φ = π the semicircle is a mechanism, D4).

/// (Φ − sin Φ)/Φ³ = Σ_{j≥1} (−1)^{j+1} Φ^{2j−2}/(2j+1)!  (→ 1/6 as Φ → 0).
inline double scaled_phi_minus_sin(double Phi) {
  double term = 1.0 / 6.0, sum = 0.0;  // j = 1
  for (int j = 1; j <= 40; ++j) {
    sum += term;
    term *= -Phi * Phi / ((2.0 * j + 2) * (2.0 * j + 3));
  }
  return sum;
}

/// (2Φ + Φ cos Φ − 3 sin Φ)/Φ⁵ = Σ_{j≥2} (−1)^j (2j − 2) Φ^{2j−4}/(2j+1)!  (→ 1/60).
inline double scaled_torsion_combination(double Phi) {
  double factorial_term = 1.0 / 120.0, sum = 0.0;  // (−1)^j Φ^{2j−4}/(2j+1)! at j = 2
  for (int j = 2; j <= 40; ++j) {
    sum += (2.0 * j - 2) * factorial_term;
    factorial_term *= -Phi * Phi / ((2.0 * j + 2) * (2.0 * j + 3));
  }
  return sum;
}

/// Static deflection (m, positive DOWN) at mid-span under a downward point load P (N) at
/// mid-span of a fork-supported circular arc, exact closed form (D9):
///   δ = P R³/(8 cos²(Φ/2)) [(Φ − sin Φ)/EI + (2Φ + Φ cos Φ − 3 sin Φ)/GJ],  Φ = L/R < π.
/// R = ∞ gives P L³/(48 EI). Assumptions: fork supports (w = φ = 0, bending moment free, warping
/// free), load at the shear centre = centroid, St Venant torsion, no shear deformation, no
/// in-plane coupling (the vertical load on a plane arc with a doubly symmetric section).
/// Source: derivation D8–D9 here (classical curved-girder statics, cf. Heins 1975 "Bending and
/// Torsional Design in Structural Members"); checked against the series D8.
inline double deflection_under_midspan_load(double P, double L, double R, double EI, double GJ) {
  const double Phi = L * curvature(R), c = std::cos(0.5 * Phi), L3 = L * L * L;
  return P * L3 / (8 * c * c) *
         (scaled_phi_minus_sin(Phi) / EI + Phi * Phi * scaled_torsion_combination(Phi) / GJ);
}

/// Static twist (rad) at mid-span under the same load, exact closed form (D9):
///   φ = P R²/(8 cos²(Φ/2)) (1/EI + 1/GJ)(Φ − sin Φ),
/// positive when the section's outer edge (away from the centre of curvature) goes down,
/// i.e. the girder rotates toward the outside of the curve (φ = −θx in monovbi's axes with y
/// toward the outside of the curve). R = ∞ gives 0.
inline double twist_under_midspan_load(double P, double L, double R, double EI, double GJ) {
  const double Phi = L * curvature(R), c = std::cos(0.5 * Phi);
  return P * L * L * Phi / (8 * c * c) * (1 / EI + 1 / GJ) * scaled_phi_minus_sin(Phi);
}

/// Deflection δ (m, positive down) and twist φ (rad, outer edge down positive) at station x.
struct StaticResponse {
  double deflection = 0.0;
  double twist = 0.0;
};

/// The Fourier series D8 for a downward point load P at s = a, response at s = x, summed over
/// n = 1 … terms (smallest terms first). Truncation error ∝ terms⁻³ (terms ~ n⁻⁴): 20001
/// terms leave ~1e-13 relative at mid-span. Requires Φ ≠ jπ for every excited harmonic.
inline StaticResponse static_response_series(double P, double a, double x, double L, double R,
                                             double EI, double GJ, int terms = 20001) {
  const double k = curvature(R);
  StaticResponse r;
  for (int n = terms; n >= 1; --n) {
    const double lam = n * pi / L, l2 = lam * lam, d = l2 - k * k;
    const double load = 2 * P / L * std::sin(lam * a) * std::sin(lam * x);
    if (load == 0.0) continue;
    r.deflection += load * (1 / (EI * d * d) + k * k / (GJ * l2 * d * d));
    r.twist += load * (EI + GJ) * k / (EI * GJ * d * d);
  }
  return r;
}

}  // namespace monovbi::closed_forms::curved_beam
