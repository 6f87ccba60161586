#include "host/cl/clblast_tuning.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <sstream>
#include <unordered_map>

#include "host/cl/cl_check.hpp"
#include "host/core/error.hpp"

namespace patchseg::cl {
namespace {

constexpr const char* kFormatName = "patchseg-clblast-tuning";
constexpr int kFormatVersion = 1;

bool valid_precision(long value) { return value == 16 || value == 32 || value == 64 || value == 3232 || value == 6464; }

// Field access that reports the JSON path of a problem.
const nlohmann::json& field(const nlohmann::json& object, const char* name, const std::string& where,
                            const std::string& path) {
  if (!object.is_object()) throw InputError(path, where + " is not a JSON object");
  const auto it = object.find(name);
  if (it == object.end()) {
    throw InputError(path, "missing field \"" + where + (where.empty() ? "" : ".") + name + "\"");
  }
  return *it;
}

std::string string_field(const nlohmann::json& object, const char* name, const std::string& where,
                         const std::string& path) {
  const auto& value = field(object, name, where, path);
  if (!value.is_string()) {
    throw InputError(path, "field \"" + where + (where.empty() ? "" : ".") + name + "\" must be a string");
  }
  return value.get<std::string>();
}

std::size_t size_field(const nlohmann::json& value, const std::string& where, const std::string& path) {
  if (!value.is_number_integer() || value.get<long long>() < 0) {
    throw InputError(path, "field \"" + where + "\" must be a non-negative integer");
  }
  return value.get<std::size_t>();
}

ClblastKernelTuning parse_entry(const nlohmann::json& json, const std::string& where, const std::string& path) {
  ClblastKernelTuning entry;
  entry.kernel = string_field(json, "kernel", where, path);
  if (std::find(kClblastKernels.begin(), kClblastKernels.end(), entry.kernel) == kClblastKernels.end()) {
    throw InputError(path, where + ".kernel: unknown CLBlast kernel \"" + entry.kernel + "\"");
  }
  const auto& precision = field(json, "precision", where, path);
  if (!precision.is_number_integer() || !valid_precision(precision.get<long>())) {
    throw InputError(path, where + ".precision must be 16, 32, 64, 3232 or 6464");
  }
  entry.precision = static_cast<clblast::Precision>(precision.get<int>());
  const auto& parameters = field(json, "parameters", where, path);
  if (!parameters.is_object() || parameters.empty()) {
    throw InputError(path, where + ".parameters must be a non-empty object");
  }
  for (const auto& [name, value] : parameters.items()) {
    entry.parameters[name] = size_field(value, where + ".parameters." + name, path);
  }
  if (const auto it = json.find("shape"); it != json.end()) {
    const std::string at = where + ".shape";
    entry.shape.m = size_field(field(*it, "m", at, path), at + ".m", path);
    entry.shape.n = size_field(field(*it, "n", at, path), at + ".n", path);
    entry.shape.k = size_field(field(*it, "k", at, path), at + ".k", path);
    if (entry.shape.m == 0 || entry.shape.n == 0 || entry.shape.k == 0) {
      throw InputError(path, at + ": m, n and k must be positive");
    }
  }
  if (const auto it = json.find("time_ms"); it != json.end()) {
    if (!it->is_number() || it->get<double>() < 0.0) {
      throw InputError(path, where + ".time_ms must be a non-negative number");
    }
    entry.time_ms = it->get<double>();
  }
  if (const auto it = json.find("source"); it != json.end()) {
    if (!it->is_string()) throw InputError(path, where + ".source must be a string");
    entry.source = it->get<std::string>();
  }
  return entry;
}

std::string without_nul(std::string value) {
  // The C++ bindings may keep the terminating NUL of info strings.
  while (!value.empty() && value.back() == '\0') value.pop_back();
  return value;
}

std::string device_name_of(const ::cl::Device& device) {
  return without_nul(PATCHSEG_CL_CHECK(device.getInfo<CL_DEVICE_NAME>()));
}

std::string driver_version_of(const ::cl::Device& device) {
  return without_nul(PATCHSEG_CL_CHECK(device.getInfo<CL_DRIVER_VERSION>()));
}

double shape_distance(const GemmShape& a, const GemmShape& b) {
  auto term = [](std::size_t x, std::size_t y) {
    return std::abs(std::log(static_cast<double>(x) / static_cast<double>(y)));
  };
  return term(a.m, b.m) + term(a.n, b.n) + term(a.k, b.k);
}

double shape_volume(const GemmShape& s) {
  return static_cast<double>(s.m) * static_cast<double>(s.n) * static_cast<double>(s.k);
}

}  // namespace

ClblastTuningStore read_clblast_tuning(const std::filesystem::path& path) {
  const std::string name = path.string();
  std::ifstream in(path);
  if (!in) throw InputError(name, "cannot open CLBlast tuning file");
  nlohmann::json json;
  try {
    in >> json;
  } catch (const nlohmann::json::exception& e) {
    throw InputError(name, std::string("not valid JSON: ") + e.what());
  }
  if (!json.is_object()) throw InputError(name, "a CLBlast tuning file must hold a JSON object");
  if (string_field(json, "format", "", name) != kFormatName) {
    throw InputError(name, std::string("field \"format\" must be \"") + kFormatName + "\"");
  }
  const auto& version = field(json, "version", "", name);
  if (!version.is_number_integer() || version.get<int>() != kFormatVersion) {
    throw InputError(name, "unsupported version (this build reads version " + std::to_string(kFormatVersion) + ")");
  }
  ClblastTuningStore store;
  const auto& device = field(json, "device", "", name);
  store.device_name = string_field(device, "name", "device", name);
  store.driver_version = string_field(device, "driver_version", "device", name);
  store.platform_name = string_field(device, "platform", "device", name);
  if (store.device_name.empty()) throw InputError(name, "field \"device.name\" is empty");
  const auto& kernels = field(json, "kernels", "", name);
  if (!kernels.is_array()) throw InputError(name, "field \"kernels\" must be an array");
  for (std::size_t i = 0; i < kernels.size(); ++i) {
    store.kernels.push_back(parse_entry(kernels[i], "kernels[" + std::to_string(i) + "]", name));
  }
  return store;
}

void write_clblast_tuning(const ClblastTuningStore& store, const std::filesystem::path& path) {
  nlohmann::json kernels = nlohmann::json::array();
  for (const auto& entry : store.kernels) {
    nlohmann::json item;
    item["kernel"] = entry.kernel;
    item["precision"] = static_cast<int>(entry.precision);
    item["parameters"] = entry.parameters;
    if (!entry.shape.empty()) {
      item["shape"] = {{"m", entry.shape.m}, {"n", entry.shape.n}, {"k", entry.shape.k}};
    }
    if (entry.time_ms > 0.0) item["time_ms"] = entry.time_ms;
    if (!entry.source.empty()) item["source"] = entry.source;
    kernels.push_back(std::move(item));
  }
  const nlohmann::json json = {
      {"format", kFormatName},
      {"version", kFormatVersion},
      {"device",
       {{"name", store.device_name}, {"driver_version", store.driver_version}, {"platform", store.platform_name}}},
      {"kernels", kernels}};
  std::error_code ec;
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path(), ec);
  std::ofstream out(path);
  if (!out) throw InputError(path.string(), "cannot write CLBlast tuning file");
  out << json.dump(2) << '\n';
  if (!out) throw InputError(path.string(), "error while writing CLBlast tuning file");
}

