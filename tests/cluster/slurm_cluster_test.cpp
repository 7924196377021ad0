// A real single-host Slurm cluster: munged, slurmctld and slurmd on localhost, run by the test
// from a temporary directory with a slurm.conf it writes (private munge key and socket, free
// ports, state and spool in the directory; nothing outside it is touched, and the daemons are
// stopped and the directory removed at the end). The sweep of `merge-studio batch --slurm`
// must give, run for run, the summary of the local unsharded batch (timing columns aside), also
// when one array task is killed mid-run and its shard re-submitted alone.
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace {
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

const std::string kBin = std::string(MERGE_BINARY_DIR) + "/merge-studio";
const std::string kScn = std::string(MERGE_SOURCE_DIR) + "/scenarios/";
// 2 scenarios x 5 durations x 2 discount factors x 2 planners = 40 cheap runs (coarse lattice,
// 3 to 7 s): 2.5 s of CPU for all in Release, about 4 times that under ASan.
const std::string kSweep = kScn + "empty_road.json " + kScn + "paper_scenario1.json" +
                           " --set planner.lattice.dj_mps3=1 --set sim.duration_s=3,4,5,6,7"
                           " --set planner.lattice.gamma=0.95,0.99 --planner safe,idm";

struct Result {
  int status = -1;
  std::string out;
};
std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  return {std::istreambuf_iterator<char>(in), {}};
}
// Runs a shell command; its stdout, and its stderr into `err` (appended).
Result sh(const std::string& command, const fs::path& err = "/dev/null") {
  const fs::path out = fs::temp_directory_path() / ("merge_cluster_out_" + std::to_string(::getpid()));
  const int r = std::system((command + " >" + out.string() + " 2>>" + err.string()).c_str());
  Result res{WIFEXITED(r) ? WEXITSTATUS(r) : -1, slurp(out)};
  fs::remove(out);
  return res;
}
bool on_path(const std::string& program) {
  return sh("command -v " + program).status == 0;
}
bool wait_until(const std::function<bool()>& done, double seconds, double poll_s = 0.1) {
  const auto end = Clock::now() + std::chrono::duration<double>(seconds);
  while (Clock::now() < end) {
    if (done()) return true;
    std::this_thread::sleep_for(std::chrono::duration<double>(poll_s));
  }
  return done();
}
int free_port() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t len = sizeof a;
  int port = -1;
  if (::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0 &&
      ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len) == 0)
    port = ntohs(a.sin_port);
  ::close(fd);
  return port;
}
pid_t pid_in(const fs::path& file) {
  std::ifstream in(file);
  long pid = 0;
  in >> pid;
  return static_cast<pid_t>(pid);
}

// The summary as rows of cells, without the timing columns (plan_ms_*).
std::vector<std::vector<std::string>> untimed_rows(const std::string& csv) {
  std::vector<std::vector<std::string>> rows;
  std::vector<bool> keep;
  std::istringstream in(csv);
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells{""};
    bool quoted = false;
    for (const char c : line) {
      if (c == '"') quoted = !quoted;
      else if (c == ',' && !quoted) cells.emplace_back();
      else cells.back() += c;
    }
    if (keep.empty())
      for (const auto& h : cells) keep.push_back(h.rfind("plan_ms", 0) != 0);
    std::vector<std::string> row;
    for (std::size_t i = 0; i < cells.size() && i < keep.size(); ++i)
      if (keep[i]) row.push_back(cells[i]);
    rows.push_back(row);
  }
  return rows;
}

class SlurmCluster : public ::testing::Test {
 protected:
  static inline fs::path dir_;
  static inline std::string skip_;
  static inline std::string local_csv_;
  static inline bool controller_started_ = false;

  static void SetUpTestSuite() {
    for (const char* p : {"munged", "mungekey", "slurmctld", "slurmd", "sbatch", "squeue", "scontrol"})
      if (!on_path(p)) {
        skip_ = std::string(p) + " not found: Slurm is not installed (scripts/setup.sh installs "
                                 "the Debian packages slurm-wlm and munge)";
        return;
      }
    if (!fs::exists(kBin)) {
      skip_ = "merge-studio not built";
      return;
    }
    char tmpl[] = "/tmp/merge_slurm_XXXXXX";
    if (!::mkdtemp(tmpl)) {
      skip_ = "cannot create a temporary directory";
      return;
    }
    dir_ = tmpl;
    const auto start = Clock::now();
    skip_ = start_cluster();
    const auto up = Clock::now();
    if (!skip_.empty()) return;
    local_csv_ = sh(kBin + " batch " + kSweep).out;
    std::cout << "cluster up in " << std::chrono::duration<double>(up - start).count()
              << " s; the local batch took "
              << std::chrono::duration<double>(Clock::now() - up).count() << " s\n";
  }

  static void TearDownTestSuite() {
    if (dir_.empty()) return;
    stop_cluster();
    std::error_code ec;
    fs::remove_all(dir_, ec);
    ::unsetenv("SLURM_CONF");
    dir_.clear();
  }

