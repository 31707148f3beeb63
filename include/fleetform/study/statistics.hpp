#pragma once
// Summary statistics of a study: per parameter combination and metric, the sample mean, standard
// deviation and the Student-t 95 % confidence interval of the mean.
#include <span>

namespace fleetform::study {

/// The q-quantile of Student's t distribution with `dof` degrees of freedom (dof > 0, 0 < q < 1),
/// e.g. student_t_quantile(0.975, 4) = 2.7764. Inverts the CDF, which is computed from the
/// regularised incomplete beta function; accurate to ~1e-10. NaN for invalid arguments.
double student_t_quantile(double q, double dof);

/// Regularised incomplete beta function I_x(a, b) (a, b > 0, 0 <= x <= 1); NaN otherwise.
double regularized_beta(double x, double a, double b);

struct Summary {
  long long n = 0;  // values summarised (finite ones)
  double mean = 0.0;
  double std = 0.0;       // sample standard deviation (n - 1); NaN for n < 2
  double ci95_low = 0.0;  // mean -/+ t(0.975, n - 1) std / sqrt(n); NaN for n < 2
  double ci95_high = 0.0;
  double min = 0.0;
  double max = 0.0;
};

/// Summary of the finite values in `values` (non-finite ones are skipped: a metric that is null in
/// a run, such as a time to formation never reached, is not averaged). All NaN when none is finite.
Summary summarize(std::span<const double> values);

}  // namespace fleetform::study