void merge_clblast_tuning(ClblastTuningStore& store, const ClblastKernelTuning& entry) {
  for (auto& existing : store.kernels) {
    if (existing.kernel == entry.kernel && existing.precision == entry.precision && existing.shape == entry.shape) {
      existing = entry;
      return;
    }
  }
  store.kernels.push_back(entry);
}

std::string clblast_tuning_file_name(const std::string& device_name) {
  std::string out;
  for (const char c : device_name) {
    const bool keep =
        (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '.' || c == '_' || c == '-';
    if (keep) {
      out += c;
    } else if (out.empty() || out.back() != '_') {
      out += '_';
    }
  }
  while (!out.empty() && out.back() == '_') out.pop_back();
  if (out.empty()) out = "device";
  return out + ".json";
}

std::vector<std::filesystem::path> clblast_tuning_dirs(const ClblastTuningLocations& locations) {
  std::vector<std::filesystem::path> dirs;
  for (const auto& dir : {locations.user_dir, locations.per_user_dir}) {
    if (!dir.empty()) dirs.push_back(dir / "clblast");
  }
  return dirs;
}

std::optional<std::filesystem::path> find_clblast_tuning_file(const std::string& device_name,
                                                              const ClblastTuningLocations& locations) {
  const std::string file = clblast_tuning_file_name(device_name);
  for (const auto& dir : clblast_tuning_dirs(locations)) {
    std::error_code ec;
    if (std::filesystem::is_regular_file(dir / file, ec)) return dir / file;
  }
  return std::nullopt;
}

std::filesystem::path default_clblast_tuning_path(const std::string& device_name,
                                                  const ClblastTuningLocations& locations) {
  const auto dirs = clblast_tuning_dirs(locations);
  if (dirs.empty()) {
    throw UsageError(
        "no folder for CLBlast tuning stores: set PATCHSEG_TUNING_DIR or HOME, or name "
        "the store's file");
  }
  return dirs.front() / clblast_tuning_file_name(device_name);
}

ClblastTuning::ClblastTuning(const ::cl::Device& device, ClblastTuningStore store, std::filesystem::path file)
    : device_(device), store_(std::move(store)), file_(std::move(file)) {
  const std::string name = device_name_of(device_);
  if (name != store_.device_name) {
    const std::string problem = "tuned for device \"" + store_.device_name + "\", not for \"" + name + "\"";
    if (file_.empty()) throw DeviceError("CLBlast tuning " + problem);
    throw InputError(file_.string(), problem);
  }
  driver_matches_ = driver_version_of(device_) == store_.driver_version;
}

std::optional<ClblastTuning> ClblastTuning::for_device(const ::cl::Device& device,
                                                       const ClblastTuningOptions& options) {
  const std::string name = device_name_of(device);
  const auto file = find_clblast_tuning_file(name, options.locations);
  if (!file) return std::nullopt;
  ClblastTuningStore store = read_clblast_tuning(*file);
  if (store.device_name != name) {
    // Two device names that sanitize to the same file name.
    return std::nullopt;
  }
  ClblastTuning tuning(device, std::move(store), *file);
  if (options.require_same_driver && !tuning.driver_matches()) return std::nullopt;
  return tuning;
}

void ClblastTuning::override_entry(std::size_t index) {
  const ClblastKernelTuning& entry = store_.kernels[index];
  const auto key = std::make_pair(entry.kernel, static_cast<int>(entry.precision));
  if (const auto it = active_.find(key); it != active_.end() && it->second == index) return;
  if (library_defaults_.find(key) == library_defaults_.end()) {
    std::unordered_map<std::string, std::size_t> current;
    const auto status = clblast::RetrieveParameters(device_(), entry.kernel, entry.precision, current);
    if (status != clblast::StatusCode::kSuccess) {
      throw DeviceError(file_.string() + ": CLBlast cannot report its parameters of kernel \"" + entry.kernel +
                        "\": " + cl_error_name(static_cast<int>(status)));
    }
    library_defaults_[key] = std::map<std::string, std::size_t>(current.begin(), current.end());
  }
  const std::unordered_map<std::string, std::size_t> parameters(entry.parameters.begin(), entry.parameters.end());
  const auto status = clblast::OverrideParameters(device_(), entry.kernel, entry.precision, parameters);
  if (status != clblast::StatusCode::kSuccess) {
    std::string expected;
    for (const auto& [name, value] : library_defaults_[key]) {
      expected += (expected.empty() ? "" : " ") + name;
    }
    throw DeviceError(file_.string() + ": CLBlast refused the parameters of kernel \"" + entry.kernel + "\" (" +
                      cl_error_name(static_cast<int>(status)) + "); it expects: " + expected);
  }
  active_[key] = index;
}

long ClblastTuning::nearest(const std::string& kernel, clblast::Precision precision, const GemmShape& shape) const {
  long best = -1;
  double best_distance = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < store_.kernels.size(); ++i) {
    const auto& entry = store_.kernels[i];
    if (entry.kernel != kernel || entry.precision != precision) continue;
    // Shape-free entries rank after every shaped one.
    const double distance =
        entry.shape.empty() || shape.empty() ? std::numeric_limits<double>::max() : shape_distance(entry.shape, shape);
    if (best < 0 || distance < best_distance) {
      best = static_cast<long>(i);
      best_distance = distance;
    }
  }
  return best;
}

