// A real single-node Slurm for a test (Debian's slurm-wlm and munge, installed by
// ci/install-deps.sh): munged, slurmctld and slurmd started as root in the foreground with a
// generated configuration in a temporary folder, on loopback ports of their own, and stopped by
// PID when the object goes. SLURM_CONF points the test's (and its children's) sbatch, squeue and
// scancel at it. No cgroups on these machines: proctrack/linuxproc and task/none.
#pragma once

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

namespace galio::test {

class SlurmCluster {
 public:
  SlurmCluster()
      : dir_(std::filesystem::temp_directory_path() / ("galio_slurm_" + std::to_string(getpid()))) {
    namespace fs = std::filesystem;
    fs::remove_all(dir_);
    for (const char* sub : {"munge", "ctld", "d", "log"}) fs::create_directories(dir_ / sub);
    if (geteuid() != 0) {
      error_ = "not root: slurmd and munged need root here";
      return;
    }
    for (const char* tool :
         {"/usr/sbin/munged", "/usr/sbin/slurmctld", "/usr/sbin/slurmd", "/usr/bin/sbatch"}) {
      if (!fs::exists(tool)) {
        error_ = std::string(tool) + " is missing (ci/install-deps.sh installs slurm-wlm, munge)";
        return;
      }
    }
    const std::string key = (dir_ / "munge/munge.key").string();
    {
      std::ofstream k(key, std::ios::binary);
      std::ifstream random("/dev/urandom", std::ios::binary);
      std::vector<char> bytes(1024);
      random.read(bytes.data(), bytes.size());
      k.write(bytes.data(), bytes.size());
    }
    fs::permissions(key, fs::perms::owner_read | fs::perms::owner_write);
    const std::string socket = (dir_ / "munge/munge.socket").string();
    Start({"/usr/sbin/munged", "--foreground", "--force", "--key-file=" + key, "--socket=" + socket,
           "--pid-file=" + (dir_ / "munge/munged.pid").string(),
           "--log-file=" + (dir_ / "munge/munged.log").string(),
           "--seed-file=" + (dir_ / "munge/seed").string()});
    WriteConfig(socket);
    setenv("SLURM_CONF", conf_.c_str(), 1);
    WaitFor([&] { return std::filesystem::exists(socket); });
    Start({"/usr/sbin/slurmctld", "-D", "-i", "-f", conf_});
    Start({"/usr/sbin/slurmd", "-D", "-f", conf_});
    if (!WaitFor([] { return std::system("sinfo -h -o %T 2>/dev/null | grep -q idle") == 0; })) {
      error_ = "the node never became idle (logs in " + (dir_ / "log").string() + ")";
    }
  }

  ~SlurmCluster() {
    for (auto it = pids_.rbegin(); it != pids_.rend(); ++it) kill(*it, SIGTERM);
    for (pid_t pid : pids_) waitpid(pid, nullptr, 0);
    unsetenv("SLURM_CONF");
    std::filesystem::remove_all(dir_);
  }

  // Empty when the cluster is up; else why not.
  const std::string& error() const { return error_; }

 private:
  void WriteConfig(const std::string& socket) {
    char host[256] = {0};
    gethostname(host, sizeof(host) - 1);
    std::string name = host;
    name = name.substr(0, name.find('.'));
    const int port = 20000 + getpid() % 20000;
    conf_ = (dir_ / "slurm.conf").string();
    const std::string d = dir_.string();
    std::ofstream c(conf_);
    c << "ClusterName=galiotest\nSlurmctldHost=" << name << "(127.0.0.1)\n"
      << "SlurmctldPort=" << port << "\nSlurmdPort=" << port + 1 << "\n"
      << "AuthType=auth/munge\nCredType=cred/munge\nAuthInfo=socket=" << socket << "\n"
      << "SlurmUser=root\nSlurmdUser=root\n"
      << "StateSaveLocation=" << d << "/ctld\nSlurmdSpoolDir=" << d << "/d\n"
      << "SlurmctldPidFile=" << d << "/ctld/slurmctld.pid\nSlurmdPidFile=" << d << "/d/slurmd.pid\n"
      << "SlurmctldLogFile=" << d << "/log/slurmctld.log\nSlurmdLogFile=" << d
      << "/log/slurmd.log\n"
      << "ProctrackType=proctrack/linuxproc\nTaskPlugin=task/none\n"
      << "SelectType=select/cons_tres\nSelectTypeParameters=CR_Core\n"
      << "ReturnToService=2\nMpiDefault=none\nAccountingStorageType=accounting_storage/none\n"
      << "JobCompType=jobcomp/none\n"
      << "NodeName=" << name << " NodeAddr=127.0.0.1 CPUs=2 RealMemory=8000 State=UNKNOWN\n"
      << "PartitionName=test Nodes=" << name << " Default=YES MaxTime=INFINITE State=UP\n";
  }

  void Start(std::vector<std::string> args) {
    const std::string log =
        (dir_ / "log" / (std::filesystem::path(args[0]).filename().string() + ".out")).string();
    const pid_t pid = fork();
    if (pid == 0) {
      std::freopen(log.c_str(), "w", stdout);
      std::freopen(log.c_str(), "a", stderr);
      std::vector<char*> argv;
      for (std::string& a : args) argv.push_back(a.data());
      argv.push_back(nullptr);
      execv(argv[0], argv.data());
      _exit(127);
    }
    pids_.push_back(pid);
  }

  template <class F>
  static bool WaitFor(F done) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
    while (std::chrono::steady_clock::now() < deadline) {
      if (done()) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    return false;
  }

  std::filesystem::path dir_;
  std::string conf_, error_;
  std::vector<pid_t> pids_;
};

}  // namespace galio::test
