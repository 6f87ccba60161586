#include "host/cl/clblast_tuner_output.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <fstream>
#include <sstream>

#include "host/core/error.hpp"
#include "host/core/trim.hpp"

namespace patchseg::cl {
namespace {

bool starts_with(const std::string& s, const std::string& prefix) { return s.rfind(prefix, 0) == 0; }

// Removes the terminal colour sequences (ESC [ ... m) the tuners print.
std::string strip_ansi(const std::string& line) {
  std::string out;
  for (std::size_t i = 0; i < line.size(); ++i) {
    if (line[i] == '\x1b' && i + 1 < line.size() && line[i + 1] == '[') {
      i += 2;
      while (i < line.size() && line[i] != 'm') ++i;
      continue;
    }
    out += line[i];
  }
  return out;
}

std::vector<std::string> split(const std::string& s, char separator) {
  std::vector<std::string> parts;
  std::string part;
  std::istringstream in(s);
  while (std::getline(in, part, separator)) parts.push_back(part);
  return parts;
}

bool parse_size(const std::string& text, std::size_t& value) {
  const std::string t = trim(text);
  if (t.empty() || !std::all_of(t.begin(), t.end(), [](char c) { return c >= '0' && c <= '9'; })) {
    return false;
  }
  value = std::stoull(t);
  return true;
}

bool is_gemm_kernel(const std::string& kernel) { return kernel == "Xgemm" || kernel == "XgemmDirect"; }

// Moves the PRECISION pseudo-parameter into the entry's precision.
void take_precision(ClblastKernelTuning& entry) {
  const auto it = entry.parameters.find("PRECISION");
  if (it == entry.parameters.end()) return;
  entry.precision = static_cast<clblast::Precision>(it->second);
  entry.parameters.erase(it);
}

std::string json_string(const nlohmann::json& json, const char* name) {
  const auto it = json.find(name);
  return it != json.end() && it->is_string() ? it->get<std::string>() : std::string();
}

}  // namespace

std::string clblast_kernel_of(const std::map<std::string, std::size_t>& parameters) {
  auto has = [&](const char* name) { return parameters.count(name) != 0; };
  auto any_prefix = [&](const char* prefix) {
    return std::any_of(parameters.begin(), parameters.end(),
                       [&](const auto& p) { return starts_with(p.first, prefix); });
  };
  if (has("XGEMM_MIN_INDIRECT_SIZE")) return "GemmRoutine";
  if (has("MWG") && has("NWG") && has("KWG")) return "Xgemm";
  if (has("WGD")) return "XgemmDirect";
  if (any_prefix("PADTRA_")) return "Padtranspose";
  if (any_prefix("TRA_")) return "Transpose";
  if (any_prefix("COPY_")) return "Copy";
  if (any_prefix("PAD_")) return "Pad";
  return "";
}

ClblastKernelTuning read_clblast_tuner_json(const std::filesystem::path& path, std::string* device_name) {
  const std::string name = path.string();
  std::ifstream in(path);
  if (!in) throw InputError(name, "cannot open CLBlast tuner output");
  nlohmann::json json;
  try {
    in >> json;
  } catch (const nlohmann::json::exception& e) {
    throw InputError(name, std::string("not valid JSON: ") + e.what());
  }
  if (!json.is_object()) throw InputError(name, "CLBlast tuner output must be a JSON object");
  const std::string best = json_string(json, "best_parameters");
  if (best.empty()) throw InputError(name, "no \"best_parameters\" in CLBlast tuner output");
  ClblastKernelTuning entry;
  for (const std::string& item : split(best, ' ')) {
    if (item.empty()) continue;
    const auto eq = item.find('=');
    std::size_t value = 0;
    if (eq == std::string::npos || !parse_size(item.substr(eq + 1), value)) {
      throw InputError(name, "malformed \"best_parameters\" item \"" + item + "\"");
    }
    entry.parameters[item.substr(0, eq)] = value;
  }
  take_precision(entry);
  entry.kernel = clblast_kernel_of(entry.parameters);
  if (entry.kernel.empty()) {
    throw InputError(name, "parameters of an unknown CLBlast kernel: \"" + best + "\"");
  }
  try {
    entry.time_ms = std::stod(json_string(json, "best_time"));
  } catch (const std::exception&) {
    entry.time_ms = 0.0;
  }
  if (is_gemm_kernel(entry.kernel)) {
    std::size_t m = 0, n = 0, k = 0;
    if (parse_size(json_string(json, "arg_m"), m) && parse_size(json_string(json, "arg_n"), n) &&
        parse_size(json_string(json, "arg_k"), k)) {
      entry.shape = {m, n, k};
    }
  }
  entry.source = path.filename().string() + " (" + json_string(json, "kernel_family") + ")";
  if (device_name) *device_name = json_string(json, "device");
  return entry;
}

std::vector<ClblastKernelTuning> read_clblast_tuner_log(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path.string(), "cannot open CLBlast tuner log");
  std::vector<ClblastKernelTuning> rows;
  std::vector<std::string> names;  // parameters of the current search space
  GemmShape shape;
  std::string line;
  while (std::getline(in, line)) {
    line = strip_ansi(line);
    const std::string t = trim(line);
    if (starts_with(t, "* Options given/available")) {
      names.clear();
      shape = {};
      continue;
    }
    if (starts_with(t, "-m ") || starts_with(t, "-n ") || starts_with(t, "-k ")) {
      std::size_t value = 0;
      const auto parts = split(t.substr(3), ' ');
      if (!parts.empty() && parse_size(parts[0], value)) {
        (t[1] == 'm' ? shape.m : t[1] == 'n' ? shape.n : shape.k) = value;
      }
      continue;
    }
    if (starts_with(t, "* Parameters explored:")) {
      names.clear();
      std::istringstream list(t.substr(std::string("* Parameters explored:").size()));
      for (std::string p; list >> p;) names.push_back(p);
      continue;
    }
    if (names.empty() || !starts_with(t, "|") || t.find("results match") == std::string::npos) {
      continue;
    }
    // | id | total | p1 p2 ... | local | global | compiles | time ms | perf | status |
    const auto fields = split(t, '|');
    if (fields.size() < 10) continue;
    std::size_t id = 0;
    if (!parse_size(fields[1], id)) continue;
    std::istringstream values(fields[3]);
    ClblastKernelTuning entry;
    bool ok = true;
    for (const auto& p : names) {
      std::string v;
      std::size_t value = 0;
      if (!(values >> v) || !parse_size(v, value)) {
        ok = false;
        break;
      }
      entry.parameters[p] = value;
    }
    // The time column is the last one that ends in "ms" before the status.
    double time_ms = -1.0;
    for (std::size_t f = fields.size() - 1; f > 3; --f) {
      const std::string cell = trim(fields[f]);
      if (cell.size() > 2 && cell.compare(cell.size() - 2, 2, "ms") == 0 && cell.find("OK") == std::string::npos) {
        try {
          time_ms = std::stod(cell);
        } catch (const std::exception&) {
          time_ms = -1.0;
        }
        break;
      }
    }
    if (!ok || time_ms <= 0.0) continue;
    entry.kernel = clblast_kernel_of(entry.parameters);
    if (entry.kernel.empty()) continue;
    entry.time_ms = time_ms;
    if (is_gemm_kernel(entry.kernel)) entry.shape = shape;
    entry.source = path.filename().string() + " row " + std::to_string(id);
    rows.push_back(std::move(entry));
  }
  return rows;
}

