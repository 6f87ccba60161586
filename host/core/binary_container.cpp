#include "host/core/binary_container.hpp"

#include <algorithm>
#include <bit>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <utility>

#include "host/core/atomic_file.hpp"
#include "host/core/error.hpp"
#include "host/core/fnv1a.hpp"
#include "host/core/json_integer.hpp"
#include "host/core/json_problem.hpp"

namespace patchseg {

static_assert(std::endian::native == std::endian::little,
              "containers store little-endian values and are read by memcpy");

namespace {

using nlohmann::json;

constexpr std::size_t kChecksumOffset = 32;

std::size_t element_bytes(ContainerElement type) {
  switch (type) {
    case ContainerElement::kFloat32:
      return sizeof(float);
    case ContainerElement::kInt32:
      return sizeof(std::int32_t);
  }
  return 1;
}

ContainerElement element_named(const std::string& name) {
  if (name == container_element_name(ContainerElement::kFloat32)) return ContainerElement::kFloat32;
  if (name == container_element_name(ContainerElement::kInt32)) return ContainerElement::kInt32;
  throw Error("unknown element type \"" + name + "\"");
}

std::uint64_t align_up(std::uint64_t offset) {
  return (offset + kContainerAlignment - 1) / kContainerAlignment * kContainerAlignment;
}

template <typename T>
void put(char* out, T value) {
  std::memcpy(out, &value, sizeof(T));
}

template <typename T>
T get(const char* in) {
  T value;
  std::memcpy(&value, in, sizeof(T));
  return value;
}

std::string hex(std::uint64_t v) {
  std::ostringstream s;
  s << "0x" << std::hex << v;
  return s.str();
}

std::vector<ContainerArray> directory_from_json(const json& header) {
  const json& list = header.at("arrays");
  if (!list.is_array()) throw Error("\"arrays\" is not a list");
  std::vector<ContainerArray> arrays;
  for (const json& entry : list) {
    ContainerArray a;
    a.name = entry.at("name").get<std::string>();
    a.type = element_named(entry.at("type").get<std::string>());
    a.count = json_integer_at<std::uint64_t>(entry, "count");
    a.offset = json_integer_at<std::uint64_t>(entry, "offset");
    arrays.push_back(std::move(a));
  }
  return arrays;
}

// Throws InputError unless every array is unique, aligned and inside the payload.
void check_arrays(const std::vector<ContainerArray>& arrays, std::uint64_t payload_bytes, std::uint64_t alignment,
                  const std::string& path) {
  std::set<std::string> names;
  for (const ContainerArray& a : arrays) {
    if (!names.insert(a.name).second) throw InputError(path, "array " + a.name + " is listed twice");
    const std::uint64_t size = element_bytes(a.type);
    const std::string what = "array " + a.name + " (" + std::to_string(a.count) + " " + container_element_name(a.type) +
                             " values at payload offset " + std::to_string(a.offset) + ")";
    if (a.offset % std::max<std::uint64_t>(alignment, size) != 0)
      throw InputError(
          path, what + " is not aligned to " + std::to_string(std::max<std::uint64_t>(alignment, size)) + " bytes");
    if (a.offset > payload_bytes || a.count > (payload_bytes - a.offset) / size)
      throw InputError(path, what + " lies outside the " + std::to_string(payload_bytes) + "-byte payload");
  }
}

}  // namespace

std::uint64_t container_checksum(std::uint32_t version, const void* data, std::size_t size) {
  return version == 1 ? fnv1a64(data, size) : fnv1a64_words(data, size);
}

const char* container_element_name(ContainerElement type) {
  switch (type) {
    case ContainerElement::kFloat32:
      return "float32";
    case ContainerElement::kInt32:
      return "int32";
  }
  return "unknown";
}

BinaryContainerWriter::BinaryContainerWriter(json header) : header_(std::move(header)) {
  if (!header_.is_object()) throw Error("a container header must be a JSON object");
  if (header_.contains("arrays")) throw Error("a container header must not hold the key \"arrays\"");
}

void BinaryContainerWriter::add_array(const std::string& name, const float* data, std::size_t count) {
  add(name, ContainerElement::kFloat32, data, count);
}

void BinaryContainerWriter::add_array(const std::string& name, const std::int32_t* data, std::size_t count) {
  add(name, ContainerElement::kInt32, data, count);
}

void BinaryContainerWriter::add(const std::string& name, ContainerElement type, const void* data, std::size_t count) {
  for (const Pending& p : arrays_)
    if (p.array.name == name) throw Error("container array " + name + " added twice");
  const std::uint64_t offset = align_up(payload_bytes_);
  arrays_.push_back({{name, type, count, offset}, data});
  payload_bytes_ = offset + count * element_bytes(type);
}

void BinaryContainerWriter::write(const std::string& path, const ContainerFormat& format) const {
  if (format.version < kFirstContainerVersion)
    throw Error("format version " + std::to_string(format.version) + " is not a container layout version");
  json header = header_;
  json directory = json::array();
  for (const Pending& p : arrays_) {
    directory.push_back({{"name", p.array.name},
                         {"type", container_element_name(p.array.type)},
                         {"count", p.array.count},
                         {"offset", p.array.offset}});
  }
  header["arrays"] = std::move(directory);
  std::string text = header.dump(1);
  text.append(align_up(kContainerPreambleBytes + text.size()) - kContainerPreambleBytes - text.size(), ' ');

  // The whole file in memory, then one checksum pass and one write.
  std::string file(kContainerPreambleBytes, '\0');
  file.reserve(kContainerPreambleBytes + text.size() + payload_bytes_);
  file += text;
  const std::size_t payload_start = file.size();
  file.resize(payload_start + payload_bytes_, '\0');  // zero padding between the arrays
  for (const Pending& p : arrays_) {
    const std::uint64_t bytes = p.array.count * element_bytes(p.array.type);
    if (bytes != 0) std::memcpy(file.data() + payload_start + p.array.offset, p.data, bytes);
  }
  std::memcpy(file.data(), format.magic.data(), format.magic.size());
  put<std::uint32_t>(file.data() + 8, format.version);
  put<std::uint32_t>(file.data() + 12, 0);  // flags: none defined
  put<std::uint64_t>(file.data() + 16, text.size());
  put<std::uint64_t>(file.data() + 24, payload_bytes_);
  put<std::uint64_t>(
      file.data() + kChecksumOffset,
      container_checksum(format.version, file.data() + kContainerPreambleBytes, file.size() - kContainerPreambleBytes));
  write_file_atomically(
      path,
      [&](std::ostream& out) {
        out.write(file.data(), static_cast<std::streamsize>(file.size()));
        if (!out) throw InputError(path, "writing the " + format.description + " failed");
      },
      /*binary=*/true);
}

BinaryContainer BinaryContainer::read(const std::string& path, const ContainerFormat& format) {
  const std::string& kind = format.description;
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec) throw InputError(path, "cannot open the " + kind + ": " + ec.message());
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "cannot open the " + kind);

  char preamble[kContainerPreambleBytes] = {};
  const std::size_t preamble_read = size < kContainerPreambleBytes ? size : kContainerPreambleBytes;
  in.read(preamble, static_cast<std::streamsize>(preamble_read));
  if (!in) throw InputError(path, "reading the " + kind + " failed");
  const std::size_t magic_read = preamble_read < format.magic.size() ? preamble_read : format.magic.size();
  if (std::memcmp(preamble, format.magic.data(), magic_read) != 0)
    throw InputError(path, "not a PatchSeg " + kind + " (bad magic)");
  if (size < kContainerPreambleBytes) {
    throw InputError(path, "truncated " + kind + ": " + std::to_string(size) + " bytes, shorter than the " +
                               std::to_string(kContainerPreambleBytes) + "-byte preamble");
  }

  BinaryContainer c;
  c.path_ = path;
  c.version_ = get<std::uint32_t>(preamble + 8);
  const bool legacy = c.version_ == 1 && format.version1_arrays;
  if (!legacy && (c.version_ < kFirstContainerVersion || c.version_ > format.version)) {
    const std::uint32_t oldest = format.version1_arrays ? 1 : kFirstContainerVersion;
    throw InputError(path, kind + " format version " + std::to_string(c.version_) +
                               " is not supported (this build reads versions " + std::to_string(oldest) + " to " +
                               std::to_string(format.version) + ")");
  }
  const auto flags = get<std::uint32_t>(preamble + 12);
  if (flags != 0) throw InputError(path, "unsupported " + kind + " flags " + hex(flags));
  const auto header_bytes = get<std::uint64_t>(preamble + 16);
  const auto payload_bytes = get<std::uint64_t>(preamble + 24);
  const auto stored_checksum = get<std::uint64_t>(preamble + kChecksumOffset);
  const std::uint64_t available = size - kContainerPreambleBytes;
  if (header_bytes > available || payload_bytes > available - header_bytes) {
    throw InputError(path, "truncated " + kind + ": the preamble announces a " + std::to_string(header_bytes) +
                               "-byte header and a " + std::to_string(payload_bytes) + "-byte payload after its " +
                               std::to_string(kContainerPreambleBytes) + " bytes, the file has " +
                               std::to_string(size) + " bytes");
  }
  if (header_bytes + payload_bytes != available) {
    throw InputError(
        path, kind + " has " + std::to_string(available - header_bytes - payload_bytes) + " unexpected trailing bytes");
  }

  // One read of everything after the preamble into uninitialized memory.
  c.bytes_ = std::make_unique_for_overwrite<char[]>(available);
  in.read(c.bytes_.get(), static_cast<std::streamsize>(available));
  if (!in) throw InputError(path, "reading the " + kind + " failed");
  const std::uint64_t checksum = container_checksum(c.version_, c.bytes_.get(), available);
  if (checksum != stored_checksum) {
    throw InputError(path, kind + " checksum mismatch (stored " + hex(stored_checksum) + ", computed " + hex(checksum) +
                               "): the file is corrupt");
  }
  c.payload_start_ = header_bytes;

  try {
    c.header_ = json::parse(c.bytes_.get(), c.bytes_.get() + header_bytes);
    if (!c.header_.is_object()) throw Error("the header is not a JSON object");
    if (legacy) {
      c.arrays_ = format.version1_arrays(c.header_, payload_bytes);
    } else {
      c.arrays_ = directory_from_json(c.header_);
      c.header_.erase("arrays");
    }
  } catch (const json::exception& e) {
    throw InputError(path, "malformed " + kind + " header: " + json_problem(e));
  } catch (const InputError&) {
    throw;
  } catch (const Error& e) {
    throw InputError(path, "malformed " + kind + " header: " + e.what());
  }
  if (!legacy && (kContainerPreambleBytes + header_bytes) % kContainerAlignment != 0) {
    throw InputError(path, "malformed " + kind + ": the payload does not start on a " +
                               std::to_string(kContainerAlignment) + "-byte boundary");
  }
  check_arrays(c.arrays_, payload_bytes, legacy ? 1 : kContainerAlignment, path);
  return c;
}

