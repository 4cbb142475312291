#include "core/run_meta.hpp"

#include <cstdint>

#include "core/h5_file.hpp"

namespace fdem::core {

std::string fdem_version() { return FDEM_VERSION; }
std::string fdem_git_revision() { return FDEM_GIT_REVISION; }

void write_run_meta(H5File& file, const std::string& kind, const std::string& case_path,
                    const std::string& case_text, int threads) {
  file.attribute("/meta", "fdem_version", fdem_version());
  file.attribute("/meta", "git_revision", fdem_git_revision());
  file.attribute("/meta", "kind", kind);
  file.attribute("/meta", "case_file", case_path);
  file.attribute("/meta", "case_text", case_text);
  file.attribute("/meta", "threads", static_cast<std::int64_t>(threads));
  // The first thing on the disk: a disk that fills (or a kill) during the first outputs
  // leaves a file that opens and names its case (docs/reliability.md "Faults injected").
  file.flush();
}

}  // namespace fdem::core
