// `--nproc N`: N local ranks of one data-parallel job, each a child process of this one
// running the same command line (without --nproc) under torchrun's environment
// convention. Rank 0 keeps the terminal; the others write to rank-<r>.log in the run's
// output folder (see joinGroup). When a rank fails, the others are stopped and the
// launcher exits with an error that names the rank.
#include "cli/launch.h"

#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include "core/dist.h"
#include "core/error.h"
#include "core/fs.h"

namespace gm::cli {

namespace {

std::vector<std::string>& original() {
  static std::vector<std::string> a;
  return a;
}

std::string describe(int status) {
  if (WIFEXITED(status)) return "exit status " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status)) return std::string("signal ") + strsignal(WTERMSIG(status));
  return "status " + std::to_string(status);
}

std::string& commandName() {
  static std::string name;
  return name;
}

}  // namespace

void setCommandName(const std::string& name) {
  commandName() = name;
}

void setOriginalArgs(int argc, char** argv) {
  original().assign(argv, argv + argc);
}

int launchRanks(int nproc) {
  const std::string& command = commandName();
  if (nproc < 1 || nproc > 256) throw CheckError("--nproc must be in [1, 256]");
  if (std::getenv("WORLD_SIZE"))
    throw CheckError("--nproc " + std::to_string(nproc) +
                     ": WORLD_SIZE is already set (this process is a rank of another job); "
                     "use one of --nproc or the torchrun variables");
  // The command line without --nproc N / --nproc=N.
  std::vector<std::string> args;
  const auto& a = original();
  for (size_t i = 0; i < a.size(); ++i) {
    if (a[i] == "--nproc") {
      ++i;
      continue;
    }
    if (a[i].rfind("--nproc=", 0) == 0) continue;
    args.push_back(a[i]);
  }
  const char* port_env = std::getenv("MASTER_PORT");
  const std::string port =
      port_env && *port_env ? port_env : std::to_string(dist::freeLoopbackPort());
  std::fflush(stdout);
  std::fflush(stderr);
  std::vector<pid_t> pids(nproc, -1);
  for (int r = 0; r < nproc; ++r) {
    const pid_t pid = ::fork();
    if (pid < 0) throw CheckError("--nproc: fork failed for rank " + std::to_string(r));
    if (pid == 0) {
      ::prctl(PR_SET_PDEATHSIG, SIGTERM);  // the launcher gone (killed): the ranks go too
      ::setenv("WORLD_SIZE", std::to_string(nproc).c_str(), 1);
      ::setenv("RANK", std::to_string(r).c_str(), 1);
      ::setenv("LOCAL_RANK", std::to_string(r).c_str(), 1);
      ::setenv("MASTER_ADDR", "127.0.0.1", 1);
      ::setenv("MASTER_PORT", port.c_str(), 1);
      std::vector<char*> cargs;
      for (auto& s : args) cargs.push_back(const_cast<char*>(s.c_str()));
      cargs.push_back(nullptr);
      ::execv("/proc/self/exe", cargs.data());
      std::fprintf(stderr, "gamma: rank %d: exec failed: %s\n", r, std::strerror(errno));
      ::_exit(127);
    }
    pids[r] = pid;
  }
  // Wait for all; the first failure stops the rest: 10 s to end by themselves (a bad input
  // fails every rank, and each says why; rank 0's message is the one on the terminal, and
  // on a loaded machine it came later than 2 s behind rank 1's), then SIGTERM, then SIGKILL
  // after 10 s more.
  int failed_rank = -1, failed_status = 0, alive = nproc;
  auto stop_others = [&] {
    const auto t0 = std::chrono::steady_clock::now();
    bool termed = false;
    while (alive > 0) {
      if (!termed && std::chrono::steady_clock::now() - t0 > std::chrono::seconds(10)) {
        for (pid_t p : pids)
          if (p > 0) ::kill(p, SIGTERM);
        termed = true;
      }
      int st = 0;
      const pid_t p = ::waitpid(-1, &st, WNOHANG);
      if (p > 0) {
        for (auto& q : pids)
          if (q == p) q = -1, --alive;
        continue;
      }
      if (std::chrono::steady_clock::now() - t0 > std::chrono::seconds(20)) {
        for (pid_t q : pids)
          if (q > 0) ::kill(q, SIGKILL);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
  };
  while (alive > 0) {
    int st = 0;
    const pid_t p = ::waitpid(-1, &st, 0);
    if (p < 0) break;
    int r = -1;
    for (int k = 0; k < nproc; ++k)
      if (pids[k] == p) r = k;
    if (r < 0) continue;
    pids[r] = -1;
    --alive;
    if (!(WIFEXITED(st) && WEXITSTATUS(st) == 0)) {
      failed_rank = r;
      failed_status = st;
      stop_others();
      break;
    }
  }
  if (failed_rank >= 0) {
    std::fprintf(stderr, "gamma %s: rank %d of %d failed (%s)%s; the other ranks were stopped\n",
                 command.c_str(), failed_rank, nproc, describe(failed_status).c_str(),
                 failed_rank > 0 ? " - its output is in rank-N.log of the output folder" : "");
    return 1;
  }
  return 0;
}

void joinGroup(const std::string& output_dir) {
  const dist::Env env = dist::envFromEnvironment();
  if (env.world > 1 && env.rank > 0 && !output_dir.empty()) {
    ensureDirectory(output_dir);
    const std::string log = output_dir + "/rank-" + std::to_string(env.rank) + ".log";
    std::fflush(stdout);
    std::fflush(stderr);
    if (!std::freopen(log.c_str(), "w", stdout))
      throw IoError(log + ": cannot write this rank's log");
    ::dup2(::fileno(stdout), STDERR_FILENO);
  }
  dist::init(env);
}

}  // namespace gm::cli