std::vector<ClblastKernelTuning> import_clblast_tuner_runs(const std::filesystem::path& dir, std::string* device_name) {
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) {
    throw InputError(dir.string(), "not a folder of CLBlast tuning jobs");
  }
  std::vector<std::filesystem::path> jobs;
  for (const auto& item : std::filesystem::directory_iterator(dir)) {
    if (item.is_directory()) jobs.push_back(item.path());
  }
  std::sort(jobs.begin(), jobs.end());
  std::string device;
  std::vector<ClblastKernelTuning> best;
  for (const auto& job : jobs) {
    std::vector<ClblastKernelTuning> candidates;
    std::vector<std::filesystem::path> files;
    for (const auto& item : std::filesystem::directory_iterator(job)) {
      const std::string file = item.path().filename().string();
      if (starts_with(file, "clblast_") && item.path().extension() == ".json") {
        files.push_back(item.path());
      }
    }
    std::sort(files.begin(), files.end());
    std::string source = job.filename().string();
    if (std::ifstream description(job / "job.json"); description) {
      try {
        const auto json = nlohmann::json::parse(description);
        source = json_string(json, "tuner") + " " + json_string(json, "arguments");
      } catch (const nlohmann::json::exception&) {
        // A job description is informative only.
      }
    }
    for (const auto& file : files) {
      std::string named;
      candidates.push_back(read_clblast_tuner_json(file, &named));
      if (!named.empty()) {
        if (!device.empty() && named != device) {
          throw InputError(file.string(), "results for device \"" + named + "\", but other files of " + dir.string() +
                                              " are for \"" + device + "\"");
        }
        device = named;
      }
    }
    if (std::filesystem::exists(job / "tuner.log")) {
      for (auto& row : read_clblast_tuner_log(job / "tuner.log")) candidates.push_back(std::move(row));
    }
    // The routine tuner also reads the kernel results copied into its folder;
    // those are imported from their own jobs.
    const bool routine_job =
        std::any_of(candidates.begin(), candidates.end(), [](const auto& c) { return c.kernel == "GemmRoutine"; });
    // Fastest per kernel (the switch point has no comparable time: its JSON wins).
    std::map<std::string, ClblastKernelTuning> per_kernel;
    for (auto& c : candidates) {
      if (routine_job && c.kernel != "GemmRoutine") continue;
      const auto it = per_kernel.find(c.kernel);
      if (it == per_kernel.end() || (c.kernel != "GemmRoutine" && c.time_ms < it->second.time_ms)) {
        per_kernel[c.kernel] = c;
      }
    }
    for (auto& [kernel, entry] : per_kernel) {
      entry.source = source + ": " + entry.source;
      best.push_back(entry);
    }
  }
  if (best.empty()) {
    throw InputError(dir.string(),
                     "no tuning result found (no clblast_*.json, no matching rows "
                     "in any <job>/tuner.log)");
  }
  if (device_name) *device_name = device;
  return best;
}

}  // namespace patchseg::cl
