// Plain main for a fuzz harness (built without libFuzzer): runs LLVMFuzzerTestOneInput on every
// file given, and on every regular file inside the directories given, so that the normal build
// replays the regression inputs and the seed corpus as a unit test. Exit 0 when all returned;
// a finding aborts (the harness' rule, fuzz_util.hpp).
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace {

int replay(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) {
    std::fprintf(stderr, "replay: cannot read %s\n", p.c_str());
    return 1;
  }
  const std::vector<char> bytes((std::istreambuf_iterator<char>(in)),
                                std::istreambuf_iterator<char>());
  std::fprintf(stderr, "replay: %s (%zu bytes)\n", p.c_str(), bytes.size());
  LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
  int failures = 0, files = 0;
  for (int i = 1; i < argc; ++i) {
    const fs::path arg(argv[i]);
    if (!fs::exists(arg)) {  // e.g. no regressions/<harness>/ yet: nothing to replay there
      std::fprintf(stderr, "replay: %s does not exist, skipped\n", arg.c_str());
    } else if (fs::is_directory(arg)) {
      std::vector<fs::path> found;
      for (const auto& e : fs::recursive_directory_iterator(arg))
        if (e.is_regular_file()) found.push_back(e.path());
      std::sort(found.begin(), found.end());
      for (const auto& p : found) failures += replay(p), ++files;
    } else {
      failures += replay(arg), ++files;
    }
  }
  std::fprintf(stderr, "replay: %d files, %d unreadable\n", files, failures);
  return failures == 0 ? 0 : 1;
}
