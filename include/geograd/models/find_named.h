#pragma once
// Looking up a family's preset (or anything with a `name`) by name.
#include <string>
#include <vector>

#include "geograd/core/error.h"

namespace geograd::models {

// The entry of `all` called `name`; otherwise an Error "unknown <what> 'name'
// (known: a, b, ...)".
template <class T>
const T& find_named(const std::vector<T>& all, const std::string& name, const std::string& what) {
  std::string known;
  for (const T& entry : all) {
    if (entry.name == name) return entry;
    known += (known.empty() ? "" : ", ") + entry.name;
  }
  throw Error("unknown " + what + " '" + name + "' (known: " + known + ")");
}

}  // namespace geograd::models
