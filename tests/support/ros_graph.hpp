#pragma once
// A ROS graph of the test's own: a rosmaster on a free loopback port, started on first use
// (test discovery lists the tests without starting anything), this process's roscpp on it, and
// child processes (roslaunch, nodes) in process groups of their own that the test stops and
// checks for leftovers. The master is stopped and reaped when the process exits.

#include <arpa/inet.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <ros/callback_queue.h>
#include <ros/ros.h>

namespace activesense::test {

/// A child process in its own process group.
class ChildProcess {
 public:
  /// Runs `arguments`; its standard output and error go to `output` when given (the test shows
  /// the file's end when it fails, tail()), else to the test's.
  explicit ChildProcess(const std::vector<std::string>& arguments, const std::filesystem::path& output = {}) {
    pid_ = ::fork();
    if (pid_ < 0) throw std::runtime_error("fork failed");
    if (pid_ == 0) {
      ::setpgid(0, 0);
      if (!output.empty()) {
        if (std::FILE* file = std::fopen(output.c_str(), "w")) {
          ::dup2(::fileno(file), STDOUT_FILENO);
          ::dup2(::fileno(file), STDERR_FILENO);
        }
      }
      std::vector<char*> argv;
      for (const auto& argument : arguments) argv.push_back(const_cast<char*>(argument.c_str()));
      argv.push_back(nullptr);
      ::execvp(argv[0], argv.data());
      ::_exit(127);
    }
    ::setpgid(pid_, pid_);
  }
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;
  ~ChildProcess() { stop(std::chrono::seconds(5)); }

