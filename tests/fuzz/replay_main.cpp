// Without libFuzzer (a g++ build): runs LLVMFuzzerTestOneInput once on every file given, or on every
// file in every folder given, and exits 0 when none crashed. CTest replays each target's seed corpus
// this way (tests/fuzz/CMakeLists.txt); scripts/fuzz.sh fuzzes with clang's libFuzzer.

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace {

int runOne(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  const std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  int inputs = 0;
  for (int i = 1; i < argc; ++i) {
    const std::filesystem::path arg = argv[i];
    if (std::filesystem::is_directory(arg)) {
      for (const auto& entry : std::filesystem::recursive_directory_iterator(arg)) {
        if (entry.is_regular_file()) inputs += runOne(entry.path());
      }
    } else {
      inputs += runOne(arg);
    }
  }
  std::printf("%d input(s) replayed without a crash\n", inputs);
  return inputs > 0 ? 0 : 1;
}
