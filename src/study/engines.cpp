#include "study/engines.hpp"

#include <fcntl.h>
#include <poll.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <stdexcept>
#include <thread>

extern char** environ;

namespace uavsim {

namespace {

struct Finished {
  int status = 0;        ///< exit status, or 128 + signal
  std::string out;       ///< what it wrote on stdout (if captured)
  std::string err;       ///< what it wrote on stderr (if captured)
};

/// Runs `argv` (looked up in PATH) with `extra_env` added, calling `poll` every 100 ms until it exits.
/// With `capture`, its stdout and stderr are collected; otherwise they are ours.
Finished run_process(const std::vector<std::string>& argv, const std::vector<std::string>& extra_env, bool capture,
                     const PollCallback& poll) {
  std::vector<std::string> env_text;
  for (char** e = environ; *e != nullptr; ++e) env_text.emplace_back(*e);
  env_text.insert(env_text.end(), extra_env.begin(), extra_env.end());
  std::vector<char*> envp;
  for (std::string& e : env_text) envp.push_back(e.data());
  envp.push_back(nullptr);
  std::vector<std::string> args = argv;
  std::vector<char*> argp;
  for (std::string& a : args) argp.push_back(a.data());
  argp.push_back(nullptr);

  int out_pipe[2] = {-1, -1};
  int err_pipe[2] = {-1, -1};
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  if (capture) {
    if (::pipe2(out_pipe, O_CLOEXEC) != 0 || ::pipe2(err_pipe, O_CLOEXEC) != 0) {
      throw std::runtime_error(std::string("cannot create a pipe: ") + std::strerror(errno));
    }
    posix_spawn_file_actions_adddup2(&actions, out_pipe[1], STDOUT_FILENO);
    posix_spawn_file_actions_adddup2(&actions, err_pipe[1], STDERR_FILENO);
  }
  pid_t pid = 0;
  const int spawned = ::posix_spawnp(&pid, argp[0], &actions, nullptr, argp.data(), envp.data());
  posix_spawn_file_actions_destroy(&actions);
  if (capture) {
    ::close(out_pipe[1]);
    ::close(err_pipe[1]);
  }
  if (spawned != 0) {
    if (capture) {
      ::close(out_pipe[0]);
      ::close(err_pipe[0]);
    }
    throw std::runtime_error("cannot run " + argv[0] + ": " + std::strerror(spawned));
  }

  Finished finished;
  bool out_open = capture;
  bool err_open = capture;
  for (;;) {
    if (out_open || err_open) {
      pollfd fds[2] = {{out_open ? out_pipe[0] : -1, POLLIN, 0}, {err_open ? err_pipe[0] : -1, POLLIN, 0}};
      ::poll(fds, 2, 100);
      char buffer[4096];
      for (int i = 0; i < 2; ++i) {
        if (fds[i].fd < 0 || (fds[i].revents & (POLLIN | POLLHUP | POLLERR)) == 0) continue;
        const ssize_t n = ::read(fds[i].fd, buffer, sizeof buffer);
        if (n > 0) {
          (i == 0 ? finished.out : finished.err).append(buffer, static_cast<std::size_t>(n));
        } else if (n == 0 || errno != EINTR) {
          ::close(fds[i].fd);
          (i == 0 ? out_open : err_open) = false;
        }
      }
    } else {
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    if (poll) poll();
    if (out_open || err_open) continue;
    int status = 0;
    const pid_t done = ::waitpid(pid, &status, WNOHANG);
    if (done == pid) {
      finished.status = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      return finished;
    }
    if (done < 0 && errno != EINTR) throw std::runtime_error(std::string("waitpid: ") + std::strerror(errno));
  }
}

std::string trimmed(std::string text) {
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r' || text.back() == ' ')) text.pop_back();
  return text;
}

}  // namespace

int run_gnu_parallel(const std::filesystem::path& job_file, const std::filesystem::path& joblog, int jobs,
                     const PollCallback& poll) {
  // Each line is a whole command for /bin/sh (job_line). --will-cite: parallel's citation notice is for
  // interactive use; the sweep's documentation cites GNU parallel.
  const std::vector<std::string> argv{"parallel", "--will-cite", "--jobs", std::to_string(jobs), "--joblog",
                                      joblog.string(), "--arg-file", job_file.string()};
  try {
    return run_process(argv, {"PARALLEL_SHELL=/bin/sh"}, false, poll).status;
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(std::string(e.what()) + " (GNU parallel: Debian package 'parallel', which scripts/setup installs)");
  }
}

std::string slurm_submit(const std::filesystem::path& script) {
  const Finished finished = run_process({"sbatch", "--parsable", script.string()}, {}, true, nullptr);
  if (finished.status != 0) {
    throw std::runtime_error("sbatch " + script.string() + " failed (exit status " + std::to_string(finished.status) +
                             "): " + trimmed(finished.err));
  }
  // --parsable prints "jobid" or "jobid;cluster".
  std::string id = trimmed(finished.out);
  id = id.substr(0, id.find(';'));
  if (id.empty()) throw std::runtime_error("sbatch " + script.string() + " printed no job id");
  return id;
}

void slurm_wait(const std::string& job_id, double interval_s, const PollCallback& poll) {
  for (;;) {
    const Finished q = run_process({"squeue", "--noheader", "--format=%i", "--jobs=" + job_id}, {}, true, poll);
    // A finished job leaves the queue; once purged, squeue calls its id invalid.
    if (q.status == 0 && trimmed(q.out).empty()) return;
    if (q.status != 0) {
      if (q.err.find("Invalid job id") != std::string::npos) return;
      throw std::runtime_error("squeue --jobs=" + job_id + " failed (exit status " + std::to_string(q.status) +
                               "): " + trimmed(q.err));
    }
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(interval_s);
    while (std::chrono::steady_clock::now() < until) {
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
      if (poll) poll();
    }
  }
}

}  // namespace uavsim
