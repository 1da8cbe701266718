#pragma once
#include <stdexcept>

namespace hector::store {

/// Errors of the SQLite files (job store, record files): open, corrupt, wrong schema, I/O, and
/// refused operations. The message names the file and the rule.
class StoreError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace hector::store