void ClblastTuning::apply() {
  applied_ = true;
  // Per (kernel, precision): the shape-free entry, else the largest shaped one.
  std::map<std::pair<std::string, int>, std::size_t> choice;
  for (std::size_t i = 0; i < store_.kernels.size(); ++i) {
    const auto& entry = store_.kernels[i];
    const auto key = std::make_pair(entry.kernel, static_cast<int>(entry.precision));
    const auto it = choice.find(key);
    if (it == choice.end()) {
      choice[key] = i;
      continue;
    }
    const auto& held = store_.kernels[it->second];
    if (held.shape.empty()) continue;
    if (entry.shape.empty() || shape_volume(entry.shape) > shape_volume(held.shape)) it->second = i;
  }
  for (const auto& [key, index] : choice) override_entry(index);
}

void ClblastTuning::prepare_gemm(const GemmShape& shape, clblast::Precision precision) {
  if (!applied_) apply();
  for (const char* kernel : {"Xgemm", "XgemmDirect"}) {
    const long index = nearest(kernel, precision, shape);
    if (index >= 0) override_entry(static_cast<std::size_t>(index));
  }
}

void ClblastTuning::reset() {
  for (const auto& [key, parameters] : library_defaults_) {
    const std::unordered_map<std::string, std::size_t> values(parameters.begin(), parameters.end());
    const auto status =
        clblast::OverrideParameters(device_(), key.first, static_cast<clblast::Precision>(key.second), values);
    if (status != clblast::StatusCode::kSuccess) {
      throw DeviceError("cannot restore CLBlast's parameters of kernel \"" + key.first +
                        "\": " + cl_error_name(static_cast<int>(status)));
    }
  }
  active_.clear();
  applied_ = false;
}

