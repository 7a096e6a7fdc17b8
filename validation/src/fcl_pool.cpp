#include "clearance/validation/fcl_pool.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "clearance/adapters/bullet_adapter.h"
#include "clearance/adapters/ccd_adapter.h"
#ifdef __linux__
#include <sys/prctl.h>
#endif

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <system_error>

namespace clearance::validation {
namespace {

using Clock = std::chrono::steady_clock;

// One answer, written by a worker in a single write() (smaller than
// PIPE_BUF, so the kernel never interleaves or splits it for a reader that
// has room).
enum class RecordStatus : std::uint8_t { kOk = 0, kThrew = 1, kSkipped = 2, kStalled = 3 };
struct Record {
  std::uint32_t index;
  RecordStatus status;
  std::uint8_t collide;
  std::uint8_t collide_evaluated;
  std::uint8_t padding;
  double distance;
  double p_WA[3];
  double p_WB[3];
  double n_AB_W[3];
};
static_assert(sizeof(Record) < PIPE_BUF, "a record must be written atomically");

// A range of pair indices [begin, end) sent to a worker.
struct Command {
  std::uint32_t begin;
  std::uint32_t end;
};

[[noreturn]] void throw_errno(const char* what) { throw std::system_error(errno, std::generic_category(), what); }

// Full write/read, retrying on EINTR and short transfers. False on EOF or
// error.
bool write_all(int fd, const void* data, std::size_t size) noexcept {
  const char* p = static_cast<const char*>(data);
  while (size > 0) {
    const ssize_t n = ::write(fd, p, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    p += n;
    size -= static_cast<std::size_t>(n);
  }
  return true;
}

bool read_all(int fd, void* data, std::size_t size) noexcept {
  char* p = static_cast<char*>(data);
  while (size > 0) {
    const ssize_t n = ::read(fd, p, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    p += n;
    size -= static_cast<std::size_t>(n);
  }
  return true;
}

void close_fd(int& fd) noexcept {
  if (fd >= 0) ::close(fd);
  fd = -1;
}

void reap(pid_t pid) noexcept {
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
}

// libccd: distance = minus the penetration depth when the shapes intersect;
// separated pairs have no libccd distance (kSkipped, collide still set).
Record evaluate_one_ccd(const Shape& a, const Shape& b, Record r, const FclPoolOptions& options) noexcept {
  try {
    if (!ccd_adapter::is_supported(a) || !ccd_adapter::is_supported(b)) {
      r.status = RecordStatus::kSkipped;
      return r;
    }
    const ccd_adapter::CcdPair pair(a, b);
    const auto p = options.engine == PoolEngine::kCcdGjk ? pair.gjk_penetration() : pair.mpr_penetration();
    r.collide = p.intersect ? 1 : 0;
    r.collide_evaluated = 1;
    if (p.intersect) {
      r.status = RecordStatus::kOk;
      r.distance = -p.depth;
      for (int i = 0; i < 3; ++i) r.n_AB_W[i] = p.direction[i];
    } else {
      r.status = RecordStatus::kSkipped;
    }
  } catch (...) {
    r.status = RecordStatus::kThrew;
  }
  return r;
}

// Bullet: a signed distance on every supported pair; its sign is the
// overlap verdict. A NaN answer (Bullet found none) is passed on as kOk.
Record evaluate_one_bullet(const Shape& a, const Shape& b, Record r, const FclPoolOptions& options) noexcept {
  try {
    if (!bullet_adapter::is_supported(a) || !bullet_adapter::is_supported(b)) {
      r.status = RecordStatus::kSkipped;
      return r;
    }
    const bullet_adapter::BulletPair pair(a, b);
    const SignedDistanceResult d =
        options.engine == PoolEngine::kBullet ? pair.signed_distance() : pair.pair_detector();
    r.status = RecordStatus::kOk;
    r.distance = d.distance;
    for (int i = 0; i < 3; ++i) {
      r.p_WA[i] = d.p_WA[i];
      r.p_WB[i] = d.p_WB[i];
      r.n_AB_W[i] = d.n_AB_W[i];
    }
    if (std::isfinite(d.distance)) {
      r.collide = d.distance < 0.0 ? 1 : 0;
      r.collide_evaluated = 1;
    }
  } catch (...) {
    r.status = RecordStatus::kThrew;
  }
  return r;
}

Record evaluate_one(const std::vector<std::pair<Shape, Shape>>& pairs, std::uint32_t index,
                    const FclPoolOptions& options) noexcept {
  Record r{};
  r.index = index;
  const SignedDistanceResult unset;
  r.distance = unset.distance;
  for (int i = 0; i < 3; ++i) r.p_WA[i] = r.p_WB[i] = r.n_AB_W[i] = unset.distance;
  const auto& [a, b] = pairs[index];
  if (options.engine == PoolEngine::kBullet || options.engine == PoolEngine::kBulletGjk) {
    return evaluate_one_bullet(a, b, r, options);
  }
  if (options.engine != PoolEngine::kFcl) return evaluate_one_ccd(a, b, r, options);
  try {
    fcl_adapter::FclPair pair(a, b);
    if (fcl_adapter::is_distance_supported(a, b, options.solver, options.signed_distance)) {
      const SignedDistanceResult d = pair.distance(options.solver, options.signed_distance);
      r.status = RecordStatus::kOk;
      r.distance = d.distance;
      for (int i = 0; i < 3; ++i) {
        r.p_WA[i] = d.p_WA[i];
        r.p_WB[i] = d.p_WB[i];
        r.n_AB_W[i] = d.n_AB_W[i];
      }
    } else {
      r.status = RecordStatus::kSkipped;
    }
    if (options.also_collide) {
      r.collide = pair.collide() ? 1 : 0;
      r.collide_evaluated = 1;
    }
  } catch (...) {
    r.status = RecordStatus::kThrew;
  }
  return r;
}

// The worker's CPU-time limit: its signal handler reports the current pair
// as stalled and ends the worker (write and _exit are async-signal-safe).
volatile sig_atomic_t g_result_fd = -1;
volatile std::uint32_t g_current_index = 0;

extern "C" void on_cpu_limit(int) {
  Record r{};
  r.index = g_current_index;
  r.status = RecordStatus::kStalled;
  write_all(g_result_fd, &r, sizeof(r));
  ::_exit(0);
}

// Per-pair limit on the worker's own CPU time, so that a stall does not
// depend on how loaded the machine is. False if the timer is unavailable
// (the parent's wall-clock backstop then applies alone).
class CpuTimer {
 public:
  explicit CpuTimer(double seconds) {
    struct sigaction action {};
    action.sa_handler = on_cpu_limit;
    sigemptyset(&action.sa_mask);
    ::sigaction(SIGALRM, &action, nullptr);
    sigevent event{};
    event.sigev_notify = SIGEV_SIGNAL;
    event.sigev_signo = SIGALRM;
    ok_ = ::timer_create(CLOCK_PROCESS_CPUTIME_ID, &event, &timer_) == 0;
    const double whole = std::floor(seconds);
    limit_.it_value.tv_sec = static_cast<time_t>(whole);
    limit_.it_value.tv_nsec = static_cast<long>((seconds - whole) * 1e9);
    if (limit_.it_value.tv_sec == 0 && limit_.it_value.tv_nsec == 0) limit_.it_value.tv_nsec = 1;
  }
  void arm() noexcept {
    if (ok_) ::timer_settime(timer_, 0, &limit_, nullptr);
  }
  void disarm() noexcept {
    const itimerspec zero{};
    if (ok_) ::timer_settime(timer_, 0, &zero, nullptr);
  }

 private:
  bool ok_ = false;
  timer_t timer_{};
  itimerspec limit_{};
};

// The body of a forked worker; never returns. Only async-signal-safe calls
// before the loop, and _exit so that no atexit handler (gtest, a leak
// checker) runs in the copy of the caller.
[[noreturn]] void worker_main(int cmd_fd, int res_fd, const std::vector<std::pair<Shape, Shape>>& pairs,
                              const FclPoolOptions& options) {
#ifdef __linux__
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);  // a stalled worker must not outlive its parent
#endif
  const int devnull = ::open("/dev/null", O_WRONLY);
  if (devnull >= 0) {
    ::dup2(devnull, STDERR_FILENO);
    ::dup2(devnull, STDOUT_FILENO);
    ::close(devnull);
  }
  const rlimit no_core{0, 0};
  ::setrlimit(RLIMIT_CORE, &no_core);
  for (int sig : {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT}) ::signal(sig, SIG_DFL);
  g_result_fd = res_fd;
  CpuTimer timer(options.timeout_s);

  Command cmd{};
  while (read_all(cmd_fd, &cmd, sizeof(cmd))) {
    for (std::uint32_t i = cmd.begin; i < cmd.end; ++i) {
      g_current_index = i;
      timer.arm();
      if (static_cast<std::int64_t>(i) == options.test_crash_index) ::raise(SIGSEGV);
      if (static_cast<std::int64_t>(i) == options.test_block_index) {
        for (;;) ::pause();
      }
      if (static_cast<std::int64_t>(i) == options.test_stall_index) {
        for (volatile std::uint64_t spin = 0;; spin = spin + 1) {
        }
      }
      const Record r = evaluate_one(pairs, i, options);
      timer.disarm();
      if (!write_all(res_fd, &r, sizeof(r))) ::_exit(0);
    }
  }
  ::_exit(0);
}

// Restores the caller's SIGPIPE disposition on scope exit.
class IgnoreSigpipe {
 public:
  IgnoreSigpipe() {
    struct sigaction ignore {};
    ignore.sa_handler = SIG_IGN;
    sigemptyset(&ignore.sa_mask);
    ::sigaction(SIGPIPE, &ignore, &old_);
  }
  ~IgnoreSigpipe() { ::sigaction(SIGPIPE, &old_, nullptr); }
  IgnoreSigpipe(const IgnoreSigpipe&) = delete;
  IgnoreSigpipe& operator=(const IgnoreSigpipe&) = delete;

 private:
  struct sigaction old_ {};
};

class Pool {
 public:
  Pool(const std::vector<std::pair<Shape, Shape>>& pairs, const FclPoolOptions& options,
       std::vector<FclEvaluation>& out)
      : pairs_(pairs),
        options_(options),
        out_(out),
        n_(static_cast<std::uint32_t>(pairs.size())),
        timeout_(std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(
            options.wall_timeout_s > 0.0 ? options.wall_timeout_s : std::max(1.0, 20.0 * options.timeout_s)))),
        slots_(static_cast<std::size_t>(options.workers)) {}

  ~Pool() {
    for (Slot& s : slots_) retire(s, /*kill_first=*/true);
  }
  Pool(const Pool&) = delete;
  Pool& operator=(const Pool&) = delete;

  void run() {
    for (Slot& s : slots_) give_work(s);
    std::vector<pollfd> fds;
    std::vector<Slot*> owners;
    for (;;) {
      fds.clear();
      owners.clear();
      Clock::time_point earliest = Clock::time_point::max();
      for (Slot& s : slots_) {
        if (s.pid < 0) continue;
        fds.push_back(pollfd{s.res_fd, POLLIN, 0});
        owners.push_back(&s);
        earliest = std::min(earliest, s.deadline);
      }
      if (fds.empty()) {
        if (answered_ != n_) throw std::logic_error("evaluate_with_fcl: a pair was left unanswered");
        return;
      }
      const auto wait = std::chrono::ceil<std::chrono::milliseconds>(earliest - Clock::now()).count();
      const int timeout_ms = static_cast<int>(std::clamp<decltype(wait)>(wait, 0, 60'000));
      const int ready = ::poll(fds.data(), fds.size(), timeout_ms);
      if (ready < 0) {
        if (errno == EINTR) continue;
        throw_errno("evaluate_with_fcl: poll");
      }
      for (std::size_t k = 0; k < fds.size(); ++k) {
        if (fds[k].revents != 0) drain(*owners[k]);
      }
      const Clock::time_point now = Clock::now();
      for (Slot* s : owners) {
        if (s->pid >= 0 && s->next < s->end && now >= s->deadline && !readable(s->res_fd)) {
          fail_current(*s, FclOutcome::kStall);
        }
      }
    }
  }

 private:
  struct Slot {
    pid_t pid = -1;
    int cmd_fd = -1;
    int res_fd = -1;
    std::uint32_t next = 0;  // the pair the worker is on
    std::uint32_t end = 0;
    Clock::time_point deadline = Clock::time_point::max();
    char buffer[sizeof(Record) * 64];
    std::size_t buffered = 0;
    bool restart = false;
  };

  static bool readable(int fd) noexcept {
    pollfd p{fd, POLLIN, 0};
    return ::poll(&p, 1, 0) > 0;
  }

  // Next range from the shared cursor: small enough at the tail that the
  // workers finish together.
  bool take_chunk(std::uint32_t& begin, std::uint32_t& end) {
    if (cursor_ >= n_) return false;
    const std::uint32_t remaining = n_ - cursor_;
    const std::uint32_t balanced = remaining / (2u * static_cast<std::uint32_t>(slots_.size()));
    const std::uint32_t size = std::clamp<std::uint32_t>(balanced, 1u, static_cast<std::uint32_t>(options_.chunk));
    begin = cursor_;
    end = cursor_ + size;
    cursor_ = end;
    return true;
  }

  // Hands `s` its pending range (after a restart) or a fresh chunk; retires
  // it when there is no work left.
  void give_work(Slot& s) {
    if (s.next >= s.end && !take_chunk(s.next, s.end)) {
      retire(s, /*kill_first=*/false);
      return;
    }
    if (s.pid < 0) spawn(s);
    const Command cmd{s.next, s.end};
    s.deadline = Clock::now() + timeout_;
    // A failed write means the worker is gone; its EOF is handled by drain.
    write_all(s.cmd_fd, &cmd, sizeof(cmd));
  }

  void spawn(Slot& s) {
    int cmd[2];
    int res[2];
    if (::pipe(cmd) != 0) throw_errno("evaluate_with_fcl: pipe");
    if (::pipe(res) != 0) {
      ::close(cmd[0]);
      ::close(cmd[1]);
      throw_errno("evaluate_with_fcl: pipe");
    }
    const pid_t pid = ::fork();
    if (pid < 0) {
      for (int fd : {cmd[0], cmd[1], res[0], res[1]}) ::close(fd);
      throw_errno("evaluate_with_fcl: fork");
    }
    if (pid == 0) {
      // Other workers' pipe ends must not stay open here, or they would not
      // see EOF when the parent closes its side.
      for (Slot& other : slots_) {
        if (other.cmd_fd >= 0) ::close(other.cmd_fd);
        if (other.res_fd >= 0) ::close(other.res_fd);
      }
      ::close(cmd[1]);
      ::close(res[0]);
      worker_main(cmd[0], res[1], pairs_, options_);
    }
    ::close(cmd[0]);
    ::close(res[1]);
    ::fcntl(res[0], F_SETFL, ::fcntl(res[0], F_GETFL) | O_NONBLOCK);
    s.pid = pid;
    s.cmd_fd = cmd[1];
    s.res_fd = res[0];
    s.buffered = 0;
  }

  void retire(Slot& s, bool kill_first) noexcept {
    if (s.pid < 0) return;
    if (kill_first) ::kill(s.pid, SIGKILL);
    close_fd(s.cmd_fd);  // an idle worker exits on EOF
    close_fd(s.res_fd);
    reap(s.pid);
    s.pid = -1;
    s.buffered = 0;
    s.restart = false;
    s.deadline = Clock::time_point::max();
  }

  // Reads what the worker has written; handles its death (EOF).
  void drain(Slot& s) {
    for (;;) {
      const ssize_t n = ::read(s.res_fd, s.buffer + s.buffered, sizeof(s.buffer) - s.buffered);
      if (n < 0 && errno == EINTR) continue;
      if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) return;
      if (n <= 0) {
        // EOF or a read error: the worker is gone.
        if (s.next < s.end) {
          fail_current(s, FclOutcome::kCrash);
        } else {
          retire(s, /*kill_first=*/true);
          give_work(s);
        }
        return;
      }
      s.buffered += static_cast<std::size_t>(n);
      std::size_t used = 0;
      while (s.buffered - used >= sizeof(Record)) {
        Record r;
        std::memcpy(&r, s.buffer + used, sizeof(r));
        used += sizeof(Record);
        accept(s, r);
      }
      std::memmove(s.buffer, s.buffer + used, s.buffered - used);
      s.buffered -= used;
      if (s.restart) {
        retire(s, /*kill_first=*/true);
        give_work(s);
        return;
      }
      if (s.next >= s.end) {
        give_work(s);
        if (s.pid < 0) return;
      }
    }
  }

  void accept(Slot& s, const Record& r) {
    if (r.index != s.next) throw std::logic_error("evaluate_with_fcl: worker answered out of order");
    FclEvaluation& e = out_[r.index];
    switch (r.status) {
      case RecordStatus::kOk:
        e.outcome = FclOutcome::kOk;
        e.result.distance = r.distance;
        e.result.p_WA = Eigen::Vector3d(r.p_WA[0], r.p_WA[1], r.p_WA[2]);
        e.result.p_WB = Eigen::Vector3d(r.p_WB[0], r.p_WB[1], r.p_WB[2]);
        e.result.n_AB_W = Eigen::Vector3d(r.n_AB_W[0], r.n_AB_W[1], r.n_AB_W[2]);
        break;
      case RecordStatus::kSkipped:
        e.outcome = FclOutcome::kSkipped;
        break;
      case RecordStatus::kThrew:
        e.outcome = FclOutcome::kCrash;
        break;
      case RecordStatus::kStalled:
        e.outcome = FclOutcome::kStall;
        s.restart = true;  // the worker ended itself after this record
        break;
    }
    e.collide = r.collide != 0;
    e.collide_evaluated = r.collide_evaluated != 0;
    ++s.next;
    ++answered_;
    s.deadline = Clock::now() + timeout_;
  }

  // The worker crashed or stalled on s.next: record it, replace the worker
  // and resume at the following pair.
  void fail_current(Slot& s, FclOutcome outcome) {
    out_[s.next].outcome = outcome;
    ++s.next;
    ++answered_;
    retire(s, /*kill_first=*/true);
    give_work(s);
  }

  const std::vector<std::pair<Shape, Shape>>& pairs_;
  const FclPoolOptions& options_;
  std::vector<FclEvaluation>& out_;
  const std::uint32_t n_;
  const Clock::duration timeout_;
  std::vector<Slot> slots_;
  std::uint32_t cursor_ = 0;
  std::uint32_t answered_ = 0;
};

}  // namespace

std::vector<FclEvaluation> evaluate_with_fcl(const std::vector<std::pair<Shape, Shape>>& pairs,
                                             const FclPoolOptions& options) {
  if (!(options.timeout_s > 0.0) || !std::isfinite(options.timeout_s)) {
    throw std::invalid_argument("evaluate_with_fcl: options.timeout_s must be positive and finite");
  }
  if (!(options.wall_timeout_s >= 0.0) || !std::isfinite(options.wall_timeout_s)) {
    throw std::invalid_argument("evaluate_with_fcl: options.wall_timeout_s must be finite and >= 0");
  }
  if (options.workers < 1) throw std::invalid_argument("evaluate_with_fcl: options.workers must be >= 1");
  if (options.chunk < 1) throw std::invalid_argument("evaluate_with_fcl: options.chunk must be >= 1");
  if (pairs.size() >= std::numeric_limits<std::uint32_t>::max()) {
    throw std::invalid_argument("evaluate_with_fcl: too many pairs");
  }
  for (const auto& [a, b] : pairs) {
    validate(a);
    validate(b);
  }
  std::vector<FclEvaluation> out(pairs.size());
  if (pairs.empty()) return out;
  const IgnoreSigpipe ignore_sigpipe;
  Pool pool(pairs, options, out);
  pool.run();
  return out;
}

FclOutcomeCounts count_outcomes(const std::vector<FclEvaluation>& evaluations) noexcept {
  FclOutcomeCounts c;
  for (const FclEvaluation& e : evaluations) {
    switch (e.outcome) {
      case FclOutcome::kOk:
        ++c.ok;
        break;
      case FclOutcome::kCrash:
        ++c.crash;
        break;
      case FclOutcome::kStall:
        ++c.stall;
        break;
      case FclOutcome::kSkipped:
        ++c.skipped;
        break;
    }
  }
  return c;
}

}  // namespace clearance::validation
