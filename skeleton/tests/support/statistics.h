// Statistical decisions for Monte Carlo tests, with Boost.Math's distributions.
//
// Every test states its false-failure rate. A family of m tests run at family-wise alpha
// uses the Sidak level 1 - (1 - alpha)^(1/m) for each member.
#pragma once

#include <boost/math/distributions/chi_squared.hpp>
#include <boost/math/distributions/students_t.hpp>

#include <cmath>
#include <vector>

namespace caustic::testing {

// The per-test level that keeps a family of `tests` at family-wise false-failure `alpha`.
inline double sidakLevel(double alpha, int tests)
{
    return 1.0 - std::pow(1.0 - alpha, 1.0 / tests);
}

// Running mean and variance (Welford), for estimators tested against an analytic value.
struct RunningStatistics {
    long long count = 0;
    double mean = 0.0;
    double m2 = 0.0;

    void add(double x)
    {
        ++count;
        const double delta = x - mean;
        mean += delta / count;
        m2 += delta * (x - mean);
    }
    double variance() const { return count > 1 ? m2 / (count - 1) : 0.0; }
    double standardError() const { return std::sqrt(variance() / count); }
};

// Two-sided one-sample t-test of "the estimator's mean is `expected`". Returns the p-value.
// With zero variance, returns 1 if the mean is exactly right (up to `tolerance`), else 0.
inline double tTestPValue(const RunningStatistics& s, double expected, double tolerance = 1e-12)
{
    if (s.variance() == 0.0) return std::abs(s.mean - expected) <= tolerance ? 1.0 : 0.0;
    const double t = (s.mean - expected) / s.standardError();
    const boost::math::students_t distribution(static_cast<double>(s.count - 1));
    return 2.0 * boost::math::cdf(boost::math::complement(distribution, std::abs(t)));
}

// Pearson's chi-square test of observed counts against expected counts. Cells expected to
// hold fewer than `minExpected` are pooled (in order) until they do. Returns the p-value.
inline double chiSquarePValue(const std::vector<double>& observed, const std::vector<double>& expected,
                              double minExpected = 5.0)
{
    double statistic = 0.0, pooledObserved = 0.0, pooledExpected = 0.0;
    int cells = 0;
    for (std::size_t i = 0; i < observed.size(); ++i) {
        pooledObserved += observed[i];
        pooledExpected += expected[i];
        if (pooledExpected >= minExpected) {
            const double d = pooledObserved - pooledExpected;
            statistic += d * d / pooledExpected;
            ++cells;
            pooledObserved = pooledExpected = 0.0;
        }
    }
    if (pooledExpected > 0.0) {  // leftovers: a last pooled cell (or observations where none expected)
        if (pooledExpected < 1e-12 && pooledObserved > 0.0) return 0.0;
        const double d = pooledObserved - pooledExpected;
        statistic += d * d / std::max(pooledExpected, 1e-12);
        ++cells;
    }
    if (cells < 2) return 1.0;
    const boost::math::chi_squared distribution(cells - 1);
    return boost::math::cdf(boost::math::complement(distribution, statistic));
}

}  // namespace caustic::testing