  /// SIGINT to the group (what Ctrl-C does), SIGKILL after `grace`; returns whether the process
  /// ended by itself within the grace period.
  bool stop(std::chrono::seconds grace) {
    if (pid_ <= 0) return true;
    ::kill(-pid_, SIGINT);
    const auto deadline = std::chrono::steady_clock::now() + grace;
    bool ended = false;
    while (std::chrono::steady_clock::now() < deadline) {
      if (::waitpid(pid_, &status_, WNOHANG) == pid_) {
        ended = true;
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    if (!ended) {
      ::kill(-pid_, SIGKILL);
      ::waitpid(pid_, &status_, 0);
    }
    group_ = pid_;
    pid_ = -1;
    return ended;
  }

  /// After stop(): whether any process of the group is still alive (waits up to `grace`).
  bool group_alive(std::chrono::seconds grace) const {
    const auto deadline = std::chrono::steady_clock::now() + grace;
    while (::kill(-group_, 0) == 0) {
      if (std::chrono::steady_clock::now() > deadline) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    return false;
  }

  bool running() { return pid_ > 0 && ::waitpid(pid_, &status_, WNOHANG) == 0; }
  /// The process, and its group (until stop()).
  pid_t pid() const { return pid_; }

 private:
  pid_t pid_ = -1;
  pid_t group_ = -1;
  int status_ = 0;
};

/// The last `lines` lines of a text file (a child's output), for a failing test's message.
inline std::string tail(const std::filesystem::path& file, std::size_t lines) {
  std::ifstream in(file);
  std::deque<std::string> kept;
  for (std::string line; std::getline(in, line);) {
    kept.push_back(line);
    if (kept.size() > lines) kept.pop_front();
  }
  std::string text;
  for (const auto& line : kept) text += line + "\n";
  return text;
}

/// The test's ROS master and this process's roscpp node.
class RosGraph {
 public:
  static RosGraph& instance() {
    static RosGraph* graph = new RosGraph();  // lives until exit; stopped by the atexit handler
    return *graph;
  }
  const std::string& master_uri() const { return uri_; }
  const std::filesystem::path& home() const { return home_; }

 private:
  RosGraph() {
    home_ = std::filesystem::temp_directory_path() / ("activesense_ros_" + std::to_string(::getpid()));
    std::filesystem::create_directories(home_ / "log");
    const int port = free_port();
    uri_ = "http://127.0.0.1:" + std::to_string(port);
    ::setenv("ROS_MASTER_URI", uri_.c_str(), 1);
    ::setenv("ROS_IP", "127.0.0.1", 1);
    ::unsetenv("ROS_HOSTNAME");
    ::setenv("ROS_HOME", home_.c_str(), 1);
    ::setenv("ROS_LOG_DIR", (home_ / "log").c_str(), 1);
    // The nodes' ROS_INFO lines reach a child's output file as they are written (tail()).
    ::setenv("ROSCONSOLE_STDOUT_LINE_BUFFERED", "1", 1);
    // ROS's Python tools need Debian's python3 (a pyenv or virtualenv one lacks their modules).
    const char* path = std::getenv("PATH");
    ::setenv("PATH", ("/usr/bin:/bin:" + std::string(path ? path : "")).c_str(), 1);
    master_ = new ChildProcess({"rosmaster", "--core", "-p", std::to_string(port), "-w", "2"});
    int argc = 0;
    ::ros::init(argc, nullptr, "activesense_test", ::ros::init_options::NoSigintHandler | ::ros::init_options::AnonymousName);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (!::ros::master::check()) {
      if (std::chrono::steady_clock::now() > deadline) throw std::runtime_error("rosmaster did not start on " + uri_);
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    ::ros::start();
    std::atexit([] {
      ::ros::shutdown();
      RosGraph& graph = instance();
      delete graph.master_;
      std::filesystem::remove_all(graph.home_);
    });
  }

  // A free loopback port for rosmaster below the kernel's ephemeral range (Linux's
  // ip_local_port_range, 32768-60999 by default): every ROS node binds its XML-RPC and TCPROS
  // servers to port 0, which the kernel takes from that range, so no node of a test running
  // beside this one can take the port between this check and rosmaster's bind (a port from the
  // range once went to another process meanwhile: "port 32903 is already in use", and this
  // test's nodes registered with that process). Candidates start from the process id, so that
  // concurrent test processes try different ones. Where the range starts low, any free port.
  static int free_port() {
    int ephemeral_low = 32768;
    if (std::FILE* range = std::fopen("/proc/sys/net/ipv4/ip_local_port_range", "r")) {
      if (std::fscanf(range, "%d", &ephemeral_low) != 1) ephemeral_low = 32768;
      std::fclose(range);
    }
    const int first = 10000, span = ephemeral_low - first;
    for (int attempt = 0; span > 1000 && attempt < 200; ++attempt) {
      const int port = first + int((unsigned(::getpid()) * 7919u + unsigned(attempt) * 104729u) % unsigned(span));
      if (bindable(port)) return port;
    }
    const int port = bound_port(0);
    if (port < 0) throw std::runtime_error("no free loopback port");
    return port;
  }
  static bool bindable(int port) { return bound_port(port) == port; }
  // Binds a loopback socket to `port` (0: the kernel's choice), closes it; the port it had, -1 if
  // the bind failed.
  static int bound_port(int port) {
    const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
    if (fd < 0) return -1;
    sockaddr_in address{};
    address.sin_family = AF_INET;
    address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    address.sin_port = htons(std::uint16_t(port));
    socklen_t length = sizeof(address);
    const bool ok = ::bind(fd, reinterpret_cast<sockaddr*>(&address), sizeof(address)) == 0 &&
                    ::getsockname(fd, reinterpret_cast<sockaddr*>(&address), &length) == 0;
    ::close(fd);
    return ok ? ntohs(address.sin_port) : -1;
  }

  std::string uri_;
  std::filesystem::path home_;
  ChildProcess* master_ = nullptr;
};

/// Waits until `condition()` holds, for up to `timeout`; serves the global callback queue.
template <typename Condition>
bool wait_until(Condition condition, std::chrono::milliseconds timeout = std::chrono::milliseconds(5000)) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!condition()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    ::ros::getGlobalCallbackQueue()->callAvailable(::ros::WallDuration(0.01));
  }
  return true;
}

}  // namespace activesense::test
