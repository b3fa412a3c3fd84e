// Chi-square goodness-of-fit of a direction sampler against the pdf it reports, the way pbrt's
// and Mitsuba's BSDF tests do it: equal-solid-angle cells (uniform in cos θ and φ, odd
// resolution), expected counts by integrating pdf() over each cell (nested adaptive Simpson,
// so that lobes much narrower than a cell are integrated too), cells under 5 expected pooled, p-value from the regularised incomplete gamma function.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "brdfbake/runtime.h"

namespace brdfbake::test {

struct ChiSquareResult {
  double statistic = 0, p_value = 0;
  int dof = 0;
  double pdf_integral = 0;      // ∫ pdf dω over the hemisphere (should be 1)
  std::uint64_t outside = 0;    // samples in cells whose expected count is 0
  std::string detail;
};

// A crest of the pdf thinner than any fixed rule's spacing: the directions with
// wi · (ax, ay, 0) = c (a half-vector crest h·a = 0 is wi·a = −wo·a).
struct Crest {
  double ax = 1, ay = 0, c = 0;
};

// Histograms `directions` and compares with `pdf` integrated per cell. Cells a crest crosses
// are integrated adaptively with their pieces cut where it crosses (its peak at a piece's end,
// which every rule samples), in cos θ along each azimuth and, in φ, where it is flattest.
// `drawn`: the samples drawn, failed ones included, where the pdf's mass over the hemisphere is
// below 1 (a peer's lobe loses what falls below the horizon); 0 means directions.size().
ChiSquareResult chi_square(const std::vector<Vec3>& directions, const std::function<double(const Vec3&)>& pdf,
                           const std::vector<Crest>& crests = {}, std::size_t drawn = 0);

// Šidák-corrected significance for `tests` tests at overall level alpha.
double sidak(double alpha, int tests);

// 1 − P(dof/2, x/2): the upper tail of the chi-square distribution.
double chi_square_upper_tail(double x, int dof);

}  // namespace brdfbake::test
