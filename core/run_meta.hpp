#pragma once
// The /meta group every run file starts with: version, git revision, case file, threads.
#include <string>

namespace fdem::core {

class H5File;

std::string fdem_version();
std::string fdem_git_revision();
void write_run_meta(H5File& file, const std::string& kind, const std::string& case_path,
                    const std::string& case_text, int threads);

}  // namespace fdem::core
