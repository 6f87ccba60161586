#include "host/cl/build_diagnostics.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <mutex>
#include <system_error>

namespace patchseg::cl {
namespace {

std::mutex& settings_mutex() {
  static std::mutex mutex;
  return mutex;
}

BuildDiagnosticsOptions& settings() {
  static BuildDiagnosticsOptions options;
  return options;
}

// Held while descriptor 2 points elsewhere, so two builds never swap it at once.
std::mutex& redirect_mutex() {
  static std::mutex mutex;
  return mutex;
}

// Everything `run` writes to descriptor 2, which is restored even when `run`
// throws. Without a temporary file the output is left on stderr.
std::string capture_stderr(const std::function<void()>& run) {
  std::FILE* sink = std::tmpfile();
  if (sink == nullptr) {
    run();
    return {};
  }
  std::fflush(stderr);
  std::cerr.flush();
  const int saved = ::dup(STDERR_FILENO);
  if (saved < 0 || ::dup2(::fileno(sink), STDERR_FILENO) < 0) {
    if (saved >= 0) ::close(saved);
    std::fclose(sink);
    run();
    return {};
  }
  const auto restore = [&] {
    std::fflush(stderr);
    std::cerr.flush();
    ::dup2(saved, STDERR_FILENO);
    ::close(saved);
  };
  try {
    run();
  } catch (...) {
    restore();
    std::fclose(sink);
    throw;
  }
  restore();
  std::string text;
  std::rewind(sink);
  char buffer[4096];
  for (std::size_t n; (n = std::fread(buffer, 1, sizeof buffer, sink)) > 0;) text.append(buffer, n);
  std::fclose(sink);
  return text;
}

bool blank(const std::string& text) { return text.find_first_not_of(" \t\r\n") == std::string::npos; }

std::string name_of_building_device(const ::cl::Device& device) {
  try {
    return device.getInfo<CL_DEVICE_NAME>();
  } catch (const ::cl::Error&) {
    return "(unknown device)";
  }
}

std::string now_text() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm utc{};
  ::gmtime_r(&now, &utc);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &utc);
  return text;
}

// Appends `entry` to the log in one write; false when the log cannot be written.
bool append_to_log(const std::string& path, const std::string& entry) {
  static bool started = false;  // guarded by redirect_mutex
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path log(path);
  if (log.has_parent_path()) fs::create_directories(log.parent_path(), ec);
  int flags = O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC;
  if (!started && fs::file_size(log, ec) > kMaxBuildLogBytes && !ec) flags |= O_TRUNC;
  const int fd = ::open(path.c_str(), flags, 0644);
  if (fd < 0) return false;
  started = true;
  const bool whole = ::write(fd, entry.data(), entry.size()) == static_cast<ssize_t>(entry.size());
  ::close(fd);
  return whole;
}

}  // namespace

void set_build_diagnostics(BuildDiagnosticsOptions options) {
  std::lock_guard<std::mutex> lock(settings_mutex());
  settings() = std::move(options);
}

BuildDiagnosticsOptions build_diagnostics() {
  std::lock_guard<std::mutex> lock(settings_mutex());
  return settings();
}

std::string build_with_diagnostics(const ::cl::Program& program, const ::cl::Device& device, const std::string& options,
                                   const std::string& label, const std::function<void()>& build) {
  const BuildDiagnosticsOptions where = build_diagnostics();
  std::lock_guard<std::mutex> lock(redirect_mutex());
  const std::string printed = capture_stderr(build);
  std::string log;
  try {
    log = program.getBuildInfo<CL_PROGRAM_BUILD_LOG>(device);
  } catch (const ::cl::Error&) {
    log.clear();
  }
  if (blank(printed) && blank(log)) return log;
  std::string entry = "== " + now_text() + " " + label + " for \"" + name_of_building_device(device) + "\" with \"" +
                      options + "\"\n" + log;
  if (!log.empty() && log.back() != '\n') entry += '\n';
  entry += printed;
  if (!printed.empty() && printed.back() != '\n') entry += '\n';
  const bool unwritable = !where.log_path.empty() && !append_to_log(where.log_path, entry);
  if (where.echo || unwritable) std::cerr << entry << std::flush;
  return log;
}

}  // namespace patchseg::cl
