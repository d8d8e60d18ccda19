// The correlated force model of the interval tests: exponential C(r) of length ℓ (in r_max), the
// q-model marginal (C = 1.8), exact (Cholesky) draws, so that a test's correlation is the one it
// names, with no grid error.
#pragma once

#include <memory>

#include "models/force_pdfs.h"
#include "models/grf_covariance.h"
#include "models/grf_generator.h"

namespace granforce::testing {

inline std::shared_ptr<const GrfGenerator> correlated_qmodel_grf(double length) {
  ForcePdfOptions po;
  CovarianceSpec cs;
  cs.family = "exponential";
  cs.length = length;
  GrfOptions go;
  go.method = "exact";
  go.marginal = make_force_pdf("qmodel", po);
  return std::make_shared<const GrfGenerator>(make_covariance(cs), go);
}

}  // namespace granforce::testing
