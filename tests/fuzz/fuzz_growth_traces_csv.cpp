// libFuzzer target: tridem::fuzz::read_growth_traces_csv (fuzz_readers.hpp says what the CLI reads
// there).
#include "fuzz_input.hpp"
#include "fuzz_readers.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static tridem::fuzz::InputFile input("growth_traces_csv", ".csv");
  const std::filesystem::path& path = input.write(data, size);
  tridem::fuzz::refused_or_read([&] { tridem::fuzz::read_growth_traces_csv(path); });
  return 0;
}
