#pragma once
#include <CLI/CLI.hpp>
#include <string>

namespace hector::dds {

/// Flags every hector executable takes (architecture §5), with HECTOR_* environment fallbacks.
struct CommonFlags {
  int domain_id = 42;
  std::string namespace_name = "default";
  std::string profile;      // empty = <share>/profiles/localhost.xml
  std::string log_level = "info";
};

/// Adds --domain-id --namespace --profile --log-level to `app` (and, through fallthrough, accepts
/// them after any subcommand).
void AddCommonFlags(CLI::App& app, CommonFlags& flags);

}  // namespace hector::dds
