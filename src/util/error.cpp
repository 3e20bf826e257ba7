#include "util/error.h"

#include <fmt/format.h>

namespace prism {

std::string FileLocation::to_string() const {
  if (line <= 0) return file;
  if (column <= 0) return fmt::format("{}:{}", file, line);
  return fmt::format("{}:{}:{}", file, line, column);
}

}  // namespace prism
