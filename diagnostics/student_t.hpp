#pragma once
// Student's t as a standard normal deviate: the probability integral transform that lets rules
// tuned for N(0, 1) (thresholds in sigma, their false-alarm arithmetic) run on a t statistic.
//
// Why: a unit's own cycle-to-cycle spread is not the model's pooled one (units differ in
// friction and stiffness, so in how well a phase excites a parameter). With the unit's variance
// given a scaled-inverse-chi-squared prior (the model's spread, with dof_prior degrees of
// freedom that say how much units differ), the predictive of the next cycle given n earlier ones
// is Student's t with dof_prior + n - 1 degrees of freedom, not a Gaussian; mapping it through
// its own CDF and the normal quantile gives a deviate that is exactly N(0, 1) for an in-control
// unit whatever its variance (Hawkins 1987, with a conjugate prior on the scale).

namespace gravitas::diagnostics {

/// The standard normal deviate with the same tail probability as `t` under Student's t with
/// `dof` degrees of freedom: sign(t) Phi^-1(1 - P(|T| >= |t|) / 2). Precondition: dof > 0.
/// Monotone in t; for dof >= 1e6 it is t itself; |result| is capped at 37 (a tail probability
/// below 1e-300, far beyond every rule's threshold).
[[nodiscard]] double student_t_as_normal(double t, double dof);

/// The regularised incomplete beta function I_x(a, b) for 0 <= x <= 1, a, b > 0.
[[nodiscard]] double regularized_incomplete_beta(double x, double a, double b);

/// The upper tail of the standard normal, Q(z) = P(Z >= z), and its inverse for 0 < p < 1.
[[nodiscard]] double normal_upper_tail(double z);
[[nodiscard]] double normal_upper_quantile(double p);

}  // namespace gravitas::diagnostics