  void SetUp() override {
    if (!skip_.empty()) GTEST_SKIP() << "Slurm cannot start here: " << skip_;
  }

  static std::string start_cluster();
  static void stop_cluster();
  static std::string log_tail(const std::string& name) {
    const std::string t = slurp(dir_ / "log" / name);
    return name + ": " + t.substr(t.size() > 600 ? t.size() - 600 : 0);
  }
  // The array job id that `batch --slurm` printed ("array job 7 (...)").
  static std::string array_job(const std::string& out) {
    const auto at = out.find("array job ");
    if (at == std::string::npos) return "";
    return out.substr(at + 10, out.find(' ', at + 10) - at - 10);
  }
  static std::string task_state(const std::string& job, std::size_t shard) {
    const Result r = sh("squeue -h --states=all -r -j " + job + " -o '%i %T'");
    const std::string id = job + "_" + std::to_string(shard) + " ";
    const auto at = r.out.find(id);
    if (at == std::string::npos) return "";
    return r.out.substr(at + id.size(), r.out.find('\n', at) - at - id.size());
  }
  static bool is_final(const std::string& state) {
    for (const char* f : {"COMPLETED", "FAILED", "CANCELLED", "TIMEOUT", "OUT_OF_MEMORY", "NODE_FAIL",
                          "PREEMPTED", "BOOT_FAIL", "DEADLINE"})
      if (state == f) return true;
    return false;
  }
  static void expect_local_summary(const std::string& csv) {
    const auto want = untimed_rows(local_csv_), got = untimed_rows(csv);
    ASSERT_EQ(got.size(), 41u) << "a header and 40 runs";
    ASSERT_EQ(want.size(), got.size());
    for (std::size_t i = 0; i < want.size(); ++i) EXPECT_EQ(got[i], want[i]) << "row " << i;
  }
};

std::string SlurmCluster::start_cluster() {
  for (const char* sub : {"key", "run", "log", "state", "spool"}) fs::create_directories(dir_ / sub);
  // munged wants its socket's directories open to all and its key private.
  ::chmod(dir_.c_str(), 0755);
  ::chmod((dir_ / "run").c_str(), 0755);
  ::chmod((dir_ / "key").c_str(), 0700);
  const std::string d = dir_.string(), sock = d + "/run/munge.sock";
  const std::string log = d + "/log/daemons.txt";
  if (sh("mungekey --create --keyfile=" + d + "/key/munge.key", log).status != 0 ||
      sh("munged --key-file=" + d + "/key/munge.key --socket=" + sock + " --pid-file=" + d +
             "/run/munged.pid --log-file=" + d + "/log/munged.log --seed-file=" + d + "/key/seed",
         log).status != 0)
    return "munged did not start: " + slurp(log) + log_tail("munged.log");
  char host[256] = {};
  ::gethostname(host, sizeof host - 1);
  std::string user = sh("id -un").out;
  user = user.substr(0, user.find('\n'));
  const int ctld_port = free_port();
  int slurmd_port = free_port();
  while (slurmd_port == ctld_port) slurmd_port = free_port();
  std::ofstream(dir_ / "slurm.conf")
      << "ClusterName=mergetest\nSlurmctldHost=localhost(127.0.0.1)\n"
      << "SlurmctldPort=" << ctld_port << "\nSlurmdPort=" << slurmd_port << "\n"
      << "SlurmUser=" << user << "\nSlurmdUser=" << user << "\n"
      << "AuthType=auth/munge\nCredType=cred/munge\nAuthInfo=socket=" << sock << "\n"
      << "StateSaveLocation=" << d << "/state\nSlurmdSpoolDir=" << d << "/spool\n"
      << "SlurmctldPidFile=" << d << "/run/slurmctld.pid\nSlurmdPidFile=" << d << "/run/slurmd.pid\n"
      << "SlurmctldLogFile=" << d << "/log/slurmctld.log\nSlurmdLogFile=" << d << "/log/slurmd.log\n"
      << "ProctrackType=proctrack/linuxproc\nTaskPlugin=task/none\n"
      << "JobAcctGatherType=jobacct_gather/none\nAccountingStorageType=accounting_storage/none\n"
      << "SelectType=select/cons_tres\nSelectTypeParameters=CR_CPU\nSlurmdParameters=config_overrides\n"
      << "ReturnToService=2\nMpiDefault=none\nKillWait=2\n"
      << "NodeName=localhost NodeHostname=" << host << " NodeAddr=127.0.0.1 CPUs=2 State=UNKNOWN\n"
      << "PartitionName=test Nodes=localhost Default=YES MaxTime=INFINITE State=UP\n";
  ::setenv("SLURM_CONF", (d + "/slurm.conf").c_str(), 1);
  if (sh("slurmctld -f " + d + "/slurm.conf", log).status != 0)
    return "slurmctld did not start: " + slurp(log) + log_tail("slurmctld.log");
  controller_started_ = true;
  if (sh("slurmd -f " + d + "/slurm.conf -N localhost", log).status != 0)
    return "slurmd did not start: " + slurp(log) + log_tail("slurmd.log");
  if (!wait_until([] { return sh("sinfo -h -o %t").out.rfind("idle", 0) == 0; }, 30, 0.2))
    return "the node did not become idle: " + sh("sinfo -h -o %t").out + log_tail("slurmctld.log") +
           log_tail("slurmd.log");
  return "";
}

