// What of the MPI layer runs without a launcher: its settings checks and its refusal to start
// outside mpirun/srun. The ranks themselves are tested end to end under mpirun
// (tests/cli/mpi_test.sh).
#include "evogait/eval/mpi.hpp"

#include <gtest/gtest.h>
#include <stdlib.h>

#include <string>

#include "../../src/eval/mpi_internal.hpp"
#include "../test_util.hpp"
#include "evogait/sim/robot.hpp"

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

// An evaluation travels between ranks as MessagePack: it must come back bit for bit, or the
// layouts would record different runs.
TEST(MpiTest, AnEvaluationCrossesTheWireBitForBit) {
  Evaluation e;
  e.fitness = 0.1 + 0.2;
  e.episodes = 3;
  e.flags.fell = true;
  e.metrics.mean_speed = 1.0 / 3.0;
  e.metrics.foot_contact_share = {0.25, 1e-300, 0.7};
  e.metrics.servo_heat = {5e-324};
  e.metrics.unstable_reason = "NaN in qacc";
  e.metrics.steps = 1234567;
  e.metrics.tracking.xx = 2.0 / 7.0;
  e.metrics.tracking.vzvz = 1e-17;
  const Evaluation back = internal::DecodeEvaluation(internal::EncodeEvaluation(e));
  EXPECT_EQ(back.fitness, e.fitness);
  EXPECT_EQ(back.episodes, 3);
  EXPECT_TRUE(back.flags.fell);
  EXPECT_EQ(back.metrics.ToJson().dump(), e.metrics.ToJson().dump());
  EXPECT_EQ(back.metrics.tracking.xx, e.metrics.tracking.xx);
  EXPECT_EQ(back.metrics.tracking.vzvz, e.metrics.tracking.vzvz);
}

TEST(MpiTest, AShortMessageIsRefused) {
  const std::string bytes("\x01\x02", 2);
  internal::Reader in(bytes);
  EXPECT_EQ(ErrorOf<std::runtime_error>([&] { in.Get<int32_t>(); }), "mpi: a message ended early");
}

}  // namespace
}  // namespace evogait::mpi
