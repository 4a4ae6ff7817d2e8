/// @file corpusReplayMain.cpp
/// Runs every file of the given files and directories (recursively) through a fuzz target's
/// LLVMFuzzerTestOneInput, so that a parser's corpus of bad files is checked by ctest in every
/// build (under the sanitizers in the sanitize build), without libFuzzer. Exit 0 when every input
/// returned; a crash or an abort() of the target is the failure. Prints how many inputs ran.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace {
int runFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    std::cerr << "corpus replay: cannot read " << path << "\n";
    return 1;
  }
  const std::vector<char> bytes((std::istreambuf_iterator<char>(in)),
                                std::istreambuf_iterator<char>());
  LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
  return 0;
}
}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: " << argv[0] << " FILE|DIRECTORY...\n";
    return 2;
  }
  std::size_t inputs = 0;
  int failures = 0;
  for (int a = 1; a < argc; ++a) {
    const std::filesystem::path root(argv[a]);
    if (std::filesystem::is_directory(root)) {
      for (const auto& entry : std::filesystem::recursive_directory_iterator(root)) {
        if (!entry.is_regular_file()) continue;
        failures += runFile(entry.path());
        ++inputs;
      }
    } else {
      failures += runFile(root);
      ++inputs;
    }
  }
  std::cout << "corpus replay: " << inputs << " inputs, " << failures << " unreadable\n";
  return failures == 0 && inputs > 0 ? 0 : 1;
}