void SlurmCluster::stop_cluster() {
  const std::string d = dir_.string();
  if (controller_started_) {
    sh("scancel --full --signal=KILL --user=$(id -un)");
    wait_until([] { return sh("squeue -h -o %i").out.empty(); }, 20, 0.2);
    sh("scontrol shutdown");
    controller_started_ = false;
  }
  for (const char* pidfile : {"slurmd.pid", "slurmctld.pid"}) {
    const pid_t pid = pid_in(dir_ / "run" / pidfile);
    if (pid <= 0) continue;
    if (!wait_until([pid] { return ::kill(pid, 0) != 0; }, 10)) ::kill(pid, SIGKILL);
  }
  if (fs::exists(dir_ / "run" / "munge.sock")) sh("munged -s --socket=" + d + "/run/munge.sock");
}

TEST_F(SlurmCluster, FourShardsGiveTheLocalSummary) {
  const auto start = Clock::now();
  const fs::path sweep = dir_ / "clean";
  const fs::path err = dir_ / "clean.err";
  const Result r = sh(kBin + " batch " + kSweep + " --slurm --dir " + sweep.string() +
                          " --tasks 4 --wait", err);
  ASSERT_EQ(r.status, 0) << slurp(err);
  expect_local_summary(r.out);
  EXPECT_EQ(slurp(sweep / "summary.csv"), r.out);
  const Result status = sh(kBin + " batch-status " + sweep.string());
  EXPECT_EQ(status.status, 0) << status.out;
  EXPECT_NE(status.out.find("shards: 4 done"), std::string::npos) << status.out;
  // The directory holds this sweep: another one is refused before anything is submitted.
  const fs::path refused = dir_ / "other.err";
  EXPECT_EQ(sh(kBin + " batch " + kScn + "empty_road.json --slurm --dir " + sweep.string() +
                   " --tasks 1", refused).status,
            2);
  EXPECT_NE(slurp(refused).find("sweep.json: /sweep: holds another sweep"), std::string::npos)
      << slurp(refused);
  std::cout << "sweep on the cluster: "
            << std::chrono::duration<double>(Clock::now() - start).count() << " s\n";
}

// Kills a running array task (SIGKILL to its processes): its shard writes no part and fails, the
// merge job is cancelled, and re-submitting that shard alone completes the sweep.
TEST_F(SlurmCluster, AKilledShardResubmittedAloneGivesTheSameSummary) {
  const fs::path sweep = dir_ / "killed";
  const fs::path err = dir_ / "killed.err";
  const std::string submit = kBin + " batch " + kSweep + " --slurm --dir " + sweep.string() + " --tasks 4";
  const Result r = sh(submit, err);
  ASSERT_EQ(r.status, 0) << slurp(err);
  const std::string job = array_job(r.out);
  ASSERT_FALSE(job.empty()) << r.out;
  // The first task seen running whose part is not written yet (a shard may finish first).
  std::size_t killed = 0;
  for (std::size_t k = 2; k <= 4 && killed == 0; ++k) {
    std::string state;
    ASSERT_TRUE(wait_until([&] { return (state = task_state(job, k)) != "PENDING"; }, 60, 0.05));
    if (state != "RUNNING") continue;
    sh("scancel --full --signal=KILL " + job + "_" + std::to_string(k));
    // The signal is delivered asynchronously and the task may write its part in the meantime:
    // look for the part only once Slurm has the task in a final state ("" is an squeue that did
    // not answer, COMPLETING a task whose processes are still ending).
    if (!wait_until([&] { return is_final(task_state(job, k)); }, 30, 0.1)) continue;
    if (!fs::exists(sweep / "parts" / ("shard-" + std::to_string(k) + "-of-4.json"))) killed = k;
  }
  ASSERT_NE(killed, 0u) << "every task finished before it could be killed";
  const std::string shard = std::to_string(killed);
  Result status;
  ASSERT_TRUE(wait_until(
      [&] {
        status = sh(kBin + " batch-status " + sweep.string());
        return status.out.find("  running") == std::string::npos &&
               status.out.find("  pending") == std::string::npos;
      },
      60, 0.2));
  EXPECT_EQ(status.status, 1) << status.out;
  EXPECT_NE(status.out.find("shard " + shard + "/4  failed"), std::string::npos) << status.out;
  EXPECT_NE(status.out.find("--only-shards " + shard), std::string::npos) << status.out;
  EXPECT_FALSE(fs::exists(sweep / "summary.csv"));
  const Result again = sh(submit + " --only-shards " + shard + " --wait", err);
  ASSERT_EQ(again.status, 0) << slurp(err);
  expect_local_summary(again.out);
  EXPECT_EQ(sh(kBin + " batch-status " + sweep.string()).status, 0);
}

}  // namespace
