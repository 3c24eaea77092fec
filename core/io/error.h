// User-facing errors: a typed exception that names the field (as a path) and the value.
// Code invariants use assert; anything a user supplies is validated at load and throws this
// (exit 2). IoError: the input was fine but the machine failed it (a full disk; exit 1).
#pragma once

#include <stdexcept>
#include <string>

namespace reinit {

class ConfigError : public std::runtime_error {
 public:
  ConfigError(std::string path, const std::string& message)
      : std::runtime_error(path.empty() ? message : path + ": " + message), path_(std::move(path)),
        message_(message) {}
  const std::string& path() const { return path_; }
  const std::string& message() const { return message_; }

 private:
  std::string path_, message_;
};

class IoError : public std::runtime_error {
 public:
  IoError(const std::string& path, const std::string& message) : std::runtime_error(path + ": " + message) {}
};

}  // namespace reinit
