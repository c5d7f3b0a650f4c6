#pragma once
// What `geograd train` asks of any model family: the options every family reads
// (data, output, schedule length, batch, learning rate, seed, resume), and the
// family's own options by name (MeshCNN's augmentation fractions, a point model's
// points per cloud, ...), each described by an OptionSpec the family publishes so
// the command line can offer and check it without knowing the family.
#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace geograd::models {

// One family option: its name as a flag without the dashes ("flip-edges"), what
// it holds, and the values it allows.
struct OptionSpec {
  enum class Kind { Flag, Integer, Real, Text, Integers };
  std::string name;
  Kind kind = Kind::Flag;
  std::string help;
  double min = -std::numeric_limits<double>::infinity();  // Integer, Real, Integers: allowed range
  double max = std::numeric_limits<double>::infinity();
  std::vector<std::string> choices;  // Text: the allowed values (empty: any)
  int max_count = 16;                // Integers: at most this many values

  static OptionSpec flag(std::string name, std::string help);
  static OptionSpec integer(std::string name, std::string help, double min,
                            double max = std::numeric_limits<double>::infinity());
  static OptionSpec real(std::string name, std::string help, double min, double max);
  static OptionSpec text(std::string name, std::string help, std::vector<std::string> choices = {});
  static OptionSpec integers(std::string name, std::string help, double min);
};

using OptionValue = std::variant<bool, int64_t, double, std::string, std::vector<int64_t>>;

struct TrainRequest {
  std::string preset;
  std::string data_dir;
  std::string out_path;           // MODEL.safetensors; empty = write nothing
  std::optional<int> epochs;      // length of the schedule (default: the preset's)
  std::optional<int> batch_size;  // examples per batch
  std::optional<double> lr;       // initial learning rate
  uint64_t seed = 0;
  std::string resume_path;        // a MODEL.last.safetensors to continue from
  std::optional<int> stop_after;  // end this run after that epoch of the schedule (resume later)
  bool quiet = false;
  // The family's own options that were given, by OptionSpec::name.
  std::map<std::string, OptionValue> options;

  // Typed reads of `options`: nothing when the option was not given; an Error
  // when it holds another kind. real() also takes an integer.
  bool flag(const std::string& name) const;
  std::optional<int64_t> integer(const std::string& name) const;
  std::optional<double> real(const std::string& name) const;
  std::optional<std::string> text(const std::string& name) const;
  std::vector<int64_t> integers(const std::string& name) const;  // empty when not given
};

// Checks `options` against a family's specs: every name known, every value of
// its spec's kind and inside its range or choices. `family` names the family in
// the message ("--points does not apply to MeshCNN presets such as 'shrec_16'").
void check_options(const TrainRequest& request, const std::vector<OptionSpec>& specs, const std::string& family);

}  // namespace geograd::models
