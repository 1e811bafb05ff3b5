#pragma once
// The fit library's public entry point: tridem::fit::fit(FitProblem, FitOptions) -> FitResult.
// See docs/fit.md for the method (NLopt global stage, Ceres polish, covariance, misfit map).
#include "fit/bootstrap.hpp"
#include "fit/parameters.hpp"
#include "fit/problem.hpp"
