#include "cli.h"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>
#include <iostream>
#include <ostream>
#include <sstream>

#include "geograd/core/error.h"

namespace geograd::cli {

namespace {
// An ostream that discards everything, for --quiet.
class NullBuffer : public std::streambuf {
 protected:
  int overflow(int c) override { return traits_type::not_eof(c); }
};
}  // namespace

std::ostream& out() { return std::cout; }

std::ostream& log(const Globals& globals) {
  static NullBuffer null_buffer;
  static std::ostream null_stream(&null_buffer);
  return globals.quiet ? null_stream : std::cerr;
}

void warn(const Globals& globals, const std::vector<std::string>& warnings) {
  for (const std::string& w : warnings) log(globals) << "geograd: warning: " << w << "\n";
}

void print_json(const nlohmann::ordered_json& j) { out() << j.dump(2) << "\n"; }

std::string printable(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      case '\r': out += "\\r"; break;
      case '\\': out += "\\\\"; break;
      default: out += static_cast<unsigned char>(c) < 0x20 || c == 0x7f ? '?' : c;
    }
  }
  return out;
}

void finish_output() {
  std::cout.flush();
  const bool failed = !std::cout || std::fflush(stdout) != 0 || std::ferror(stdout);
  GEOGRAD_CHECK_AS(IoError, !failed, "cannot write the results to standard output (", std::strerror(errno), ")");
}

namespace {
CLI::Validator finite_number(const std::function<bool(double)>& accept, const std::string& what) {
  return CLI::Validator(
      [accept, what](std::string& text) {
        double v = 0;
        if (!CLI::detail::lexical_cast(text, v) || !std::isfinite(v) || !accept(v))
          return "'" + text + "' is not a number " + what;
        return std::string();
      },
      "NUMBER " + what);
}
}  // namespace

CLI::Validator number_in(double min, double max) {
  std::ostringstream range;
  if (std::isinf(max))
    range << "of at least " << min;
  else if (std::isinf(min))
    range << "of at most " << max;
  else
    range << "in [" << min << ", " << max << "]";
  return finite_number([min, max](double v) { return v >= min && v <= max; }, range.str());
}

CLI::Validator positive_number() {
  return finite_number([](double v) { return v > 0; }, "above 0");
}

CLI::Validator output_named(const std::string& extension, bool devices) {
  return CLI::Validator(
      [extension, devices](std::string& text) {
        std::error_code ec;
        const auto status = std::filesystem::status(text, ec);
        if (std::filesystem::exists(status) && !std::filesystem::is_regular_file(status))
          return devices && !std::filesystem::is_directory(status)
                     ? std::string()
                     : "'" + text + "' is not a regular file (files are written beside it)";
        std::string ext = std::filesystem::path(text).extension().string();
        for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
        return ext == extension ? std::string() : "'" + text + "' must end in " + extension + " (what is written)";
      },
      "FILE" + extension);
}

void check_not_input(const std::string& output, const std::vector<std::string>& inputs) {
  namespace fs = std::filesystem;
  std::error_code ec;
  for (const std::string& in : inputs) {
    const bool same = fs::exists(output, ec) && fs::exists(in, ec)
                          ? fs::equivalent(output, in, ec)
                          : fs::weakly_canonical(output, ec) == fs::weakly_canonical(in, ec);
    if (same) throw UsageError("the output " + output + " would overwrite the input " + in);
  }
}

CLI::Validator seed_value() {
  return CLI::Validator(
      [](std::string& text) {
        errno = 0;
        const bool digits = !text.empty() && text.size() <= 20 &&
                            text.find_first_not_of("0123456789") == std::string::npos;
        if (digits) std::strtoull(text.c_str(), nullptr, 10);
        if (!digits || errno == ERANGE) return "'" + text + "' is not a whole number from 0 to 18446744073709551615";
        return std::string();
      },
      "SEED");
}

}  // namespace geograd::cli
