#include "sagmill/io/output_folder.hpp"

#include <fcntl.h>
#include <fnmatch.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <random>
#include <sstream>

#include "sagmill/io/error.hpp"

namespace sagmill::io {

namespace fs = std::filesystem;

namespace {

std::string shown(const fs::path& p) {
  return p.string();
}

// The nearest existing ancestor of `p` (itself when it exists); empty when none (relative
// paths end at the current folder, which exists).
fs::path nearest_existing(const fs::path& p) {
  std::error_code ec;
  fs::path q = p;
  while (!q.empty() && !fs::exists(q, ec))
    q = q.parent_path();
  return q.empty() ? fs::path(".") : q;
}

// Creates and removes a probe file in `dir`; the errno text when it cannot, else "".
std::string probe_writable(const fs::path& dir) {
  std::random_device rd;
  std::ostringstream name;
  name << ".sagmill-probe." << ::getpid() << '.' << std::hex << rd();
  const fs::path probe = dir / name.str();
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) return std::strerror(errno);
  const char byte = 0;
  std::string why;
  if (::write(fd, &byte, 1) != 1) why = std::strerror(errno);
  if (::close(fd) != 0 && why.empty()) why = std::strerror(errno);
  ::unlink(probe.c_str());
  return why;
}

bool is_current_folder(const fs::path& dir) {
  std::error_code ec;
  const fs::path cwd = fs::current_path(ec);
  if (ec) return false;
  return fs::equivalent(dir, cwd, ec) && !ec;
}

std::string with_dir(std::string text, const fs::path& dir) {
  const std::string d = shown(dir);
  for (auto at = text.find("DIR"); at != std::string::npos; at = text.find("DIR", at + d.size()))
    text.replace(at, 3, d);
  return text;
}

}  // namespace

bool same_path(const fs::path& a, const fs::path& b) {
  std::error_code ec;
  if (fs::exists(a, ec) && fs::exists(b, ec)) {
    const bool same = fs::equivalent(a, b, ec);
    if (!ec) return same;
  }
  const fs::path ca = fs::weakly_canonical(fs::absolute(a, ec), ec);
  const fs::path cb = fs::weakly_canonical(fs::absolute(b, ec), ec);
  return !ca.empty() && ca.lexically_normal() == cb.lexically_normal();
}

std::string list_files(const std::vector<fs::path>& files, const fs::path& dir, std::size_t max) {
  std::string out;
  const std::size_t n = std::min(files.size(), max);
  for (std::size_t i = 0; i < n; ++i) {
    if (i) out += ", ";
    out += files[i].lexically_relative(dir).string();
  }
  if (files.size() > n) out += " and " + std::to_string(files.size() - n) + " more";
  return out;
}

std::vector<fs::path> existing_outputs(const fs::path& dir,
                                       const std::vector<std::string>& patterns) {
  std::vector<fs::path> found;
  std::error_code ec;
  for (const auto& pattern : patterns) {
    const fs::path pat(pattern);
    const fs::path folder = pat.has_parent_path() ? dir / pat.parent_path() : dir;
    const std::string name = pat.filename().string();
    if (!fs::is_directory(folder, ec)) continue;
    for (const auto& e : fs::directory_iterator(folder, ec)) {
      if (e.is_directory(ec)) continue;
      const std::string file = e.path().filename().string();
      if (::fnmatch(name.c_str(), file.c_str(), FNM_PERIOD) == 0) found.push_back(e.path());
    }
  }
  std::sort(found.begin(), found.end());
  found.erase(std::unique(found.begin(), found.end()), found.end());
  return found;
}

std::vector<fs::path> stale_temporary_files(const fs::path& dir) {
  // write_file_atomically's temporaries: "." + name + ".tmp." + pid + "." + hex.
  std::vector<fs::path> stale;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return stale;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string n = e.path().filename().string();
    if (n.size() < 8 || n[0] != '.' || !e.is_regular_file(ec)) continue;
    const auto at = n.rfind(".tmp.");
    if (at == std::string::npos || at == 0) continue;
    const std::string rest = n.substr(at + 5);
    const auto dot = rest.find('.');
    if (dot == std::string::npos || dot == 0 || dot + 1 == rest.size()) continue;
    const std::string pid = rest.substr(0, dot), hex = rest.substr(dot + 1);
    if (pid.size() > 10 || pid.find_first_not_of("0123456789") != std::string::npos) continue;
    if (hex.find_first_not_of("0123456789abcdef") != std::string::npos) continue;
    const long long p = std::stoll(pid);
    bool alive = false;
    if (p > 0 && p <= 0x7fffffff) {  // never kill(0) or kill(-n): those name process groups
      alive = ::kill(static_cast<pid_t>(p), 0) == 0 || errno == EPERM;  // EPERM: someone else's
    }
    if (!alive) stale.push_back(e.path());
  }
  std::sort(stale.begin(), stale.end());
  return stale;
}

OutputFolder::OutputFolder(fs::path dir, OutputPolicy policy)
    : dir_(std::move(dir)), policy_(std::move(policy)) {}

