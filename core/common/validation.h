#pragma once
/// @file validation.h
/// Helpers for configuration value types that validate themselves. Each check appends a message
/// that names the field, its value and the rule broken, e.g. "kp = -3: must be > 0".

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace rigbench {

/// Collects the rule violations of one configuration value.
class Validator {
 public:
  /// @param where prefix for every message (the configuration's name), e.g. "PdGains".
  explicit Validator(std::string where) : where_(std::move(where)) {}

  Validator& finite(const char* field, double value) {
    if (!std::isfinite(value)) fail(field, value, "must be finite");
    return *this;
  }
  Validator& positive(const char* field, double value) {
    if (!(value > 0.0) || !std::isfinite(value)) fail(field, value, "must be finite and > 0");
    return *this;
  }
  Validator& nonNegative(const char* field, double value) {
    if (!(value >= 0.0) || !std::isfinite(value)) fail(field, value, "must be finite and >= 0");
    return *this;
  }
  Validator& inRange(const char* field, double value, double low, double high) {
    if (!(value >= low && value <= high)) {
      std::ostringstream rule;
      rule << "must lie in [" << low << ", " << high << "]";
      fail(field, value, rule.str());
    }
    return *this;
  }
  /// A free-form rule: fails with `rule` when `ok` is false.
  Validator& require(bool ok, const char* field, double value, const std::string& rule) {
    if (!ok) fail(field, value, rule);
    return *this;
  }
  /// The same for a field whose value is best shown as text (a name, "a -> b").
  Validator& require(bool ok, const char* field, const std::string& value,
                     const std::string& rule) {
    if (!ok) fail(field, value, rule);
    return *this;
  }

  bool ok() const { return message_.empty(); }
  /// All violations, "; "-separated, each prefixed with the configuration's name.
  const std::string& message() const { return message_; }

  /// Fills `error` (if given) and returns ok(); the Ceres-style IsValid(std::string*) contract.
  bool report(std::string* error) const {
    if (error != nullptr) *error = message_;
    return ok();
  }
  /// Throws std::invalid_argument with the collected message unless ok().
  void throwIfInvalid() const {
    if (!ok()) throw std::invalid_argument(message_);
  }

 private:
  template <typename Value>
  void fail(const char* field, const Value& value, const std::string& rule) {
    std::ostringstream out;
    if (!message_.empty()) out << "; ";
    out << where_ << '.' << field << " = " << value << ": " << rule;
    message_ += out.str();
  }

  std::string where_;
  std::string message_;
};

}  // namespace rigbench
