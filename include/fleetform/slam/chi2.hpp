#pragma once
// Chi-square distribution helpers for filter consistency checks (docs/design.md §5.6): the
// average NEES of a d-dimensional state over N Monte Carlo runs satisfies N * mean ~ chi2(d N),
// so its two-sided 95 % band is [chi2_quantile(0.025, dN) / N, chi2_quantile(0.975, dN) / N].
// Nothing here throws: arguments outside a function's domain give NaN (or the limit named below).

namespace fleetform::slam {

/// Regularised lower incomplete gamma P(a, x) = gamma(a, x) / Gamma(a), a > 0, x >= 0 (series
/// for x < a + 1, Lentz continued fraction for Q = 1 - P otherwise; ~1e-14 accurate). NaN unless
/// a > 0 and x >= 0; 1 for x = +inf.
double regularized_gamma_p(double a, double x);

/// Chi-square CDF with `dof` degrees of freedom: P(dof/2, x/2); 0 for x <= 0. @pre dof > 0.
double chi2_cdf(double x, double dof);

/// Chi-square quantile: x with chi2_cdf(x, dof) = p, for p in (0, 1). Wilson-Hilferty start,
/// refined by safeguarded Newton steps on chi2_cdf (relative accuracy ~1e-12). p = 0 -> 0,
/// p = 1 -> +inf; NaN for p outside [0, 1], and for dof <= 0 when 0 < p < 1.
double chi2_quantile(double p, double dof);

/// Standard normal quantile (Acklam's rational approximation, |relative error| < 1.2e-9);
/// -inf / +inf for p = 0 / 1, NaN outside [0, 1].
double normal_quantile(double p);

struct NeesBand {
  double lower = 0.0;
  double upper = 0.0;
};
/// Two-sided `confidence` band of the NEES averaged over `runs` independent runs of a
/// `dof`-dimensional estimate: [chi2_q((1-c)/2, dof runs), chi2_q((1+c)/2, dof runs)] / runs.
/// @pre dof >= 1, runs >= 1, 0 < confidence < 1.
NeesBand average_nees_band(int dof, int runs, double confidence = 0.95);

}  // namespace fleetform::slam
