#pragma once
/// @file
/// The one error type robopack throws for bad input and misuse.

#include <stdexcept>
#include <string>

namespace robopack {

/// Thrown on bad input (a malformed order, an out-of-range option) and on misuse of the API.
/// The message names the offending field and value. Expected outcomes (an item that does not
/// fit, an unreachable pose) are returned as values, never thrown.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace robopack
