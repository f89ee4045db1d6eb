// One small trained model of every archived class, and a loader per class
// that uses what it loads: shared by the corruption tests
// (tests/cpp/core/test_archive_corruption.cpp) and the archive fuzzer
// (fuzz/fuzz_archive_load.cpp), so both cover the same list.
//
// The archived classes are the ones whose save() writes an ArchiveWriter
// (grep ArchiveWriter cpp/src): IncrementalGP, LocalGPSet, SSGPR,
// GaussianProcess (whose kernel is archived inside it), EchoStateNetwork,
// HebbianPCA, BayesianLinearRegression, RidgeReadout, PCESN, GaussianMixture,
// LocalModel and BodyScheme. Classes with
// variants that write different entries appear once per variant.
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace myoctl::test {

struct ArchivedClass {
  // "<class>" or "<class>/<variant>", e.g. "IncrementalGP/cholesky_least_change".
  std::string name;
  // Trains a small model (a few points, a few units; deterministic) and saves
  // it to `path`.
  std::function<void(const std::string& path)> save_small;
  // Loads `path` as this class and uses the model: a prediction at a fixed
  // input of the loaded model's dimensions and, for online learners, one
  // update. Throws FormatError / IoError when the file is rejected; a model
  // that loads must then work (a numerical std::runtime_error from the update
  // is allowed, a crash or a non-finite prediction check is the caller's).
  std::function<void(const std::string& path)> load_and_use;

  // Writes `bytes` to the scratch file `path`, then load_and_use(path).
  void load_bytes(const std::string& path, const std::string& bytes) const;
};

// Every archived class (variants included), in a fixed order.
const std::vector<ArchivedClass>& archived_classes();

}  // namespace myoctl::test