ClblastTuningStore update_clblast_tuning(const std::filesystem::path& path, const std::string& device_name,
                                         const std::string& driver_version, const std::string& platform_name,
                                         const std::vector<ClblastKernelTuning>& entries, bool replace) {
  ClblastTuningStore store;
  if (!replace && std::filesystem::exists(path)) {
    store = read_clblast_tuning(path);
    if (store.device_name != device_name) {
      throw InputError(path.string(), "holds the tuning of \"" + store.device_name + "\", not of \"" + device_name +
                                          "\"; use --replace or another --output");
    }
  }
  store.device_name = device_name;
  store.driver_version = driver_version;
  store.platform_name = platform_name;
  for (const ClblastKernelTuning& e : entries) merge_clblast_tuning(store, e);
  write_clblast_tuning(store, path);
  return store;
}

std::string describe(const ClblastKernelTuning& e) {
  std::ostringstream text;
  text << e.kernel << " (precision " << static_cast<int>(e.precision) << ")";
  if (!e.shape.empty()) text << " at " << e.shape.m << "x" << e.shape.n << "x" << e.shape.k;
  if (e.time_ms > 0.0) text << ", " << e.time_ms << " ms";
  text << ":";
  for (const auto& [name, value] : e.parameters) text << " " << name << "=" << value;
  return text.str();
}

}  // namespace patchseg::cl
