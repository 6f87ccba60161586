#include "host/dataset/label_file.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

#include "host/core/atomic_file.hpp"
#include "host/core/error.hpp"
#include "host/core/message_text.hpp"
#include "host/core/trim.hpp"

namespace patchseg {
namespace {

// Reads the non-blank lines of `path` with their 1-based line numbers; blank
// lines followed by a non-blank one are an error.
std::vector<std::pair<int, std::string>> read_lines(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "cannot open label file");
  std::vector<std::pair<int, std::string>> lines;
  std::string line;
  int number = 0;
  int first_blank = 0;
  while (std::getline(in, line)) {
    ++number;
    std::string content = trim(line);
    if (content.empty()) {
      if (first_blank == 0) first_blank = number;
      continue;
    }
    if (first_blank != 0)
      throw InputError(path, "line " + std::to_string(first_blank) + ": blank line inside the file");
    lines.emplace_back(number, std::move(content));
  }
  return lines;
}

std::string line_prefix(int number) { return "line " + std::to_string(number) + ": "; }

}  // namespace

std::vector<int> read_label_file(const std::string& path, bool allow_unlabelled) {
  std::vector<int> labels;
  for (const auto& [number, text] : read_lines(path)) {
    int value = 0;
    const char* end = text.data() + text.size();
    const auto [ptr, ec] = std::from_chars(text.data(), end, value);
    if (ec != std::errc() || ptr != end)
      throw InputError(path, line_prefix(number) + "'" + printable(text) + "' is not an integer label");
    if (!is_body_part_label(value) && !(allow_unlabelled && value == kUnlabelled))
      throw InputError(path, line_prefix(number) + "label " + std::to_string(value) + " outside " +
                                 (allow_unlabelled ? "0.." : "1..") + std::to_string(kNumBodyParts));
    labels.push_back(value);
  }
  return labels;
}

std::vector<SoftLabel> read_soft_label_file(const std::string& path) {
  std::vector<SoftLabel> scores;
  for (const auto& [number, text] : read_lines(path)) {
    std::istringstream fields(text);
    SoftLabel row{};
    std::string field;
    int count = 0;
    while (fields >> field) {
      if (count == kNumBodyParts) {
        count = kNumBodyParts + 1;
        break;
      }
      double value = 0.0;
      std::size_t used = 0;
      try {
        value = std::stod(field, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != field.size() || !std::isfinite(value))
        throw InputError(path, line_prefix(number) + "'" + printable(field) + "' is not a number");
      if (value < 0.0) throw InputError(path, line_prefix(number) + "negative score " + printable(field));
      row[static_cast<std::size_t>(count++)] = value;
    }
    if (count != kNumBodyParts)
      throw InputError(path, line_prefix(number) + "expected " + std::to_string(kNumBodyParts) + " scores per line");
    scores.push_back(row);
  }
  return scores;
}

void write_label_file(const std::string& path, const std::vector<int>& labels) {
  write_file_atomically(path, [&](std::ostream& out) {
    for (int label : labels) out << label << '\n';
  });
}

}  // namespace patchseg
