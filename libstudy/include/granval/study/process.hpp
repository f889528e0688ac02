#pragma once
// Child processes for `validate` and `sweep`: each step (simulate, extract, compare) runs as a child of the
// same executable, so a crash or a leak in one run cannot take the others down, and runs go in parallel.
// Under mpirun every rank takes its share of the runs from OMPI_COMM_WORLD_RANK / OMPI_COMM_WORLD_SIZE (or
// the PMI_RANK / PMI_SIZE of MPICH), without linking MPI.
#include <filesystem>
#include <iosfwd>
#include <string>
#include <vector>

namespace granval::study {

/// The running executable (/proc/self/exe), to start subcommands of the same build.
std::filesystem::path self_executable();

/// Runs argv[0] (a path, or a name looked up in PATH) with the rest as arguments and waits. stdout and stderr
/// are appended to `log` when given (else inherited). Returns the exit status, or 128 + signal when killed.
/// Throws granval::Error naming the command when it cannot be started.
int run_command(const std::vector<std::string>& argv, const std::filesystem::path& log = {});

/// The name a run's folder holds once every step of the run succeeded, and once one failed.
inline constexpr const char* kCompleteMarker = ".complete";
inline constexpr const char* kFailedMarker = ".failed";

/// One run: steps executed in order in the run's folder context, stopping at the first that fails.
struct Job {
    std::string name;
    std::filesystem::path dir;                   ///< created; holds log.txt and the markers
    std::vector<std::vector<std::string>> steps; ///< argv of each step
};

enum class JobState { done, skipped, failed };

struct JobOutcome {
    std::string name;
    JobState state = JobState::done;
    int exit_code = 0; ///< of the failing step
    std::size_t failed_step = 0;
};

/// Runs the jobs with at most max_parallel children at a time. A job whose folder holds kCompleteMarker is
/// skipped (done before); a finished job gets kCompleteMarker, a failed one kFailedMarker (with the step and
/// exit code) and keeps its log.txt. Progress lines go to `progress` when given. Outcomes in job order.
std::vector<JobOutcome> run_jobs(const std::vector<Job>& jobs, unsigned max_parallel,
                                 std::ostream* progress = nullptr);

struct RankShare {
    int rank = 0;
    int size = 1;
};
/// The MPI rank and size from the launcher's environment; 0 of 1 outside mpirun.
RankShare rank_share_from_env();
/// Indices in [0, n) this rank takes: i with i % size == rank.
std::vector<std::size_t> share_of(std::size_t n, RankShare share);

} // namespace granval::study