const ContainerArray* BinaryContainer::find(const std::string& name) const {
  for (const ContainerArray& a : arrays_)
    if (a.name == name) return &a;
  return nullptr;
}

const ContainerArray& BinaryContainer::expect(const std::string& name, ContainerElement type) const {
  const ContainerArray* a = find(name);
  if (a == nullptr) throw InputError(path_, "no array " + name + " in the file");
  if (a->type != type) {
    throw InputError(path_, "array " + name + " holds " + container_element_name(a->type) + " values, not " +
                                container_element_name(type));
  }
  return *a;
}

std::vector<float> BinaryContainer::float_array(const std::string& name) const {
  const ContainerArray& a = expect(name, ContainerElement::kFloat32);
  std::vector<float> values(a.count);
  // memcpy to the null data() of an empty vector is undefined.
  if (a.count != 0) std::memcpy(values.data(), bytes_.get() + payload_start_ + a.offset, a.count * sizeof(float));
  return values;
}

std::vector<std::int32_t> BinaryContainer::int32_array(const std::string& name) const {
  const ContainerArray& a = expect(name, ContainerElement::kInt32);
  std::vector<std::int32_t> values(a.count);
  if (a.count != 0)
    std::memcpy(values.data(), bytes_.get() + payload_start_ + a.offset, a.count * sizeof(std::int32_t));
  return values;
}

}  // namespace patchseg
