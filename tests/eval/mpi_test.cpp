// What of the MPI layer runs without a launcher: its settings checks and its refusal to start
// outside mpirun/srun. The ranks themselves are tested end to end under mpirun
// (tests/cli/mpi_test.sh).
#include "evogait/eval/mpi.hpp"

#include <gtest/gtest.h>
#include <stdlib.h>

#include <string>

#include "../test_util.hpp"

namespace evogait::mpi {
namespace {

using test::ErrorOf;

TEST(MpiTest, SettingsAreChecked) {
  Settings s;
  EXPECT_NO_THROW(CheckSettings(s));
  s.workers = -1;
  EXPECT_EQ(ErrorOf([&] { CheckSettings(s); }), "--workers must be >= 0, got -1");
  s.workers = 0;
  s.timeout_s = 0;
  EXPECT_EQ(ErrorOf([&] { CheckSettings(s); }), "--mpi-timeout must be > 0 s, got 0");
}

// The launcher's environment says whether this process is one rank of a job.
TEST(MpiTest, LaunchedReadsTheLaunchersEnvironment) {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"}) unsetenv(v);
  EXPECT_FALSE(Launched());
  setenv("PMIX_RANK", "0", 1);
  EXPECT_TRUE(Launched());
  unsetenv("PMIX_RANK");
}

TEST(MpiTest, AWorldOutsideALauncherIsRefused) {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"}) unsetenv(v);
  const std::string error = ErrorOf([] { World w("--mpi"); });
  if (Built()) {
    EXPECT_EQ(error,
              "--mpi: this evogait was not started by an MPI launcher; run it as mpirun -np N "
              "evogait ... --mpi (or srun under Slurm)");
  } else {
    EXPECT_EQ(error,
              "--mpi: this evogait was built without MPI (install libopenmpi-dev and "
              "openmpi-bin, then configure again)");
  }
}

}  // namespace
}  // namespace evogait::mpi
