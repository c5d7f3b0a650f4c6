#include "geograd/models/train_request.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "geograd/core/error.h"

namespace geograd::models {

namespace {

template <class T>
const T* held(const TrainRequest& r, const std::string& name, const char* kind) {
  const auto it = r.options.find(name);
  if (it == r.options.end()) return nullptr;
  const T* v = std::get_if<T>(&it->second);
  GEOGRAD_CHECK(v != nullptr, "option --", name, " takes ", kind);
  return v;
}

void check_range(const OptionSpec& spec, double v) {
  GEOGRAD_CHECK(std::isfinite(v) && v >= spec.min && v <= spec.max, "option --", spec.name, " must lie in [",
                spec.min, ", ", spec.max, "], got ", v);
}

}  // namespace

namespace {
OptionSpec spec(std::string name, OptionSpec::Kind kind, std::string help, double min, double max) {
  OptionSpec s;
  s.name = std::move(name), s.kind = kind, s.help = std::move(help), s.min = min, s.max = max;
  return s;
}
constexpr double kInf = std::numeric_limits<double>::infinity();
}  // namespace

OptionSpec OptionSpec::flag(std::string name, std::string help) {
  return spec(std::move(name), Kind::Flag, std::move(help), -kInf, kInf);
}

OptionSpec OptionSpec::integer(std::string name, std::string help, double min, double max) {
  return spec(std::move(name), Kind::Integer, std::move(help), min, max);
}

OptionSpec OptionSpec::real(std::string name, std::string help, double min, double max) {
  return spec(std::move(name), Kind::Real, std::move(help), min, max);
}

OptionSpec OptionSpec::text(std::string name, std::string help, std::vector<std::string> choices) {
  OptionSpec s = spec(std::move(name), Kind::Text, std::move(help), -kInf, kInf);
  s.choices = std::move(choices);
  return s;
}

OptionSpec OptionSpec::integers(std::string name, std::string help, double min) {
  return spec(std::move(name), Kind::Integers, std::move(help), min, kInf);
}

bool TrainRequest::flag(const std::string& name) const {
  const bool* v = held<bool>(*this, name, "no value");
  return v && *v;
}

std::optional<int64_t> TrainRequest::integer(const std::string& name) const {
  if (const int64_t* v = held<int64_t>(*this, name, "an integer")) return *v;
  return std::nullopt;
}

std::optional<double> TrainRequest::real(const std::string& name) const {
  const auto it = options.find(name);
  if (it != options.end())
    if (const int64_t* i = std::get_if<int64_t>(&it->second)) return static_cast<double>(*i);
  if (const double* v = held<double>(*this, name, "a number")) return *v;
  return std::nullopt;
}

std::optional<std::string> TrainRequest::text(const std::string& name) const {
  if (const std::string* v = held<std::string>(*this, name, "a word")) return *v;
  return std::nullopt;
}

std::vector<int64_t> TrainRequest::integers(const std::string& name) const {
  const std::vector<int64_t>* v = held<std::vector<int64_t>>(*this, name, "a list of integers");
  return v ? *v : std::vector<int64_t>{};
}

void check_options(const TrainRequest& request, const std::vector<OptionSpec>& specs, const std::string& family) {
  for (const auto& [name, value] : request.options) {
    const auto spec = std::find_if(specs.begin(), specs.end(), [&](const OptionSpec& s) { return s.name == name; });
    GEOGRAD_CHECK(spec != specs.end(), "--", name, " does not apply to ", family, " presets such as '",
                  request.preset, "'");
    switch (spec->kind) {
      case OptionSpec::Kind::Flag:
        request.flag(name);
        break;
      case OptionSpec::Kind::Integer:
        check_range(*spec, static_cast<double>(*request.integer(name)));
        break;
      case OptionSpec::Kind::Real:
        check_range(*spec, *request.real(name));
        break;
      case OptionSpec::Kind::Text: {
        const std::string v = *request.text(name);
        GEOGRAD_CHECK(spec->choices.empty() ||
                          std::find(spec->choices.begin(), spec->choices.end(), v) != spec->choices.end(),
                      "option --", name, ": '", v, "' is not one of its choices");
        break;
      }
      case OptionSpec::Kind::Integers: {
        const std::vector<int64_t> v = request.integers(name);
        GEOGRAD_CHECK(!v.empty() && static_cast<int>(v.size()) <= spec->max_count, "option --", name, " takes 1 to ",
                      spec->max_count, " values, got ", v.size());
        for (int64_t x : v) check_range(*spec, static_cast<double>(x));
        break;
      }
    }
  }
}

}  // namespace geograd::models
