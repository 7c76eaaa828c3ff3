#pragma once
// The error of a configuration boundary (a scenario file, a flag, a profile file). main() turns it
// into a message on stderr and exit status 2 before anything is started.

#include <stdexcept>

namespace reloc {

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace reloc