OutputFolder::~OutputFolder() {
  // Folders this run made and left empty (an error after the checks): gone again. A folder
  // with anything in it stays (fs::remove does not remove a non-empty folder).
  std::error_code ec;
  if (!created_.empty()) {
    for (const auto& pattern : policy_.outputs) {
      const fs::path pat(pattern);
      if (pat.has_parent_path()) fs::remove(dir_ / pat.parent_path(), ec);
    }
  }
  for (auto it = created_.rbegin(); it != created_.rend(); ++it) {
    if (!fs::remove(*it, ec)) break;
  }
}

void OutputFolder::check() const {
  const std::string& opt = policy_.option;
  if (dir_.empty()) {
    throw InputError(opt + ": an empty path; give the output folder (e.g. " + opt + " run1)");
  }
  std::error_code ec;
  if (fs::exists(dir_, ec)) {
    if (!fs::is_directory(dir_, ec)) {
      throw InputError(opt + " " + shown(dir_) + ": exists and is not a folder");
    }
    if (policy_.own_run) return;
    if (is_current_folder(dir_)) {
      throw InputError(opt + " " + shown(dir_) +
                       " is the current folder: give a folder of its own (e.g. " + opt +
                       " run1), so that the outputs never mix with other files");
    }
    const auto old = existing_outputs(dir_, policy_.outputs);
    if (!old.empty() && !policy_.force) {
      std::string msg = opt + " " + shown(dir_) + " holds the outputs of an earlier run (" +
                        list_files(old, dir_) + "): give another folder";
      if (!policy_.force_hint.empty()) msg += ", add " + policy_.force_hint + " to replace them";
      if (!policy_.resume_hint.empty()) msg += ", or " + with_dir(policy_.resume_hint, dir_);
      throw InputError(msg);
    }
    return;
  }
  const fs::path anc = nearest_existing(dir_);
  if (!fs::is_directory(anc, ec)) {
    throw InputError(opt + " " + shown(dir_) + ": cannot write: " + shown(anc) +
                     " is not a folder");
  }
}

void OutputFolder::prepare() {
  check();
  const std::string& opt = policy_.option;
  std::error_code ec;
  // Make the missing levels one by one, so that exactly those can be removed again.
  std::vector<fs::path> missing;
  for (fs::path q = dir_; !q.empty() && !fs::exists(q, ec); q = q.parent_path())
    missing.push_back(q);
  for (auto it = missing.rbegin(); it != missing.rend(); ++it) {
    if (!fs::create_directory(*it, ec) && ec) {
      throw InputError(opt + " " + shown(dir_) + ": cannot write: cannot create the folder " +
                       shown(*it) + ": " + ec.message());
    }
    created_.push_back(*it);
  }
  if (const std::string why = probe_writable(dir_); !why.empty()) {
    throw InputError(opt + " " + shown(dir_) + ": cannot write into this folder: " + why);
  }
  std::vector<fs::path> folders{dir_};
  for (const auto& pattern : policy_.outputs) {
    const fs::path pat(pattern);
    if (pat.has_parent_path()) folders.push_back(dir_ / pat.parent_path());
  }
  std::sort(folders.begin(), folders.end());
  folders.erase(std::unique(folders.begin(), folders.end()), folders.end());
  std::vector<fs::path> doomed;
  for (const auto& f : folders) {
    const auto stale = stale_temporary_files(f);
    doomed.insert(doomed.end(), stale.begin(), stale.end());
  }
  if (policy_.force && !policy_.own_run) {
    const auto old = existing_outputs(dir_, policy_.outputs);
    doomed.insert(doomed.end(), old.begin(), old.end());
  }
  for (const auto& f : doomed) {
    if (!fs::remove(f, ec) && ec) {
      throw InputError(opt + " " + shown(dir_) + ": cannot remove " + shown(f) + ": " +
                       ec.message());
    }
    removed_.push_back(f);
  }
}

void check_output_file(const fs::path& file, const std::string& option,
                       const std::vector<fs::path>& inputs) {
  if (file.empty()) throw InputError(option + ": an empty path; give a file name");
  std::error_code ec;
  if (fs::is_directory(file, ec)) {
    throw InputError(option + " " + shown(file) + ": is a directory; give a file name");
  }
  for (const auto& in : inputs) {
    if (!in.empty() && same_path(file, in)) {
      throw InputError(option + " " + shown(file) + " is the input file " + shown(in) +
                       ": writing it would destroy the input; give another file name");
    }
  }
  const fs::path parent = file.has_parent_path() ? file.parent_path() : fs::path(".");
  const fs::path anc = nearest_existing(parent);
  if (!fs::is_directory(anc, ec)) {
    throw InputError(option + " " + shown(file) + ": cannot write: " + shown(anc) +
                     " is not a folder");
  }
  if (const std::string why = probe_writable(anc); !why.empty()) {
    throw InputError(option + " " + shown(file) + ": cannot write into " + shown(anc) + ": " + why);
  }
}

}  // namespace sagmill::io
