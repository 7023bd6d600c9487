#include "app_common.hpp"

#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <iostream>

#include <CLI/CLI.hpp>

#include "sagmill/io/error.hpp"
#include "sagmill/io/provenance.hpp"

namespace sagmill::app {

bool run_plot_script(const std::string& tool, const std::string& script_path,
                     const char* env_override, const std::string& out_dir,
                     const std::string& what) {
  namespace fs = std::filesystem;
  const char* env = std::getenv(env_override);
  const fs::path script = env ? fs::path(env) : fs::path(script_path);
  if (!fs::exists(script)) {
    std::fprintf(stderr, "%s: warning: %s not found, no %s\n", tool.c_str(),
                 script.string().c_str(), what.c_str());
    return false;
  }
  const fs::path log = fs::path(out_dir) / (script.stem().string() + ".log");
  // Every path quoted for the shell, a ' inside one included: a folder name is never code.
  const auto quoted = [](const std::string& p) {
    std::string q = "'";
    for (const char c : p)
      q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
  };
  const std::string cmd = "/usr/bin/python3 " + quoted(script.string()) + " " + quoted(out_dir) +
                          " > /dev/null 2> " + quoted(log.string());
  if (std::system(cmd.c_str()) != 0) {
    std::fprintf(stderr, "%s: warning: %s failed (see %s), no %s\n", tool.c_str(),
                 script.string().c_str(), log.string().c_str(), what.c_str());
    return false;
  }
  std::error_code ec;
  fs::remove(log, ec);
  return true;
}

namespace {

volatile std::sig_atomic_t g_interrupt = 0;
char g_tool[64] = "sagmill";

extern "C" void note_interrupt(int sig) {
  g_interrupt = sig;
}

extern "C" void exit_interrupted(int sig) {
  // Only async-signal-safe calls: write(2) and _exit(2).
  char msg[160];
  std::size_t n = 0;
  const auto put = [&](const char* t) {
    while (*t && n + 1 < sizeof msg)
      msg[n++] = *t++;
  };
  put(g_tool);
  put(": interrupted by signal ");
  char num[4] = {static_cast<char>('0' + (sig / 10) % 10), static_cast<char>('0' + sig % 10), 0, 0};
  put(sig >= 10 ? num : num + 1);
  put("; stopped (no output is half-written)\n");
  const ssize_t ignored = ::write(STDERR_FILENO, msg, n);
  (void)ignored;
  ::_exit(kInterrupted);
}

void install(void (*handler)(int)) {
  struct sigaction sa {};
  sa.sa_handler = handler;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;
  ::sigaction(SIGINT, &sa, nullptr);
  ::sigaction(SIGTERM, &sa, nullptr);
}

// Flushes stdout (C and C++ streams); false when anything written to it was lost.
bool flush_stdout(std::string* why) {
  std::cout.flush();
  const bool cpp_ok = !std::cout.fail();
  errno = 0;
  const bool c_ok = std::fflush(stdout) == 0 && !std::ferror(stdout);
  if (cpp_ok && c_ok) return true;
  *why = errno != 0 ? std::strerror(errno) : "write error";
  return false;
}

}  // namespace

void catch_interrupts() {
  install(note_interrupt);
}

int interrupt_signal() {
  return static_cast<int>(g_interrupt);
}

void exit_on_interrupt(const std::string& tool) {
  std::snprintf(g_tool, sizeof g_tool, "%s", tool.c_str());
  install(exit_interrupted);
}

DeferInterrupts::DeferInterrupts() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  ::sigprocmask(SIG_BLOCK, &set, nullptr);
}

DeferInterrupts::~DeferInterrupts() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  ::sigprocmask(SIG_UNBLOCK, &set, nullptr);
}

int run_guarded(const std::string& tool, const std::function<int()>& body) {
  int code = kFailure;
  try {
    code = body();
  } catch (const Interrupted& e) {
    std::cerr << tool << ": " << e.what() << '\n';
    code = kInterrupted;
  } catch (const InputError& e) {
    std::cerr << tool << ": error: " << e.what() << '\n';
    code = kBadInput;
  } catch (const std::exception& e) {
    std::cerr << tool << ": error: " << e.what() << '\n';
    code = kFailure;
  }
  std::string why;
  if (!flush_stdout(&why)) {
    std::cerr << tool << ": error: cannot write standard output: " << why << '\n';
    if (code == kOk) code = kFailure;
  }
  return code;
}

std::optional<int> parse_command_line(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kOk : kBadInput;
  }
  return std::nullopt;
}

void print_version(const std::string& tool) {
  std::cout << tool << ' ' << io::provenance_json(tool, "").dump() << '\n';
}

}  // namespace sagmill::app
