// The sweep without MPI (SAGMILL_WITH_MPI=OFF): array shards still distribute it.
#include "sagmill/io/error.hpp"
#include "sagmill/sweep/sweep_runner.hpp"

namespace sagmill::sweep {

bool mpi_built() {
  return false;
}

RunnerSummary run_cases_mpi(const SweepConfig&, const std::vector<Case>&, Journal*,
                            const RunnerEvents&) {
  throw InputError("this sag_sweep was built without MPI (configure with -DSAGMILL_WITH_MPI=ON)");
}

MpiSession::MpiSession(int&, char**&, bool enable) {
  if (enable) {
    throw InputError(
        "--mpi: this sag_sweep was built without MPI (configure with "
        "-DSAGMILL_WITH_MPI=ON and install libopenmpi-dev)");
  }
}

MpiSession::~MpiSession() = default;

}  // namespace sagmill::sweep
