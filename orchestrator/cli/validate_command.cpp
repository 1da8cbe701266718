// `hector validate FILE…`: syntax and semantic checks, no DDS participant.
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "hector/config/document.hpp"

namespace hector::cli {

void AddValidateCommand(CLI::App& app, std::function<int()>& run) {
  struct Args {
    std::vector<std::string> files;
    std::string type;
    bool quiet = false;
  };
  auto args = std::make_shared<Args>();
  auto* cmd = app.add_subcommand("validate", "check documents: syntax (file:line:column) and every "
                                             "semantic rule");
  cmd->add_option("files", args->files, "documents (text-format protobuf)")->required();
  cmd->add_option("--type", args->type,
                  "document type when the file has no `# proto-message:` line (e.g. Mission)");
  cmd->add_flag("-q,--quiet", args->quiet, "print only problems");
  cmd->callback([&run, args] {
    run = [args] {
      int bad = 0;
      for (const auto& f : args->files) {
        auto doc = config::LoadDocument(
            f, args->type.empty() ? std::nullopt : std::optional<std::string>(args->type));
        for (const auto& d : doc.diagnostics) std::fprintf(stderr, "%s\n", d.ToString().c_str());
        if (doc.ok()) {
          if (!args->quiet) std::printf("%s: ok (%s)\n", f.c_str(), doc.type_name.c_str());
        } else {
          ++bad;
          std::size_t n = 0;
          for (const auto& d : doc.diagnostics) n += d.severity == config::Diagnostic::Severity::kError;
          std::printf("%s: %zu error(s)\n", f.c_str(), n);
        }
      }
      return bad == 0 ? kExitOk : kExitInvalid;
    };
  });
}

}  // namespace hector::cli
